#include "zpm/math/null_space.hpp"
#include "zpm/math/checks.hpp"

#include <cmath>
#include <stdexcept>

namespace zpm {

int null_space_basis(const Eigen::Ref<const Eigen::MatrixXd>& s, double rank_tolerance, Eigen::MatrixXd& basis) {
  const Eigen::Index n = s.cols();
  if (s.rows() == 0) {
    basis.setIdentity(n, n);
    return 0;
  }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(s, Eigen::ComputeFullV);
  const auto& sigma = svd.singularValues();  // sorted, largest first
  int rank = 0;
  if (sigma.size() > 0 && sigma[0] > 0.0)
    while (rank < sigma.size() && sigma[rank] > rank_tolerance * sigma[0]) ++rank;
  basis = svd.matrixV().rightCols(n - rank);
  return rank;
}

NullSpaceProjector::NullSpaceProjector(int n_joints, double rank_tolerance)
    : rank_tolerance_(rank_tolerance), basis_(n_joints, n_joints) {
  if (!(rank_tolerance > 0.0 && rank_tolerance < 1.0))
    throw std::invalid_argument("rank_tolerance must be in (0, 1)");
}

bool NullSpaceProjector::inverse_gram(const Eigen::Ref<const Eigen::MatrixXd>& s, Small& inverse) {
  const Eigen::Index r = s.rows();
  if (r > kMaxRows) throw std::invalid_argument("s must have at most 6 rows, got " + std::to_string(r));
  Small gram(r, r);
  gram.noalias() = s.lazyProduct(s.transpose());
  const Eigen::LLT<Small> llt(gram);
  inverse = Small::Identity(r, r);
  if (r > 0 && llt.info() == Eigen::Success) llt.solveInPlace(inverse);
  const double condition_bound = gram.norm() * inverse.norm();
  return r > 0 && llt.info() == Eigen::Success && std::isfinite(condition_bound) && condition_bound <= kMaxGramCondition;
}

int NullSpaceProjector::project(const Eigen::Ref<const Eigen::MatrixXd>& s,
                                const Eigen::Ref<const Eigen::VectorXd>& delta, Eigen::Ref<Eigen::VectorXd> out) {
  const Eigen::Index n = basis_.rows();
  if (s.rows() > kMaxRows) throw std::invalid_argument("s must have at most 6 rows, got " + std::to_string(s.rows()));
  require_size("s columns", s.cols(), n);
  require_size("delta", delta.size(), n);
  require_size("out", out.size(), n);
  const Eigen::Index r = s.rows();
  Small inverse;
  used_fallback_ = !inverse_gram(s, inverse);
  if (!used_fallback_) {
    SmallVector sd(r), w(r);
    sd.noalias() = s * delta;
    w.noalias() = inverse * sd;
    out = delta;
    out.noalias() -= s.transpose() * w;
    return static_cast<int>(r);
  }
  const int rank = null_space_basis(s, rank_tolerance_, basis_);
  out.noalias() = basis_ * (basis_.transpose() * delta);
  return rank;
}

}  // namespace zpm
