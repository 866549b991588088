// ZPM-RRT as an OMPL planner: parameters, a solved emplacement, the path's
// properties, planner data, and clear().
#include <gtest/gtest.h>
#include <ompl/base/PlannerData.h>
#include <ompl/base/goals/GoalStates.h>
#include <ompl/geometric/SimpleSetup.h>

#include "zpm/base_integration.hpp"
#include "zpm/ompl_space.hpp"
#include "zpm/scenario.hpp"
#include "zpm/zpm_rrt.hpp"

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace {

// Emplacement-1 with seed 8: exact mode solves it in about 0.3 s, so the
// sanitized build (several times slower) stays well inside the time limit.
struct Problem {
  zpm::Scenario scene = zpm::load_emplacement(ZPM_DATA_DIR "/emplacement.json", 1);
  og::SimpleSetup setup{zpm::make_space_information(scene.world, 8)};
  std::shared_ptr<zpm::ZPMRRT> planner = std::make_shared<zpm::ZPMRRT>(setup.getSpaceInformation(), scene.model);

  Problem() {
    planner->setLocalSeed(8);
    setup.setPlanner(planner);
    zpm::define_problem(*setup.getProblemDefinition(), scene.goal, scene.starts);
  }
};

}  // namespace

TEST(ZPMRRT, DeclaresItsParameters) {
  Problem problem;
  for (const char* name : {"dt", "vertex_spacing", "start_bias", "alpha", "max_extension", "smoothing_passes"})
    EXPECT_TRUE(problem.planner->params().hasParam(name)) << name;
  EXPECT_TRUE(problem.planner->params().setParam("alpha", "0.4"));
  EXPECT_DOUBLE_EQ(problem.planner->getAlpha(), 0.4);
}

TEST(ZPMRRT, SolvesEmplacementOnTheManifold) {
  Problem problem;
  ASSERT_EQ(problem.setup.solve(60.0), ob::PlannerStatus::EXACT_SOLUTION);
  const og::PathGeometric& path = problem.setup.getSolutionPath();
  const int n = problem.scene.model->chain().n_joints();
  // OMPL order: the goal shape first, a start shape last.
  EXPECT_EQ(zpm::as_vector(path.getState(0), n), problem.scene.goal);
  bool ends_on_start = false;
  for (Eigen::Index r = 0; r < problem.scene.starts.rows(); ++r)
    ends_on_start |= zpm::as_vector(path.getState(path.getStateCount() - 1), n) ==
                     problem.scene.starts.row(r).transpose();
  EXPECT_TRUE(ends_on_start);
  EXPECT_TRUE(path.check());

  const std::size_t zpm_end = problem.planner->getZpmEnd();
  ASSERT_LT(zpm_end, path.getStateCount());
  zpm::RowMatrix rows(zpm_end + 1, n);
  for (std::size_t k = 0; k <= zpm_end; ++k) rows.row(k) = zpm::as_vector(path.getState(k), n);
  const zpm::RowMatrix poses = zpm::integrate_base(*problem.scene.model, rows, zpm::Pose2::Zero(), 1e-3);
  EXPECT_LT(poses.cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_EQ(zpm_end, path.getStateCount() - 1);  // exact mode: on the ZPM throughout

  ob::PlannerData data(problem.setup.getSpaceInformation());
  problem.planner->getPlannerData(data);
  EXPECT_GT(data.numVertices(), 2u);
  EXPECT_EQ(data.numStartVertices(), 1u);
  // Exact mode grows a tree from every (valid) goal state: their roots are the goal vertices.
  EXPECT_EQ(data.numGoalVertices(), static_cast<unsigned>(problem.scene.starts.rows()));

  problem.setup.clear();
  ob::PlannerData empty(problem.setup.getSpaceInformation());
  problem.planner->getPlannerData(empty);
  EXPECT_EQ(empty.numVertices(), 0u);
}

TEST(ZPMRRT, RefusesAGoalThatIsNotAStateSet) {
  Problem problem;
  problem.setup.setGoalState(ob::ScopedState<>(problem.setup.getStateSpace()));
  EXPECT_EQ(problem.setup.solve(1.0), ob::PlannerStatus::INVALID_GOAL);
}
