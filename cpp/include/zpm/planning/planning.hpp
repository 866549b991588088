/// @file
/// One planning attempt on a scene: the entry point the Python API, the
/// examples and the benchmarks share. It builds the OMPL problem (start state:
/// the goal shape; goal: GoalStates of the acceptable start shapes), runs
/// ZPM-RRT or OMPL's RRT, and returns the path in execution order.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "zpm/manifold/perturbation_map.hpp"
#include "zpm/manifold/task_map.hpp"
#include "zpm/math/types.hpp"

namespace zpm {

class ShapeValidity;

struct PlanRequest {
  std::shared_ptr<const PerturbationMap> model;
  std::shared_ptr<const ShapeValidity> world;
  Eigen::VectorXd goal;                       ///< the shape to reach precisely (the tree's root); empty with a task
  /// A goal region instead of (or around) the goal shape: the tree's root is then a shape on it (goal, or one
  /// solve_task finds from the start shapes, else from random shapes), and ZPM-RRT in exact mode lands on it.
  std::shared_ptr<const TaskMap> task;
  RowMatrix starts;                           ///< acceptable start shapes, one per row
  std::string planner = "zpm-rrt";            ///< "zpm-rrt", "zpm-rrt*" or "rrt"
  std::map<std::string, std::string> params;  ///< planner parameters by their declared names (planner_parameters)
  std::uint32_t seed = 0;
  double time_limit = 10.0;                   ///< seconds
  double resolution = 0.0;                    ///< rad; segments off the ZPM are cut to this length (0: ZPM-RRT's dt)
  std::function<bool()> interrupt;            ///< polled by the planner; true stops it
};

/// One attempt of plan_once: its path and measures. zpm.plan in Python retries
/// attempts and gathers them into a PlanResult.
struct PlanAttempt {
  bool solved = false;
  std::string status;       ///< OMPL's status ("Exact solution", "Timeout", ...), or why a solution was refused
  bool refused = false;     ///< the planner refused the problem (no usable goal or start shape): no retry can help
  RowMatrix path;           ///< k x n, from starts.row(start_index) to goal
  Eigen::VectorXd goal;     ///< the shape the path ends on: the request's goal, or where it landed on the task
  std::size_t landings = 0; ///< landings on the task's region tried (ZPM-RRT, exact mode)
  int start_index = -1;
  int zpm_entry = 0;        ///< path.row(zpm_entry) onwards lies on the ZPM (0 for RRT, which does not claim it)
  bool exact = false;       ///< ZPM-RRT's path lies on the ZPM from the start shape to the goal (zpm_entry 0)
  double smoothing_reduction = 0.0;  ///< rad of arc ZPM smoothing removed (ZPM-RRT)
  double planning_time = 0.0;
  std::size_t tree_size = 0;
  std::map<std::string, std::string> params;  ///< every parameter of the planner as used
  /// ZPM-RRT*: (seconds into planning, arc of the best path) at each improvement.
  std::vector<std::pair<double, double>> cost_history;
};

/// Names accepted by PlanRequest::planner.
const std::vector<std::string>& planner_names();

/// A parameter a planner declares: its name, default value and OMPL range
/// suggestion ("low:step:high", or the allowed values separated by commas).
struct PlannerParameter {
  std::string name, default_value, range, description;
};

/// Every parameter `planner` declares, by name. Throws std::invalid_argument
/// for an unknown planner.
std::vector<PlannerParameter> planner_parameters(const std::string& planner);

/// Checks `params` as plan_once would, without planning: throws
/// std::invalid_argument naming an unknown planner, an undeclared parameter or
/// a value outside its declared range.
void check_planner_parameters(const std::string& planner, const std::map<std::string, std::string>& params);

/// Throws std::invalid_argument, naming the argument, for a missing model or
/// world, a model and world of different joint counts, goal or starts of the wrong
/// size or not finite (goal may be empty with a task), a task of another joint count, an unknown planner, an unknown parameter or one out of
/// its declared range, a time_limit that is not positive or a negative resolution.
/// ZPM-RRT* runs until time_limit (or interrupt), returning the best path found.
PlanAttempt plan_once(const PlanRequest& request);

}  // namespace zpm
