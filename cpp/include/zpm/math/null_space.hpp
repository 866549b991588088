/// @file
/// The zero-perturbation manifold at a shape: the null space of the selected
/// rows S (r x n, r <= 6: an SE(2) or SE(3) base) of P(theta).
#pragma once

#include <Eigen/Core>
#include <Eigen/Cholesky>
#include <Eigen/SVD>

#include "zpm/math/range.hpp"

namespace zpm {

/// Singular values below rank_tolerance times the largest count as zero.
constexpr double kDefaultRankTolerance = 1e-9;
/// Every rank tolerance's range, from Python to the planner's settings: above
/// 0.5 a map's second singular value would count as zero against a first of
/// only twice its size; below 1e-16 rounding counts as rank.
constexpr ParameterRange kRankToleranceRange{1e-16, 1e-10, 0.5};

/// The paper's method: the right singular vectors of S past its numerical
/// rank, from Eigen::JacobiSVD. Writes an orthonormal n x (n - rank) basis and
/// returns the rank (0 if S is zero). Throws std::invalid_argument naming
/// rank_tolerance outside kRankToleranceRange.
int null_space_basis(const Eigen::Ref<const Eigen::MatrixXd>& s, double rank_tolerance, Eigen::MatrixXd& basis);

/// Projects vectors onto null(S) as delta - S^T (S S^T)^-1 S delta, at O(r n)
/// instead of a full SVD. The Gram matrix G = S S^T squares S's condition
/// number, so when the bound |G|_F |G^-1|_F (at most r cond(G)) exceeds
/// kMaxGramCondition the projector falls back to the SVD basis with the same
/// rank tolerance: it never trusts the inverse of a near-singular Gram matrix.
class NullSpaceProjector {
 public:
  static constexpr double kMaxGramCondition = 1e6;
  static constexpr int kMaxRows = 6;

  /// Throws std::invalid_argument naming rank_tolerance outside kRankToleranceRange.
  explicit NullSpaceProjector(int n_joints, double rank_tolerance = kDefaultRankTolerance);

  /// out = projection of delta onto null(s); returns rank(s). Throws
  /// std::invalid_argument naming the argument unless s is r x n_joints with
  /// r <= kMaxRows and delta and out have n_joints entries.
  int project(const Eigen::Ref<const Eigen::MatrixXd>& s, const Eigen::Ref<const Eigen::VectorXd>& delta,
              Eigen::Ref<Eigen::VectorXd> out);

  /// Whether the last call took the SVD fallback.
  bool used_fallback() const { return used_fallback_; }

  using Small = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxRows, kMaxRows>;
  using SmallVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxRows, 1>;

  /// inverse = (S S^T)^-1 (r x r, resized) where that Gram matrix passes the
  /// condition bound above; false where project would fall back to the SVD.
  static bool inverse_gram(const Eigen::Ref<const Eigen::MatrixXd>& s, Small& inverse);

 private:
  double rank_tolerance_;
  Eigen::MatrixXd basis_;
  bool used_fallback_ = false;
};

}  // namespace zpm
