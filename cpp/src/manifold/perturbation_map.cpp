#include "zpm/manifold/perturbation_map.hpp"
#include "zpm/math/checks.hpp"

#include <algorithm>
#include <bitset>
#include <chrono>
#include <stdexcept>
#include <string>
#include <vector>

namespace zpm {

PerturbationMap::PerturbationMap(int n_joints, int n_rows, unsigned selected)
    : n_joints_(n_joints),
      n_rows_(n_rows),
      components_(selected),
      n_selected_(static_cast<int>(std::bitset<32>(selected).count())) {
  if (n_joints < 1) throw std::invalid_argument("a perturbation map needs at least one joint");
  if (n_rows < 1 || n_rows > 6) throw std::invalid_argument("a base has 1 to 6 components");
  if (selected == 0 || selected >= (1u << n_rows))
    throw std::invalid_argument("components must name at least one of the base's " + std::to_string(n_rows) +
                                " components and no other");
}

void PerturbationMap::check_query(const Eigen::Ref<const Eigen::VectorXd>& q,
                                  const Eigen::Ref<const Eigen::MatrixXd>& rows) const {
  require_size("q", q.size(), n_joints_);
  require_shape("rows", rows.rows(), rows.cols(), n_selected_, n_joints_);
}

void PerturbationMap::check_derivative_query(const Eigen::Ref<const Eigen::VectorXd>& q,
                                             const Eigen::Ref<const Eigen::MatrixXd>& rows,
                                             const Eigen::Ref<const Eigen::MatrixXd>& derivative) const {
  check_query(q, rows);
  require_shape("derivative", derivative.rows(), derivative.cols(), n_selected_,
                static_cast<Eigen::Index>(n_joints_) * n_joints_);
}

void PerturbationMap::select_rows(const Eigen::Ref<const Eigen::MatrixXd>& full, Eigen::Ref<Eigen::MatrixXd> rows) const {
  require_size("p rows", full.rows(), n_rows_);
  require_shape("rows", rows.rows(), rows.cols(), n_selected_, full.cols());
  int r = 0;
  for (int c = 0; c < n_rows_; ++c)
    if (components_ & (1u << c)) rows.row(r++) = full.row(c);
}

void PerturbationMap::selected_rows_derivative(const Eigen::Ref<const Eigen::VectorXd>& q, Scratch& scratch,
                                               Eigen::Ref<Eigen::MatrixXd> rows,
                                               Eigen::Ref<Eigen::MatrixXd> derivative) const {
  check_derivative_query(q, rows, derivative);
  selected_rows(q, scratch, rows);
  fourth_order_difference(
      [&](const Eigen::VectorXd& at, Eigen::Ref<Eigen::MatrixXd> out) { selected_rows(at, scratch, out); }, q,
      derivative);
}

void fourth_order_difference(const std::function<void(const Eigen::VectorXd&, Eigen::Ref<Eigen::MatrixXd>)>& value,
                             const Eigen::Ref<const Eigen::VectorXd>& q, Eigen::Ref<Eigen::MatrixXd> derivative) {
  const Eigen::Index n = q.size(), m = n > 0 ? derivative.cols() / n : 0;
  if (n == 0 || derivative.cols() != n * m) throw std::invalid_argument("derivative must have a block per entry of q");
  constexpr double h = 1e-3;
  static constexpr double offsets[4] = {-2.0, -1.0, 1.0, 2.0};
  static constexpr double weights[4] = {1.0 / 12.0, -8.0 / 12.0, 8.0 / 12.0, -1.0 / 12.0};
  Eigen::VectorXd shifted = q;
  Eigen::MatrixXd at(derivative.rows(), m);
  for (Eigen::Index j = 0; j < n; ++j) {
    auto block = derivative.middleCols(j * m, m);
    block.setZero();
    for (int k = 0; k < 4; ++k) {
      shifted[j] = q[j] + offsets[k] * h;
      value(shifted, at);
      block += (weights[k] / h) * at;
    }
    shifted[j] = q[j];
  }
}

double time_selected_rows(const PerturbationMap& map, const Eigen::Ref<const Eigen::VectorXd>& q, int calls,
                          int batches) {
  if (calls < 1 || batches < 1) throw std::invalid_argument("calls and batches must be at least 1");
  const std::unique_ptr<PerturbationMap::Scratch> scratch = map.make_scratch();
  Eigen::MatrixXd rows(map.n_selected(), map.n_joints());
  map.selected_rows(q, *scratch, rows);  // warm: first-touch of the scratch
  std::vector<double> seconds(static_cast<std::size_t>(batches));
  for (double& batch : seconds) {
    const auto start = std::chrono::steady_clock::now();
    for (int i = 0; i < calls; ++i) map.selected_rows(q, *scratch, rows);  // virtual, so never elided
    batch = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() / calls;
  }
  std::nth_element(seconds.begin(), seconds.begin() + batches / 2, seconds.end());
  return seconds[static_cast<std::size_t>(batches / 2)];
}

}  // namespace zpm
