/// @file
/// Shapes that no zero-perturbation motion reaches.
///
/// Where the selected rows S(q) of P lose rank, the ZPM is not a regular
/// distribution. Take a curve q(s) through c = q(0) with q'(0) = v != 0 and
/// zero perturbation, S(q(s)) q'(s) = 0. At s = 0 the regular rows force v
/// into null(S(c)). For a left null vector y of S(c) (y^T S(c) = 0), the row
/// y^T S(q(s)) q'(s) = s v^T Q v + O(s^2), with Q_ij = y^T dS_{:,j}/dq_i, has
/// to vanish too: v^T Q v = 0. When the symmetric part of Q restricted to
/// null(S(c)) is definite, no v satisfies it: no regular zero-perturbation
/// curve starts or ends at c (a curve with q'(0) = 0 fails the same test at
/// its leading term), so an exact ZPM connection to c does not exist. The
/// U-shape of the 13-link swimmer folded at both ends of its base link is such
/// a shape; its straight shape loses rank too, but Q is indefinite there, and
/// curves leave it along a cone of directions.
#pragma once

#include <Eigen/Core>

#include "zpm/manifold/perturbation_map.hpp"
#include "zpm/math/null_space.hpp"

namespace zpm {

/// Whether q is an isolated point of the ZPM in the sense above: S(q) has
/// numerical rank below its row count (singular values below rank_tolerance
/// times the largest count as zero) and, for one of its left null vectors,
/// Q's symmetric part is definite on null(S(q)). dS/dq by central differences
/// of the map's rows. A sufficient test: with two or more left null vectors,
/// a combination of them could be definite when none of the basis vectors is.
/// Throws std::invalid_argument naming q if it does not have n_joints finite
/// entries.
bool isolated_on_zpm(const PerturbationMap& map, const Eigen::Ref<const Eigen::VectorXd>& q,
                     double rank_tolerance = kDefaultRankTolerance);

}  // namespace zpm
