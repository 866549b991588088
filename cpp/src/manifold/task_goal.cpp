#include "zpm/manifold/task_goal.hpp"

#include <Eigen/Cholesky>
#include <stdexcept>

#include "zpm/math/checks.hpp"

namespace zpm {

namespace {
// Levenberg-Marquardt's damping on the scaled rows, and the longest step (rad): far from the region the
// linearisation is poor, and a short step keeps the solve from jumping across the joint space.
constexpr double kDamping = 1e-6;
constexpr double kLongestStep = 0.2;
}  // namespace

std::optional<Eigen::VectorXd> solve_task(const TaskMap& task, const ShapeValidity& world,
                                          const Eigen::Ref<const Eigen::VectorXd>& seed, int iterations) {
  const int n = task.n_joints();
  require_size("seed", seed.size(), n);
  require_size("world", world.n_joints(), n);
  const RowMatrix& limits = world.joint_limits();
  auto scratch = task.make_scratch();
  Eigen::VectorXd q = seed.cwiseMax(limits.col(0)).cwiseMin(limits.col(1));
  Eigen::VectorXd residual(task.n_rows()), step(n);
  Eigen::MatrixXd jacobian(task.n_rows(), n);
  for (int k = 0; k < iterations; ++k) {
    task.evaluate(q, *scratch, residual, jacobian);
    if (task.error(residual) <= 1.0) {
      auto query = world.make_scratch();
      if (world.is_valid(q, *query)) return q;
      return std::nullopt;
    }
    task.scale(jacobian);
    task.scale(residual);
    const double weight = jacobian.squaredNorm() / task.n_rows();
    Eigen::MatrixXd normal = jacobian * jacobian.transpose();
    normal.diagonal().array() += kDamping * kDamping * weight;
    step.noalias() = jacobian.transpose() * normal.ldlt().solve(residual);
    if (!step.allFinite()) return std::nullopt;
    if (const double length = step.norm(); length > kLongestStep) step *= kLongestStep / length;
    q = (q + step).cwiseMax(limits.col(0)).cwiseMin(limits.col(1));
  }
  return std::nullopt;
}

}  // namespace zpm
