#include "zpm/manifold/task_map.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace zpm {

TaskMap::TaskMap(int n_joints, std::vector<TaskRows> groups)
    : n_joints_(n_joints), n_rows_(0), groups_(std::move(groups)) {
  if (n_joints < 1) throw std::invalid_argument("n_joints must be at least 1");
  if (groups_.empty()) throw std::invalid_argument("a task needs at least one group of rows");
  for (const TaskRows& group : groups_) {
    if (group.first != n_rows_ || group.size < 1)
      throw std::invalid_argument("task rows must come in consecutive groups of at least one row");
    if (!(group.tolerance > 0.0 && group.tolerance < 1.0))
      throw std::invalid_argument("tolerance must be in (0, 1), got " + std::to_string(group.tolerance));
    n_rows_ += group.size;
  }
}

double TaskMap::error(const Eigen::Ref<const Eigen::VectorXd>& residual) const {
  double worst = 0.0;
  for (const TaskRows& group : groups_)
    worst = std::max(worst, residual.segment(group.first, group.size).norm() / group.tolerance);
  return worst;
}

void TaskMap::scale(Eigen::Ref<Eigen::MatrixXd> rows) const {
  for (const TaskRows& group : groups_) rows.middleRows(group.first, group.size) /= group.tolerance;
}

}  // namespace zpm
