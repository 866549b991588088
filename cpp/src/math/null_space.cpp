#include "zpm/math/null_space.hpp"
#include "zpm/math/checks.hpp"

#include <Eigen/LU>
#include <cmath>
#include <stdexcept>

namespace zpm {

int null_space_basis(const Eigen::Ref<const Eigen::MatrixXd>& s, double rank_tolerance, Eigen::MatrixXd& basis) {
  kRankToleranceRange.check("rank_tolerance", rank_tolerance);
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
  kRankToleranceRange.check("rank_tolerance", rank_tolerance);
}

namespace {

// Fixed-size for each row count, and by cofactors up to 4 rows: an LLT solve
// against the identity takes Eigen's general triangular-solve path, which was
// a third of a ZPM step. A singular Gram matrix fails the determinant or the bound.
template <int R>
bool fixed_inverse_gram(const Eigen::Ref<const Eigen::MatrixXd>& s, NullSpaceProjector::Small& inverse) {
  using Square = Eigen::Matrix<double, R, R>;
  const Square gram = s.lazyProduct(s.transpose());
  Square inverted = Square::Identity();
  bool definite;
  if constexpr (R <= 4) {
    definite = gram.determinant() > 0.0;
    if (definite) inverted = gram.inverse();
  } else {
    const Eigen::LLT<Square> llt(gram);
    definite = llt.info() == Eigen::Success;
    if (definite) llt.solveInPlace(inverted);
  }
  inverse = inverted;
  const double condition_bound = gram.norm() * inverted.norm();
  return definite && std::isfinite(condition_bound) && condition_bound <= NullSpaceProjector::kMaxGramCondition;
}

}  // namespace

bool NullSpaceProjector::inverse_gram(const Eigen::Ref<const Eigen::MatrixXd>& s, Small& inverse) {
  switch (s.rows()) {
    case 1: return fixed_inverse_gram<1>(s, inverse);
    case 2: return fixed_inverse_gram<2>(s, inverse);
    case 3: return fixed_inverse_gram<3>(s, inverse);
    case 4: return fixed_inverse_gram<4>(s, inverse);
    case 5: return fixed_inverse_gram<5>(s, inverse);
    case 6: return fixed_inverse_gram<6>(s, inverse);
    case 0: inverse.resize(0, 0); return false;
  }
  throw std::invalid_argument("s must have at most 6 rows, got " + std::to_string(s.rows()));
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
