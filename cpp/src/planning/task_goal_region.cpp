#include "zpm/planning/task_goal_region.hpp"

#include <limits>
#include <stdexcept>

#include "zpm/manifold/task_goal.hpp"
#include "zpm/planning/ompl_space.hpp"

namespace zpm {

namespace ob = ompl::base;

TaskGoalRegion::TaskGoalRegion(const ob::SpaceInformationPtr& si, std::shared_ptr<const TaskMap> task,
                               std::shared_ptr<const ShapeValidity> world)
    : ob::GoalSampleableRegion(si), task_(std::move(task)), world_(std::move(world)) {
  if (!task_) throw std::invalid_argument("task must not be null");
  if (!world_) throw std::invalid_argument("world must not be null");
  const int n = static_cast<int>(si->getStateDimension());
  if (task_->n_joints() != n || world_->n_joints() != n)
    throw std::invalid_argument("task and world must have the space's joint count");
  setThreshold(1.0);
  scratch_ = task_->make_scratch();
}

void TaskGoalRegion::sampleGoal(ob::State* state) const {
  const int n = task_->n_joints();
  std::lock_guard<std::mutex> lock(mutex_);
  if (!sampler_) sampler_ = si_->allocStateSampler();
  for (int k = 0; k < kSeedsPerSample; ++k) {
    sampler_->sampleUniform(state);
    if (const auto found = solve_task(*task_, *world_, as_vector(state, n))) {
      as_vector(state, n) = *found;
      return;
    }
  }
}

unsigned int TaskGoalRegion::maxSampleCount() const { return std::numeric_limits<unsigned int>::max(); }

double TaskGoalRegion::distanceGoal(const ob::State* state) const {
  const int n = task_->n_joints();
  Eigen::VectorXd residual(task_->n_rows());
  Eigen::MatrixXd jacobian(task_->n_rows(), n);
  std::lock_guard<std::mutex> lock(mutex_);
  task_->evaluate(as_vector(state, n), *scratch_, residual, jacobian);
  return task_->error(residual);
}

}  // namespace zpm
