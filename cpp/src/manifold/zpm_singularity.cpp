#include "zpm/manifold/zpm_singularity.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <vector>

#include "zpm/math/checks.hpp"

namespace zpm {

namespace {
// Central-difference step (rad) for dS/dq: truncation O(h^2) and rounding
// O(eps / h) both near 1e-10 relative.
constexpr double kDifferenceStep = 1e-6;
// Q counts as definite when its eigenvalues share a sign and the smallest in
// magnitude exceeds this fraction of the largest: far above the differences'
// error, far below the 1e-3 of the swimmer's isolated U-shape.
constexpr double kDefiniteMargin = 1e-6;
}  // namespace

bool isolated_on_zpm(const PerturbationMap& map, const Eigen::Ref<const Eigen::VectorXd>& q, double rank_tolerance) {
  require_size("q", q.size(), map.n_joints());
  require_finite("q", q);
  const int n = map.n_joints(), r = map.n_selected();
  const auto scratch = map.make_scratch();
  Eigen::MatrixXd rows(r, n);
  map.selected_rows(q, *scratch, rows);
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(rows, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::VectorXd& singular = svd.singularValues();
  if (!(singular(0) > 0.0)) return false;  // S = 0: every direction is zero-perturbation
  const int rank = static_cast<int>((singular.array() > rank_tolerance * singular(0)).count());
  if (rank == r) return false;
  const Eigen::MatrixXd null = svd.matrixV().rightCols(n - rank);
  // derivatives[i] = dS/dq_i
  std::vector<Eigen::MatrixXd> derivatives(n, Eigen::MatrixXd(r, n));
  Eigen::MatrixXd minus(r, n);
  Eigen::VectorXd probe = q;
  for (int i = 0; i < n; ++i) {
    probe(i) = q(i) + kDifferenceStep;
    map.selected_rows(probe, *scratch, derivatives[i]);
    probe(i) = q(i) - kDifferenceStep;
    map.selected_rows(probe, *scratch, minus);
    probe(i) = q(i);
    derivatives[i] = (derivatives[i] - minus) / (2.0 * kDifferenceStep);
  }
  Eigen::MatrixXd form(n, n);
  for (int k = rank; k < r; ++k) {
    const Eigen::VectorXd y = svd.matrixU().col(k);
    for (int i = 0; i < n; ++i) form.row(i) = y.transpose() * derivatives[i];
    const Eigen::MatrixXd restricted = null.transpose() * (0.5 * (form + form.transpose())) * null;
    const Eigen::VectorXd eigenvalues = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(restricted).eigenvalues();
    const double largest = eigenvalues.cwiseAbs().maxCoeff();
    if (largest > 0.0 && eigenvalues(0) * eigenvalues(eigenvalues.size() - 1) > 0.0 &&
        eigenvalues.cwiseAbs().minCoeff() > kDefiniteMargin * largest)
      return true;
  }
  return false;
}

}  // namespace zpm
