// Plans the paper's emplacement task as the paper states it, both hands on
// their targets, to the task's goal region instead of one stipulated shape.
//
//   plan_hand_goal [data.json] [n_obstacles] [seconds]
//
// ZPM-RRT (zpm::plan_once with a HandTask) lands on the region along the ZPM;
// OMPL's RRT plans to the same region through TaskGoalRegion, an
// ompl::base::GoalSampleableRegion, in SimpleSetup. Both paths are checked
// for where the hands end and how far the base moved along them.
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/rrt/RRT.h>
#include <ompl/util/Console.h>

#include <cstdio>
#include <string>

#include "zpm/planar/hand_task.hpp"
#include "zpm/planar/perturbation_model.hpp"
#include "zpm/planar/scenario.hpp"
#include "zpm/planning/ompl_space.hpp"
#include "zpm/planning/planning.hpp"
#include "zpm/planning/task_goal_region.hpp"

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace {
// The task error at the path's last row (<= 1: on the region) and the base's displacement along it.
void report(const char* name, const zpm::TaskMap& task, const zpm::PerturbationMap& model, const zpm::RowMatrix& path,
            double seconds) {
  Eigen::VectorXd residual(task.n_rows());
  Eigen::MatrixXd jacobian(task.n_rows(), task.n_joints());
  task.evaluate(path.bottomRows<1>().transpose(), *task.make_scratch(), residual, jacobian);
  std::printf("%-8s %7.3f s  %4ld rows  hand error (base held) %.1e  base displacement %.2e\n", name, seconds,
              static_cast<long>(path.rows()), residual.cwiseAbs().maxCoeff(), model.base_displacement(path));
}
}  // namespace

int main(int argc, char** argv) {
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  const std::string data = argc > 1 ? argv[1] : ZPM_DATA_DIR "/emplacement.json";
  const int n_obstacles = argc > 2 ? std::stoi(argv[2]) : 3;
  const double seconds = argc > 3 ? std::stod(argv[3]) : 10.0;
  const zpm::Scenario scene = zpm::load_emplacement(data, n_obstacles);
  const int n = scene.model->chain().n_joints();
  const auto task = std::make_shared<zpm::HandTask>(
      scene.model->chain(), zpm::Pose2::Zero(),
      std::vector<zpm::HandTarget>{{0, scene.targets.row(0).transpose()}, {1, scene.targets.row(1).transpose()}});

  zpm::PlanRequest request;
  request.model = scene.model;
  request.world = scene.world;
  request.task = task;
  request.starts = scene.starts;
  request.time_limit = seconds;
  const zpm::PlanAttempt exact = zpm::plan_once(request);
  if (!exact.solved) return std::printf("ZPM-RRT: %s\n", exact.status.c_str()), 1;
  report("ZPM-RRT", *task, *scene.model, exact.path, exact.planning_time);

  // OMPL's RRT from the first valid U-shape to the region, as any OMPL user would set it up.
  og::SimpleSetup setup(zpm::make_space_information(scene.world, 1));
  setup.setPlanner(std::make_shared<og::RRT>(setup.getSpaceInformation()));
  ob::ScopedState<> start(setup.getStateSpace());
  for (Eigen::Index k = 0; k < scene.starts.rows(); ++k) {
    zpm::as_vector(start.get(), n) = scene.starts.row(k).transpose();
    if (setup.getSpaceInformation()->isValid(start.get())) break;
  }
  setup.setStartState(start);
  setup.setGoal(std::make_shared<zpm::TaskGoalRegion>(setup.getSpaceInformation(), task, scene.world));
  if (setup.solve(seconds) != ob::PlannerStatus::EXACT_SOLUTION) return std::printf("RRT: no solution\n"), 1;
  og::PathGeometric& solution = setup.getSolutionPath();
  solution.interpolate();
  zpm::RowMatrix rows(solution.getStateCount(), n);
  for (std::size_t k = 0; k < solution.getStateCount(); ++k) rows.row(k) = zpm::as_vector(solution.getState(k), n);
  report("RRT", *task, *scene.model, rows, setup.getLastPlanComputationTime());
  return 0;
}
