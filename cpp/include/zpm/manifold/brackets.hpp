/// @file
/// The ZPM's first Lie brackets, and what joining two shapes on it costs.
///
/// The ZPM at q is null(S(q)), S the selected rows of P, with an orthonormal
/// basis N. Differentiating S N_i = 0 along N_j gives the vertical part of the
/// bracket of two basis fields, S [N_i, N_j] = dS(N_j) N_i - dS(N_i) N_j, so
/// F_ij = S+ (dS(N_j) N_i - dS(N_i) N_j) is the direction off the ZPM that a
/// small horizontal loop enclosing area A_ij in the (N_i, N_j) plane moves the
/// shape by, to second order: sum_{i<j} A_ij F_ij. A loop of length L encloses
/// at most L^2 / (2 pi) in nuclear norm of its area matrix A, so joining a to b
/// costs about |horizontal part of b - a| + sqrt(2 pi ||A||_*) for the A that
/// makes the vertical part.
#pragma once

#include <Eigen/Core>
#include <Eigen/QR>
#include <memory>

#include "zpm/manifold/perturbation_map.hpp"
#include "zpm/math/null_space.hpp"

namespace zpm {

struct BracketCurvature {
  int missing = 0;                  ///< rank of S(q): the directions the ZPM lacks at q
  int rank = 0;                     ///< of the brackets' vertical parts: how many of those they reach
  Eigen::MatrixXd basis;            ///< N, n x k, orthonormal
  Eigen::MatrixXd vertical;         ///< F, n x k (k - 1) / 2: column of pair (i, j), i < j, in order (0,1), (0,2), ...
  Eigen::VectorXd singular_values;  ///< of F, descending
};

/// The brackets at q; dS by fourth-order central differences of the map's rows.
/// Throws std::invalid_argument naming q unless it has n_joints finite entries.
BracketCurvature bracket_curvature(const PerturbationMap& map, const Eigen::Ref<const Eigen::VectorXd>& q,
                                 double rank_tolerance = kDefaultRankTolerance);

/// A sub-Riemannian distance estimate between shapes a and b, from the brackets
/// at their midpoint m: horizontal = |N N^T (b - a)|; vertical = |S+ S (b - a)|;
/// loop = sqrt(2 pi ||A||_*) for the least-squares area vector A with F A =
/// S+ S (b - a), infinite if the first brackets do not reach that gap. Any such
/// A bounds the first-order shortest loop from above (the shortest minimises
/// the nuclear norm, a semidefinite programme per pair; this is one solve).
struct ZpmDistance {
  double horizontal = 0.0, vertical = 0.0, loop = 0.0;
  double total() const { return horizontal + loop; }
};

/// Throws std::invalid_argument naming a or b unless they have n_joints finite entries.
ZpmDistance zpm_distance(const PerturbationMap& map, const Eigen::Ref<const Eigen::VectorXd>& a,
                         const Eigen::Ref<const Eigen::VectorXd>& b, double rank_tolerance = kDefaultRankTolerance);

/// The estimate of zpm_distance for many displacements from brackets taken
/// once, at a shape near all of them: what a planner ranks the neighbours of
/// one vertex by. Holds its scratch and the brackets' decomposition; not
/// shared between threads.
class ZpmDistanceEstimate {
 public:
  explicit ZpmDistanceEstimate(const PerturbationMap& map, double rank_tolerance = kDefaultRankTolerance);
  /// Takes the brackets at q (n_joints entries, finite: not checked here);
  /// a no-op when q is the shape of the last call.
  void at(const Eigen::Ref<const Eigen::VectorXd>& q);
  /// The estimate for the displacement gap = b - a with a, b near the shape of at().
  ZpmDistance of(const Eigen::Ref<const Eigen::VectorXd>& gap) const;
  /// A bound below of(gap).total() at a fraction of its cost (no solve, no
  /// SVD): the horizontal part plus the loop of the least nuclear norm any
  /// skew A with F A = vertical can have, 2 |vertical| / sigma_max(F). What a
  /// search for the cheapest of many gaps skips by.
  double lower_bound(const Eigen::Ref<const Eigen::VectorXd>& gap) const;
  /// The area matrix of the loop that estimate prices (k x k, skew, on the
  /// basis): sum_{i<j} areas_ij F_ij is the vertical part of gap. False, and
  /// areas untouched, when that part is negligible or the first brackets do
  /// not reach it.
  bool loop_areas(const Eigen::Ref<const Eigen::VectorXd>& gap, Eigen::MatrixXd& areas) const;
  /// N at the shape of at(), n x k, orthonormal.
  const Eigen::MatrixXd& basis() const { return basis_; }

 private:
  /// The part of gap across the ZPM at the shape; along, its coordinates on the basis.
  Eigen::VectorXd across(const Eigen::Ref<const Eigen::VectorXd>& gap, Eigen::VectorXd& along) const;
  /// loop_areas for the vertical part itself, not negligible.
  bool areas_for(const Eigen::VectorXd& vertical, Eigen::MatrixXd& areas) const;

  const PerturbationMap* map_;
  double rank_tolerance_;
  std::unique_ptr<PerturbationMap::Scratch> scratch_;  ///< the map's, for every at()
  Eigen::VectorXd shape_;     ///< of the last at()
  Eigen::MatrixXd basis_;     ///< N at the shape
  Eigen::MatrixXd brackets_;  ///< F at the shape
  double largest_bracket_ = 0.0;  ///< sigma_max(F)
  Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> vertical_;  ///< of F
};

}  // namespace zpm
