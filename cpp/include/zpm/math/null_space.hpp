/// @file
/// The zero-perturbation manifold at a shape: the null space of the selected
/// rows S (r x n, r <= 6: an SE(2) or SE(3) base) of P(theta).
#pragma once

#include <Eigen/Core>
#include <Eigen/Cholesky>
#include <Eigen/SVD>

namespace zpm {

/// Singular values below rank_tolerance times the largest count as zero.
constexpr double kDefaultRankTolerance = 1e-9;

/// The paper's method: the right singular vectors of S past its numerical
/// rank, from Eigen::JacobiSVD. Writes an orthonormal n x (n - rank) basis and
/// returns the rank (0 if S is zero).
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
