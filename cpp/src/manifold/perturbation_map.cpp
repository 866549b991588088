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
