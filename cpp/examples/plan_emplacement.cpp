// Plans the emplacement task with ZPM-RRT through ompl::geometric::SimpleSetup.
//
//   plan_emplacement [data.json] [n_obstacles] [seconds]
//
// The tree grows from the goal shape (OMPL's start state) towards the U-shapes
// (OMPL's GoalStates); the path is printed in execution order, with the base
// drift after ZPM entry.
#include <ompl/geometric/SimpleSetup.h>

#include <ompl/util/Console.h>

#include <cstdio>
#include <string>

#include "zpm/manifold/base_integration.hpp"
#include "zpm/planar/perturbation_model.hpp"
#include "zpm/planar/scenario.hpp"
#include "zpm/planning/ompl_space.hpp"
#include "zpm/planning/zpm_rrt.hpp"

namespace ob = ompl::base;
namespace og = ompl::geometric;

int main(int argc, char** argv) {
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  const std::string path = argc > 1 ? argv[1] : ZPM_DATA_DIR "/emplacement.json";
  const int n_obstacles = argc > 2 ? std::stoi(argv[2]) : 3;
  const double seconds = argc > 3 ? std::stod(argv[3]) : 10.0;
  const zpm::Scenario scene = zpm::load_emplacement(path, n_obstacles);
  const int n = scene.model->chain().n_joints();

  og::SimpleSetup setup(zpm::make_space_information(scene.world, 1));
  auto planner = std::make_shared<zpm::ZPMRRT>(setup.getSpaceInformation(), scene.model);
  planner->setLocalSeed(1);
  setup.setPlanner(planner);
  zpm::define_problem(*setup.getProblemDefinition(), scene.goal, scene.starts);

  const ob::PlannerStatus status = setup.solve(seconds);
  std::printf("%s: %s in %.3f s\n", scene.name.c_str(), status.asString().c_str(), setup.getLastPlanComputationTime());
  if (status != ob::PlannerStatus::EXACT_SOLUTION) return 1;

  // OMPL order runs from the goal shape to a start shape; execute it reversed.
  og::PathGeometric& solution = setup.getSolutionPath();
  solution.reverse();
  zpm::RowMatrix rows(solution.getStateCount(), n);
  for (std::size_t k = 0; k < solution.getStateCount(); ++k) rows.row(k) = zpm::as_vector(solution.getState(k), n);
  const std::size_t entry = solution.getStateCount() - planner->getZpmStateCount();
  const zpm::RowMatrix poses =
      zpm::as_rows(zpm::integrate_base(*scene.model, rows.bottomRows(rows.rows() - entry), zpm::Pose2::Zero(), 1e-3));
  const Eigen::Vector3d drift = (poses.rowwise() - poses.row(0)).cwiseAbs().colwise().maxCoeff();
  std::printf("path: %zu states, length %.3f rad, ZPM entry at state %zu\n", solution.getStateCount(),
              solution.length(), entry);
  std::printf("base drift after ZPM entry: %.2e body lengths, %.2e rad\n", drift.head<2>().maxCoeff(), drift.z());
  return 0;
}
