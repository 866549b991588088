/// @file
/// A task's goal region as OMPL's goal: ompl::base::GoalSampleableRegion that
/// samples valid shapes on it (solve_task from uniformly sampled shapes) and
/// measures the task error as distanceGoal, for any of OMPL's planners that
/// take sampleable goals (RRT, RRTConnect, ...). ZPMRRT takes the task itself
/// (ZPMRRT::setTask) and one of these samples as its root.
#pragma once

#include <ompl/base/StateSampler.h>
#include <ompl/base/goals/GoalSampleableRegion.h>

#include <memory>
#include <mutex>

#include "zpm/manifold/shape_validity.hpp"
#include "zpm/manifold/task_map.hpp"

namespace zpm {

class TaskGoalRegion : public ompl::base::GoalSampleableRegion {
 public:
  /// Seeds tried per sampleGoal before it gives up (the state is then left invalid, as OMPL allows).
  static constexpr int kSeedsPerSample = 100;

  /// The threshold is 1: distanceGoal is the task error, at most 1 on the region (TaskMap::error).
  /// Throws std::invalid_argument for a null task or world, or joint counts that differ from the space's.
  TaskGoalRegion(const ompl::base::SpaceInformationPtr& si, std::shared_ptr<const TaskMap> task,
                 std::shared_ptr<const ShapeValidity> world);

  /// A valid shape on the region, from uniformly sampled seeds; thread-safe.
  void sampleGoal(ompl::base::State* state) const override;
  unsigned int maxSampleCount() const override;
  double distanceGoal(const ompl::base::State* state) const override;

 private:
  std::shared_ptr<const TaskMap> task_;
  std::shared_ptr<const ShapeValidity> world_;
  mutable std::mutex mutex_;  ///< guards the sampler and the task's scratch
  mutable ompl::base::StateSamplerPtr sampler_;
  mutable std::unique_ptr<TaskMap::Scratch> scratch_;
};

}  // namespace zpm
