// ZPM-RRT as an OMPL planner: parameters, a solved emplacement, the path's
// properties, planner data, clear(), and a second solve for other goal states.
#include <gtest/gtest.h>
#include <ompl/base/PlannerData.h>
#include <ompl/base/goals/GoalStates.h>
#include <ompl/datastructures/NearestNeighborsLinear.h>
#include <ompl/geometric/SimpleSetup.h>

#include <cmath>

#include "helpers.hpp"
#include "zpm/manifold/zpm_singularity.hpp"
#include "zpm/manifold/base_integration.hpp"
#include "zpm/manifold/brackets.hpp"
#include "zpm/manifold/zpm_steering.hpp"
#include "zpm/planar/collision_world.hpp"
#include "zpm/planar/perturbation_model.hpp"
#include "zpm/planar/scenario.hpp"
#include "zpm/planning/ompl_space.hpp"
#include "zpm/planning/planning.hpp"
#include "zpm/planning/zpm_rrt.hpp"
#include "zpm/planning/zpm_rrt_star.hpp"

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
  for (const char* name : {"dt", "vertex_spacing", "goal_bias", "alpha", "max_extension", "smoothing_passes",
                           "connection", "connect_radius", "connect_gap", "bridge_radius"})
    EXPECT_TRUE(problem.planner->params().hasParam(name)) << name;
  EXPECT_TRUE(problem.planner->params().setParam("alpha", "0.4"));
  EXPECT_DOUBLE_EQ(problem.planner->getAlpha(), 0.4);
}

TEST(ZPMRRT, SettersRefuseValuesOutsideTheirDeclaredRanges) {
  Problem problem;
  zpm::ZPMRRT& planner = *problem.planner;
  EXPECT_THROW(planner.setAlpha(-1.0), ompl::Exception);
  EXPECT_THROW(planner.setStepSize(std::nan("")), ompl::Exception);
  EXPECT_THROW(planner.setGoalBias(1.5), ompl::Exception);
  EXPECT_THROW(planner.setSmoothingPasses(11), ompl::Exception);
  EXPECT_THROW(planner.setConnection("straight"), ompl::Exception);
  EXPECT_DOUBLE_EQ(planner.getAlpha(), 0.5);  // unchanged by the refused values
  EXPECT_EQ(planner.getConnection(), "exact");
  try {
    planner.setConnectRadius(-0.5);
    FAIL() << "connect_radius -0.5 accepted";
  } catch (const ompl::Exception& error) {
    EXPECT_NE(std::string(error.what()).find("connect_radius"), std::string::npos) << error.what();
  }
  // Each declared range is the one the setter enforces: its ends pass, just past them fails.
  for (const auto& [name, param] : planner.params().getParams()) {
    const std::string range = param->getRangeSuggestion();
    if (range.find(':') == std::string::npos) continue;
    const double low = std::stod(range.substr(0, range.find(':')));
    const double high = std::stod(range.substr(range.rfind(':') + 1));
    EXPECT_TRUE(param->setValue(std::to_string(low)) && param->setValue(std::to_string(high))) << name;
    EXPECT_THROW(param->setValue(std::to_string(high + 1.0)), ompl::Exception) << name;
  }
}

TEST(ZPMRRT, DerivesItsJoinReachFromTheSceneUnlessSet) {
  Problem cluttered;  // emplacement-1: obstacles and self-collision
  cluttered.planner->setup();
  EXPECT_EQ(cluttered.planner->getConnectRadius(), zpm::ZPMRRT::kClutteredJoins.radius);
  EXPECT_EQ(cluttered.planner->getConnectGap(), zpm::ZPMRRT::kClutteredJoins.gap);

  const auto box = std::make_shared<zpm::JointLimits>(cluttered.scene.world->joint_limits());
  zpm::ZPMRRT open(zpm::make_space_information(box, 8), cluttered.scene.model);
  open.setConnectGap(0.3);
  open.setup();
  EXPECT_EQ(open.getConnectRadius(), zpm::ZPMRRT::kOpenJoins.radius);
  EXPECT_EQ(open.getConnectGap(), 0.3);  // set by the user, kept
  open.setConnectGap(0.0);               // after setup, which does not run again: derived at once
  EXPECT_EQ(open.getConnectGap(), zpm::ZPMRRT::kOpenJoins.gap);

  // A validity checker zpm does not know could hide obstacles: the cluttered reach.
  const ob::SpaceInformationPtr foreign = zpm::make_space_information(box, 8);
  foreign->setStateValidityChecker([](const ob::State*) { return true; });
  zpm::ZPMRRT unknown(foreign, cluttered.scene.model);
  unknown.setup();
  EXPECT_EQ(unknown.getConnectRadius(), zpm::ZPMRRT::kClutteredJoins.radius);
}

TEST(Planning, RefusesUnknownAndOutOfRangeParametersForEveryPlanner) {
  const zpm::Scenario scene = zpm::load_emplacement(ZPM_DATA_DIR "/emplacement.json", 1);
  zpm::PlanRequest request = zpm::testing::scene_request(scene);
  request.time_limit = 0.01;
  const auto refuses = [&](const std::string& planner, const std::string& name, const std::string& value,
                           const std::string& says) {
    request.planner = planner;
    request.params = {{name, value}};
    try {
      zpm::plan_once(request);
    } catch (const std::invalid_argument& error) {
      return std::string(error.what()).find(says) != std::string::npos;
    }
    return false;
  };
  EXPECT_TRUE(refuses("rrt", "range", "-1", "range must be in"));
  EXPECT_TRUE(refuses("rrt", "goal_bias", "2", "goal_bias must be in"));
  EXPECT_TRUE(refuses("rrt", "intermediate_states", "2", "intermediate_states must be one of"));
  EXPECT_TRUE(refuses("zpm-rrt", "smoothing_passes", "1.5", "smoothing_passes must be an integer"));
  EXPECT_TRUE(refuses("zpm-rrt", "dt", "fast", "dt must be a number"));
  EXPECT_TRUE(refuses("zpm-rrt", "start_bias", "0.5", "unknown parameter 'start_bias'"));
  EXPECT_TRUE(refuses("prm", "range", "1", "unknown planner 'prm'"));
  // Every declared parameter of both planners is accepted at its default.
  for (const std::string& planner : zpm::planner_names()) {
    request.planner = planner;
    request.params.clear();
    for (const zpm::PlannerParameter& p : zpm::planner_parameters(planner)) request.params[p.name] = p.default_value;
    EXPECT_NO_THROW(zpm::plan_once(request)) << planner;
  }
}

TEST(ZPMRRT, SolvesEmplacementOnTheManifold) {
  Problem problem;
  // A bound, not a speed test: Release plans this seed in under a second; the
  // sanitized test took 62-64 s with a 60 s bound on a loaded 2-core machine
  // (the plan is the same whatever the time, until a timeout).
  ASSERT_EQ(problem.setup.solve(300.0), ob::PlannerStatus::EXACT_SOLUTION);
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

  const std::size_t on_zpm = problem.planner->getZpmStateCount();
  ASSERT_LE(on_zpm, path.getStateCount());
  zpm::RowMatrix rows(on_zpm, n);
  for (std::size_t k = 0; k < on_zpm; ++k) rows.row(k) = zpm::as_vector(path.getState(k), n);
  const zpm::RowMatrix poses = zpm::as_rows(zpm::integrate_base(*problem.scene.model, rows, zpm::Pose2::Zero(), 1e-3));
  EXPECT_LT(poses.cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_EQ(on_zpm, path.getStateCount());  // exact mode: on the ZPM throughout

  ob::PlannerData data(problem.setup.getSpaceInformation());
  problem.planner->getPlannerData(data);
  EXPECT_GT(data.numVertices(), 2u);
  EXPECT_EQ(data.numStartVertices(), 1u);
  // Exact mode grows a tree from every valid goal state that is not an isolated
  // point of the ZPM (this set holds one: test_zpm_singularity.cpp): their
  // roots are the goal vertices.
  unsigned reachable = 0;
  for (Eigen::Index r = 0; r < problem.scene.starts.rows(); ++r)
    reachable += !zpm::isolated_on_zpm(*problem.scene.model, problem.scene.starts.row(r).transpose());
  EXPECT_EQ(reachable, static_cast<unsigned>(problem.scene.starts.rows()) - 1);
  EXPECT_EQ(data.numGoalVertices(), reachable);

  problem.setup.clear();
  ob::PlannerData empty(problem.setup.getSpaceInformation());
  problem.planner->getPlannerData(empty);
  EXPECT_EQ(empty.numVertices(), 0u);
}

namespace {

// Exposes the choice of the vertex a goal-state tree grows from.
class ExtensionChoice : public zpm::ZPMRRT {
 public:
  using ZPMRRT::ZPMRRT;

  // Index, in shapes, of the vertex cheapestToReach picks to grow towards target.
  std::size_t pick(const std::vector<Eigen::VectorXd>& shapes, const Eigen::VectorXd& target) {
    if (!distance_estimate_) distance_estimate_ = std::make_unique<zpm::ZpmDistanceEstimate>(*model_);
    const int n = model_->n_joints();
    ompl::NearestNeighborsLinear<Motion*> tree;
    tree.setDistanceFunction([n](const Motion* a, const Motion* b) {
      return (zpm::as_vector(a->state, n) - zpm::as_vector(b->state, n)).norm();
    });
    std::vector<Motion*> vertices;
    for (const Eigen::VectorXd& shape : shapes) {
      vertices.push_back(new Motion(si_));
      zpm::as_vector(vertices.back()->state, n) = shape;
      tree.add(vertices.back());
    }
    Motion goal(si_);
    zpm::as_vector(goal.state, n) = target;
    const Motion* chosen = cheapestToReach(tree, &goal);
    si_->freeState(goal.state);
    std::size_t index = shapes.size();
    for (std::size_t i = 0; i < vertices.size(); ++i) {
      if (vertices[i] == chosen) index = i;
      si_->freeState(vertices[i]->state);
      delete vertices[i];
    }
    return index;
  }
};

// Where steering from `from` towards target stops: how far from target.
double steered_short_of(const std::shared_ptr<const zpm::PerturbationMap>& model, Eigen::VectorXd from,
                        const Eigen::VectorXd& target) {
  zpm::ZpmSteering steering(model, zpm::SteeringSettings{});
  steering.extend(
      from, target, 1e-9, [](const Eigen::VectorXd&, const Eigen::VectorXd&) { return true; },
      [](const Eigen::VectorXd&) { return true; });
  return (target - from).norm();
}

}  // namespace

// A goal-state tree grows from the vertex the estimate prices cheapest, not
// from the nearest by chord: here the nearest lies straight across the ZPM
// from the target, where steering cannot close the gap, and one four times
// as far by chord lies along it. Steering from each checks the choice.
TEST(ZPMRRT, GoalTreesGrowFromTheVertexTheEstimatePricesCheapest) {
  Problem problem;
  const auto planner = std::make_shared<ExtensionChoice>(problem.setup.getSpaceInformation(), problem.scene.model);
  const Eigen::VectorXd target = problem.scene.goal;
  const Eigen::MatrixXd rows = zpm::testing::selected_rows(*problem.scene.model, target);
  zpm::ZpmDistanceEstimate estimate(*problem.scene.model);
  estimate.at(target);
  const Eigen::VectorXd across = target + 0.05 * rows.row(0).transpose().normalized();
  const Eigen::VectorXd along = target + 0.2 * estimate.basis().col(0);
  EXPECT_EQ(planner->pick({across, along}, target), 1u);
  EXPECT_GT(steered_short_of(problem.scene.model, across, target), 0.04);
  EXPECT_LT(steered_short_of(problem.scene.model, along, target), 0.01);
}

// With a one-dimensional ZPM the first brackets reach no direction across it,
// and the estimate of every vertex off the target's ZPM line is infinite: the
// tree grows from the nearest by chord, unless a vertex lies along the line.
TEST(ZPMRRT, GoalTreesGrowFromTheNearestWhereTheBracketsReachNothing) {
  const zpm::Chain chain(5, 2, 0.2);
  const auto model = std::make_shared<zpm::MetricModel>(zpm::viscous_model(chain, 2.0, zpm::kAllComponents));
  zpm::RowMatrix limits(4, 2);
  limits.col(0).setConstant(-3.0);
  limits.col(1).setConstant(3.0);
  const auto world = std::make_shared<zpm::CollisionWorld>(chain, zpm::RowMatrix(0, 3), 0.01, limits,
                                                           zpm::Pose2::Zero());
  ExtensionChoice planner(zpm::make_space_information(world, 0), model);
  const Eigen::VectorXd target = (Eigen::VectorXd(4) << 0.3, -0.4, 0.5, 0.2).finished();
  const Eigen::MatrixXd rows = zpm::testing::selected_rows(*model, target);
  zpm::ZpmDistanceEstimate estimate(*model);
  estimate.at(target);
  ASSERT_EQ(estimate.basis().cols(), 1);
  const Eigen::VectorXd near = target + 0.05 * rows.row(0).transpose().normalized();
  const Eigen::VectorXd far = target + 0.1 * rows.row(1).transpose().normalized();
  const Eigen::VectorXd on_line = target + 0.3 * estimate.basis().col(0);
  EXPECT_FALSE(std::isfinite(estimate.of(near - target).total()));
  EXPECT_FALSE(std::isfinite(estimate.of(far - target).total()));
  EXPECT_EQ(planner.pick({far, near}, target), 1u);
  EXPECT_EQ(planner.pick({far, near, on_line}, target), 2u);
}

// From U-shape 0 of the obstacle-free layout (seed 0) the trees long meet
// only across gaps: without bridges the release build joined them after
// 8.8 s (33 000 vertices), with them after 1.2 s, so the 3 s plan without
// them fails unless the machine is about 3x faster than this one (a
// sanitized build is slower); its bridges are on the ZPM like every other edge.
TEST(ZPMRRT, BridgesJoinTreesThatMeetOnlyAcrossGaps) {
  const zpm::Scenario scene = zpm::load_emplacement(ZPM_DATA_DIR "/emplacement.json", 0);
  zpm::PlanRequest request = zpm::testing::scene_request(scene);
  request.starts = scene.starts.row(0);
  request.seed = 0;
  request.params = {{"connection", "exact"}, {"bridge_radius", "0"}};
  request.time_limit = 3.0;
  EXPECT_FALSE(zpm::plan_once(request).solved);

  request.params.erase("bridge_radius");
  request.time_limit = 300.0;  // a bound, not a speed test (the sanitized build is slow)
  const zpm::PlanAttempt outcome = zpm::plan_once(request);
  ASSERT_TRUE(outcome.solved) << outcome.status;
  EXPECT_TRUE(outcome.exact);
  const zpm::RowMatrix poses = zpm::as_rows(zpm::integrate_base(*scene.model, outcome.path, zpm::Pose2::Zero(), 1e-3));
  EXPECT_LT(poses.cwiseAbs().maxCoeff(), 1e-7);
}

TEST(ZPMRRT, RefusesAGoalThatIsNotAStateSet) {
  Problem problem;
  problem.setup.setGoalState(ob::ScopedState<>(problem.setup.getStateSpace()));
  EXPECT_EQ(problem.setup.solve(1.0), ob::PlannerStatus::INVALID_GOAL);
}

namespace {

// Solves for three start shapes, then, without clear(), for twelve others:
// the second path must end on one of those, on the ZPM. The goal states are
// indexed in the trees, so a planner that kept them would end the second
// path on a first one (or index past them). Rows chosen for quick plans.
void expectReplansForNewGoalStates(const std::shared_ptr<zpm::ZPMRRT>& planner, Problem& problem) {
  problem.setup.setPlanner(planner);
  planner->setLocalSeed(8);
  const int n = problem.scene.model->chain().n_joints();
  const zpm::RowMatrix first = problem.scene.starts.middleRows(21, 3), others = problem.scene.starts.middleRows(9, 12);

  const ob::ProblemDefinitionPtr pdef = problem.setup.getProblemDefinition();
  const auto solve = [&] {
    pdef->clearSolutionPaths();
    // A bound, not a speed test (the sanitized build is slow).
    return problem.setup.solve(ob::plannerOrTerminationCondition(ob::timedPlannerTerminationCondition(300.0),
                                                                 ob::exactSolnPlannerTerminationCondition(pdef)));
  };
  const auto ends_on = [&](const og::PathGeometric& path, const zpm::RowMatrix& shapes) {
    bool found = false;
    for (Eigen::Index r = 0; r < shapes.rows(); ++r)
      found |= zpm::as_vector(path.getState(path.getStateCount() - 1), n) == shapes.row(r).transpose();
    return found;
  };
  zpm::define_problem(*pdef, problem.scene.goal, first);
  ASSERT_EQ(solve(), ob::PlannerStatus::EXACT_SOLUTION);
  ASSERT_TRUE(ends_on(problem.setup.getSolutionPath(), first));

  zpm::define_problem(*pdef, problem.scene.goal, others);
  ASSERT_EQ(solve(), ob::PlannerStatus::EXACT_SOLUTION);
  const og::PathGeometric& path = problem.setup.getSolutionPath();
  EXPECT_TRUE(ends_on(path, others));
  EXPECT_TRUE(path.check());
  zpm::RowMatrix rows(path.getStateCount(), n);
  for (std::size_t k = 0; k < path.getStateCount(); ++k) rows.row(k) = zpm::as_vector(path.getState(k), n);
  const zpm::RowMatrix poses = zpm::as_rows(zpm::integrate_base(*problem.scene.model, rows, zpm::Pose2::Zero(), 1e-3));
  EXPECT_LT(poses.cwiseAbs().maxCoeff(), 1e-6);
}

}  // namespace

TEST(ZPMRRT, ReplansWhenTheGoalStatesChangeBetweenSolves) {
  Problem problem;
  expectReplansForNewGoalStates(problem.planner, problem);
}

TEST(ZPMRRTstar, ReplansWhenTheGoalStatesChangeBetweenSolves) {
  Problem problem;
  expectReplansForNewGoalStates(
      std::make_shared<zpm::ZPMRRTstar>(problem.setup.getSpaceInformation(), problem.scene.model), problem);
}
