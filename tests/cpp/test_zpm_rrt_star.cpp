// ZPM-RRT* as an OMPL planner: its parameters, the improving solutions it
// publishes on the manifold, and its trees' costs after rewiring.
#include <gtest/gtest.h>
#include <ompl/base/goals/GoalStates.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/geometric/SimpleSetup.h>

#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "zpm/manifold/base_integration.hpp"
#include "zpm/planar/collision_world.hpp"
#include "zpm/planar/perturbation_model.hpp"
#include "zpm/planar/scenario.hpp"
#include "zpm/planning/ompl_space.hpp"
#include "zpm/planning/zpm_path_optimization.hpp"
#include "zpm/planning/zpm_rrt_star.hpp"
#include "zpm/planning/zpm_smoothing.hpp"

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace {

// The planner's trees, open to the test.
class InspectedRRTstar : public zpm::ZPMRRTstar {
 public:
  using ZPMRRTstar::ZPMRRTstar;

  // Largest |cost - (parent's cost + arc of the edge)| over both kinds of tree,
  // and whether every vertex is among its parent's children exactly once.
  std::pair<double, bool> costConsistency() const {
    const int n = model_->n_joints();
    std::vector<Motion*> motions;
    nn_->list(motions);
    std::vector<Motion*> goal_side;
    goal_trees_->list(goal_side);
    motions.insert(motions.end(), goal_side.begin(), goal_side.end());
    double worst = 0.0;
    bool linked = true;
    for (const Motion* m : motions) {
      if (m->parent == nullptr) {
        worst = std::max(worst, std::abs(m->cost));
        continue;
      }
      const double edge = zpm::polyline_length(zpm::as_vector(m->parent->state, n), m->arc, zpm::as_vector(m->state, n));
      worst = std::max(worst, std::abs(m->cost - (m->parent->cost + edge)));
      linked &= std::count(m->parent->children.begin(), m->parent->children.end(), m) == 1;
    }
    return {worst, linked};
  }
};

// The largest base motion (any pose component) along states taken in order, by the base's integration:
// a different computation from the connector's shooting.
double largest_base_motion(const zpm::PerturbationModel& model, const std::vector<Eigen::VectorXd>& states) {
  zpm::RowMatrix rows(states.size(), model.chain().n_joints());
  for (std::size_t k = 0; k < states.size(); ++k) rows.row(k) = states[k];
  return zpm::as_rows(zpm::integrate_base(model, rows, zpm::Pose2::Zero(), 1e-3)).cwiseAbs().maxCoeff();
}

std::vector<Eigen::VectorXd> states_of(const og::PathGeometric& path, int n) {
  std::vector<Eigen::VectorXd> states;
  for (std::size_t k = 0; k < path.getStateCount(); ++k) states.push_back(zpm::as_vector(path.getState(k), n));
  return states;
}

// Emplacement-1, seed 8 (as test_zpm_rrt.cpp), planned until the trees hold
// `vertices` after a first solution: the same run whatever the machine's speed.
struct StarProblem {
  zpm::Scenario scene = zpm::load_emplacement(ZPM_DATA_DIR "/emplacement.json", 1);
  og::SimpleSetup setup{zpm::make_space_information(scene.world, 8)};
  std::shared_ptr<InspectedRRTstar> planner =
      std::make_shared<InspectedRRTstar>(setup.getSpaceInformation(), scene.model);
  zpm::CollisionWorld::Scratch query{*scene.world};
  // The scene's motion check, for the path functions the planner calls.
  const zpm::MotionCheck valid = [this](const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
    return scene.world->is_motion_valid(a, b, query);
  };

  StarProblem() {
    planner->setLocalSeed(8);
    setup.setPlanner(planner);
    zpm::define_problem(*setup.getProblemDefinition(), scene.goal, scene.starts);
  }

  // The published path as two vertices, every other state on the arc between them.
  zpm::ZpmPath firstPath() const {
    const og::PathGeometric& solution = setup.getSolutionPath();
    const int n = scene.model->chain().n_joints();
    zpm::ZpmPath path;
    path.vertices = {zpm::as_vector(solution.getState(0), n),
                     zpm::as_vector(solution.getState(solution.getStateCount() - 1), n)};
    path.arcs.emplace_back();
    for (std::size_t k = 1; k + 1 < solution.getStateCount(); ++k)
      path.arcs[0].push_back(zpm::as_vector(solution.getState(k), n));
    return path;
  }

  ob::PlannerStatus solveUntil(int vertices) {
    const auto progress = planner->getPlannerProgressProperties();
    const auto joins = progress.at("joins INTEGER"), count = progress.at("vertices INTEGER");
    return setup.solve(ob::plannerOrTerminationCondition(
        ob::timedPlannerTerminationCondition(300.0), ob::PlannerTerminationCondition([&] {
          return std::stoi(joins()) > 0 && std::stoi(count()) >= vertices;
        })));
  }
};

}  // namespace

TEST(ZPMRRTstar, DeclaresItsParametersAndNoneOfTheHopModes) {
  StarProblem problem;
  for (const char* name : {"dt", "vertex_spacing", "goal_bias", "max_extension", "connect_radius", "connect_gap",
                           "bridge_radius", "smoothing_passes", "rewire_factor", "rewire_attempts",
                           "optimization_iterations"})
    EXPECT_TRUE(problem.planner->params().hasParam(name)) << name;
  for (const char* name : {"connection", "alpha"})
    EXPECT_FALSE(problem.planner->params().hasParam(name)) << name;
  EXPECT_THROW(problem.planner->setRewireFactor(0.0), ompl::Exception);
  EXPECT_THROW(problem.planner->setRewireAttempts(21), ompl::Exception);
  EXPECT_TRUE(problem.planner->getSpecs().optimizingPaths);
  EXPECT_EQ(problem.planner->getBestCost(), std::numeric_limits<double>::infinity());
}

TEST(ZPMRRTstar, PublishesEachCheaperPathOnTheManifold) {
  StarProblem problem;
  ASSERT_EQ(problem.solveUntil(1000), ob::PlannerStatus::EXACT_SOLUTION);
  const og::PathGeometric& path = problem.setup.getSolutionPath();
  const int n = problem.scene.model->chain().n_joints();
  EXPECT_EQ(zpm::as_vector(path.getState(0), n), problem.scene.goal);
  EXPECT_TRUE(path.check());
  EXPECT_EQ(problem.planner->getZpmStateCount(), path.getStateCount());

  // Every state on the ZPM: the base, integrated along the whole path, stays put.
  EXPECT_LT(largest_base_motion(*problem.scene.model, states_of(path, n)), 1e-6);

  // The best cost is the published path's length as OMPL measures it, and only falls.
  const auto& history = problem.planner->getCostHistory();
  ASSERT_FALSE(history.empty());
  for (std::size_t k = 1; k < history.size(); ++k) {
    EXPECT_LT(history[k].second, history[k - 1].second);
    EXPECT_GE(history[k].first, history[k - 1].first);
  }
  EXPECT_NEAR(history.back().second, path.length(), 1e-9 * path.length());
  EXPECT_EQ(history.back().second, problem.planner->getBestCost());
  const std::string reported = problem.planner->getPlannerProgressProperties().at("best cost REAL")();
  EXPECT_NEAR(std::stod(reported), path.length(), 1e-5 * path.length());
}

// Shortcuts between any two states of a path, not only its vertices: each kept
// one is shorter, and the path stays valid and on the ZPM.
TEST(ZpmSmoothing, ShortcutsBetweenDenseStatesShortenAPathOnTheManifold) {
  StarProblem problem;
  ASSERT_EQ(problem.solveUntil(1), ob::PlannerStatus::EXACT_SOLUTION);
  zpm::ZpmPath path = problem.firstPath();
  const Eigen::VectorXd start = path.vertices.front(), goal = path.vertices.back();

  const zpm::MotionCheck& valid = problem.valid;
  zpm::ConnectorSettings settings;
  settings.steps = 16;  // the planner's connector
  zpm::ZpmConnector connector(problem.scene.model, settings);
  ompl::RNG rng(3);
  int kept = 0;
  double length = path.arc_length();
  for (int attempt = 0; attempt < 40; ++attempt) {
    const bool shortened = zpm::shortcut_zpm_path(path, connector, valid, rng, [] { return false; });
    kept += shortened;
    const double now = path.arc_length();
    if (shortened) EXPECT_LT(now, length);
    else EXPECT_EQ(now, length);
    length = now;
    ASSERT_EQ(path.arcs.size() + 1, path.vertices.size());
  }
  ASSERT_GT(kept, 0);  // else this run tests nothing
  EXPECT_GT(path.vertices.size(), 2u);  // kept shortcuts' ends became vertices
  EXPECT_EQ(path.vertices.front(), start);
  EXPECT_EQ(path.vertices.back(), goal);
  const std::vector<Eigen::VectorXd> states = path.dense();
  for (std::size_t k = 1; k < states.size(); ++k) EXPECT_TRUE(valid(states[k - 1], states[k])) << "segment " << k;
  EXPECT_LT(largest_base_motion(*problem.scene.model, states), 1e-6);
  EXPECT_FALSE(zpm::shortcut_zpm_path(path, connector, valid, rng, [] { return true; }));  // stopped: untouched
}

// Optimising a planned path as a whole: shorter, the same ends, every segment
// valid, and on the ZPM by the base's integration (the optimiser's midpoint
// rule holds the base to first order only; the rebuild holds it exactly).
TEST(ZpmPathOptimization, ShortensAPlannedPathKeepingItValidAndOnTheManifold) {
  StarProblem problem;
  ASSERT_EQ(problem.solveUntil(1), ob::PlannerStatus::EXACT_SOLUTION);
  zpm::ZpmPath path = problem.firstPath();
  const Eigen::VectorXd start = path.vertices.front(), goal = path.vertices.back();
  const zpm::MotionCheck& valid = problem.valid;
  zpm::ConnectorSettings connector_settings;
  connector_settings.guesses = 4;
  zpm::ZpmConnector connector(problem.scene.model, connector_settings);
  const zpm::ClearanceFunction clearance = [&](const Eigen::VectorXd& shape) {
    return problem.scene.world->clearance(shape, problem.query);
  };
  zpm::PathOptimizationSettings settings;
  settings.iterations = 40;

  // Stopped at once: untouched.
  zpm::ZpmPath untouched = path;
  EXPECT_FALSE(zpm::optimize_zpm_path(untouched, problem.scene.model, connector, valid, clearance,
                                      settings, [] { return true; }).replaced);
  EXPECT_EQ(untouched.dense(), path.dense());

  const double before = path.arc_length();
  const zpm::PathOptimization outcome = zpm::optimize_zpm_path(path, problem.scene.model, connector, valid,
                                                               clearance, settings, [] { return false; });
  ASSERT_TRUE(outcome.replaced) << "arc " << before << ", optimised " << outcome.optimised_arc;
  EXPECT_GT(outcome.iterations, 0);
  EXPECT_LT(outcome.optimised_arc, before);
  EXPECT_LT(path.arc_length(), before - 1e-9);
  EXPECT_DOUBLE_EQ(outcome.arc, path.arc_length());
  EXPECT_EQ(path.vertices.front(), start);
  EXPECT_EQ(path.vertices.back(), goal);
  ASSERT_EQ(path.arcs.size() + 1, path.vertices.size());
  const std::vector<Eigen::VectorXd> states = path.dense();
  for (std::size_t k = 1; k < states.size(); ++k) EXPECT_TRUE(valid(states[k - 1], states[k])) << "segment " << k;
  EXPECT_LT(largest_base_motion(*problem.scene.model, states), 1e-6);

  settings.rebuild_stride = 0;
  EXPECT_THROW(zpm::optimize_zpm_path(path, problem.scene.model, connector, valid, clearance, settings,
                                      [] { return false; }),
               std::invalid_argument);
}

TEST(ZPMRRTstar, RewiringKeepsEveryCostTheArcFromItsRoot) {
  StarProblem problem;
  ASSERT_EQ(problem.solveUntil(3000), ob::PlannerStatus::EXACT_SOLUTION);
  ASSERT_GT(problem.planner->getRewireCount(), 0u);  // else this run tests nothing
  const auto [worst, linked] = problem.planner->costConsistency();
  EXPECT_LT(worst, 1e-9);
  EXPECT_TRUE(linked);
  // Joins and shortcuts published over the run: the last path still ends on a start, on the ZPM.
  const og::PathGeometric& path = problem.setup.getSolutionPath();
  const int n = problem.scene.model->chain().n_joints();
  EXPECT_EQ(problem.planner->getZpmStateCount(), path.getStateCount());
  EXPECT_LT(largest_base_motion(*problem.scene.model, states_of(path, n)), 1e-6);
  problem.setup.clear();
  EXPECT_EQ(problem.planner->getRewireCount(), 0u);
  EXPECT_EQ(problem.planner->getBestCost(), std::numeric_limits<double>::infinity());
}

TEST(ZPMRRTstar, StopsOnceThePathMeetsTheObjectivesThreshold) {
  StarProblem problem;
  auto objective = std::make_shared<ob::PathLengthOptimizationObjective>(problem.setup.getSpaceInformation());
  objective->setCostThreshold(ob::Cost(1e3));  // any path will do
  problem.setup.setOptimizationObjective(objective);
  // Left alone, the run would go on to 3000 vertices (solveUntil's other stop).
  ASSERT_EQ(problem.solveUntil(3000), ob::PlannerStatus::EXACT_SOLUTION);
  const auto progress = problem.planner->getPlannerProgressProperties();
  EXPECT_LT(std::stoi(progress.at("vertices INTEGER")()), 3000);
  EXPECT_EQ(problem.planner->getCostHistory().size(), 1u);
}
