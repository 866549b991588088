/// @file
/// Shapes on a task's goal region: damped least squares on the task from a
/// seed shape, inside the joint limits, kept only if valid. No ZPM is
/// involved: these are the goal shapes an exact connection may aim at, and
/// the goals of the planners that know nothing of the ZPM.
#pragma once

#include <Eigen/Core>
#include <optional>

#include "zpm/manifold/shape_validity.hpp"
#include "zpm/manifold/task_map.hpp"

namespace zpm {

/// Iterations of the least squares before a seed is given up.
inline constexpr int kGoalSolveIterations = 200;

/// A valid shape on the task's goal region (TaskMap::error at most 1)
/// reached from seed, or none if the solve stalls, leaves nothing valid, or
/// the sizes differ (std::invalid_argument).
std::optional<Eigen::VectorXd> solve_task(const TaskMap& task, const ShapeValidity& world,
                                          const Eigen::Ref<const Eigen::VectorXd>& seed,
                                          int iterations = kGoalSolveIterations);

}  // namespace zpm
