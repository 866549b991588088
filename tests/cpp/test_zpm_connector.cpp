// The exact ZPM connection: sensitivities against finite differences of the
// discrete map, endpoints and base drift against the fourth-order integrator,
// validity against dense sampling, and the planner's exact mode.
#include <gtest/gtest.h>
#include <ompl/base/goals/GoalStates.h>
#include <ompl/geometric/SimpleSetup.h>

#include <chrono>
#include <random>

#include "helpers.hpp"
#include "zpm/manifold/zpm_connector.hpp"
#include "zpm/manifold/base_integration.hpp"
#include "zpm/planar/perturbation_model.hpp"
#include "zpm/planar/scenario.hpp"
#include "zpm/planning/ompl_space.hpp"
#include "zpm/planning/zpm_rrt.hpp"

namespace og = ompl::geometric;
namespace ob = ompl::base;

namespace {

std::shared_ptr<const zpm::PerturbationModel> swimmer(int n_links) {
  return std::make_shared<zpm::MetricModel>(
      zpm::viscous_model(zpm::Chain(n_links, (n_links - 1) / 2, 1.0 / n_links), 10.0, zpm::kAllComponents));
}

// Pairs (a, b) with a uniform in +-1.5 rad and b a random direction `distance` away.
std::vector<std::pair<Eigen::VectorXd, Eigen::VectorXd>> random_pairs(int n, int count, double distance,
                                                                      unsigned seed) {
  std::mt19937 generator(seed);
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> uniform(-1.5, 1.5);
  std::vector<std::pair<Eigen::VectorXd, Eigen::VectorXd>> pairs;
  for (int k = 0; k < count; ++k) {
    Eigen::VectorXd a(n), direction(n);
    for (int j = 0; j < n; ++j) a[j] = uniform(generator), direction[j] = normal(generator);
    pairs.emplace_back(a, a + distance * direction.normalized());
  }
  return pairs;
}

// Largest |(x, y)| / body length and |psi| of the base along a path (fourth-order integrator, fine substeps).
double largest_displacement(const zpm::PerturbationModel& model, const zpm::RowMatrix& path) {
  const zpm::RowMatrix poses = zpm::as_rows(zpm::integrate_base(model, path, zpm::Pose2::Zero(), 1e-3));
  const double body = model.chain().n_links * model.chain().link_length;
  double largest = 0.0;
  for (Eigen::Index r = 0; r < poses.rows(); ++r)
    largest = std::max({largest, poses.row(r).head<2>().norm() / body, std::abs(poses(r, 2))});
  return largest;
}

// Largest |S_mean d| / |d| over the steps d of a path: what a zero-perturbation
// step must leave below its residual tolerance (the connector's 1e-12).
double largest_step_residual(const zpm::PerturbationModel& model, const zpm::RowMatrix& path) {
  double largest = 0.0;
  for (Eigen::Index k = 0; k + 1 < path.rows(); ++k) {
    const Eigen::VectorXd from = path.row(k).transpose(), d = (path.row(k + 1) - path.row(k)).transpose();
    largest = std::max(largest, (zpm::testing::mean_rows(model, from, d) * d).norm() / d.norm());
  }
  return largest;
}

}  // namespace

TEST(ZpmConnector, SensitivitiesMatchFiniteDifferencesOfTheDiscreteMap) {
  const auto model = swimmer(13);
  const int n = model->chain().n_joints();
  zpm::ZpmConnector connector(model, zpm::ConnectorSettings{});
  const auto [a, b] = random_pairs(n, 1, 0.3, 4).front();
  Eigen::VectorXd c = Eigen::VectorXd::Zero(4 * n);
  c.head(n) = b - a;
  c.segment(n, n).setLinSpaced(-0.4, 0.4);
  c.segment(3 * n, n).setConstant(0.2);
  ASSERT_TRUE(connector.shoot(a, c, true));
  const Eigen::MatrixXd variational = connector.shot_jacobian();
  Eigen::MatrixXd differences(n, c.size());
  const double h = 1e-6;
  for (Eigen::Index i = 0; i < c.size(); ++i) {
    Eigen::VectorXd plus = c, minus = c;
    plus[i] += h;
    minus[i] -= h;
    ASSERT_TRUE(connector.shoot(a, plus, false));
    const Eigen::VectorXd end_plus = connector.shot_states().rightCols(1);
    ASSERT_TRUE(connector.shoot(a, minus, false));
    differences.col(i) = (end_plus - connector.shot_states().rightCols(1)) / (2 * h);
  }
  // The variational equation is the midpoint rule's; the map's own steps are
  // the Gauss-mean ones, so they agree to O(step^2) (measured 1.5e-5), not to rounding.
  const double relative = (variational - differences).norm() / differences.norm();
  EXPECT_LT(relative, 1e-3) << relative;
  EXPECT_GT(differences.norm(), 0.1);
}

TEST(ZpmConnector, ConnectsRandomPairsOnTheManifold) {
  const auto model = swimmer(13);
  zpm::ZpmConnector connector(model, zpm::ConnectorSettings{}, 3);
  int connected = 0;
  const auto pairs = random_pairs(model->chain().n_joints(), 20, 0.3, 11);
  for (const auto& [a, b] : pairs) {
    const zpm::ZpmConnection connection = connector.connect(a, b, {});
    if (!connection.connected()) continue;
    ++connected;
    EXPECT_EQ(connection.path.row(0).transpose(), a);
    EXPECT_LE((connection.path.bottomRows(1).transpose() - b).norm(), 1e-9);
    EXPECT_LE(connection.endpoint_error, 1e-9);
    EXPECT_GT(connection.arc_length, 0.3);  // never shorter than the chord
    EXPECT_LE(largest_displacement(*model, connection.path), 1e-8);
    EXPECT_LE(largest_step_residual(*model, connection.path), 1e-11);
    // Against the straight chord, which moves the base by about 1e-2.
    zpm::RowMatrix chord(2, a.size());
    chord << a.transpose(), b.transpose();
    EXPECT_GT(largest_displacement(*model, chord), 1e-4);
  }
  EXPECT_GE(connected, 18);  // >= 90%
}

// The coarse solve stops at 1e-6 rad, as a refined solve follows; a curve
// whose steps are short enough already is solved on to the tolerance asked
// for, whether that is below the coarse one or above it.
TEST(ZpmConnector, SolvesCurvesThatNeedNoRefinementToTheTolerance) {
  const auto model = swimmer(13);
  for (const double tolerance : {1e-10, 1e-7, 1e-4}) {
    zpm::ConnectorSettings settings;
    settings.max_step = 1.0;  // every curve of these pairs (arcs of 2-6 rad in 32 steps) is fine enough
    settings.tolerance = tolerance;
    zpm::ZpmConnector connector(model, settings, 3);
    int connected = 0;
    for (const auto& [a, b] : random_pairs(model->chain().n_joints(), 10, 0.3, 11)) {
      const zpm::ZpmConnection connection = connector.connect(a, b, {});
      if (!connection.connected()) continue;
      ++connected;
      EXPECT_EQ(connection.path.rows(), settings.steps + 1) << "refined, so this tests nothing";
      EXPECT_LE(connection.endpoint_error, tolerance);
      EXPECT_LE((connection.path.bottomRows(1).transpose() - b).norm(), tolerance);
    }
    EXPECT_GE(connected, 9) << tolerance;
  }
}

TEST(ZpmConnector, ConnectedCurvesAreValidUnderDenseSampling) {
  const zpm::Scenario scene = zpm::load_emplacement(ZPM_DATA_DIR "/emplacement.json", 1);
  zpm::CollisionWorld::Scratch query(*scene.world);
  const zpm::MotionCheck valid = [&](const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
    return scene.world->is_motion_valid(a, b, query);
  };
  zpm::ConnectorSettings settings;
  settings.guesses = 6;
  zpm::ZpmConnector connector(scene.model, settings, 5);
  int connected = 0, refused = 0, tried = 0;
  for (const auto& [from, to] : random_pairs(scene.goal.size(), 200, 0.3, 2)) {
    if (tried == 6) break;
    if (!scene.world->is_valid(from, query) || !scene.world->is_valid(to, query)) continue;
    ++tried;
    const zpm::ZpmConnection connection = connector.connect(from, to, valid);
    refused += connection.status == zpm::ConnectionStatus::kInvalid;
    if (!connection.connected()) continue;
    ++connected;
    for (Eigen::Index r = 1; r < connection.path.rows(); ++r)
      for (int s = 0; s <= 20; ++s) {
        const Eigen::VectorXd shape =
            connection.path.row(r - 1).transpose() + (s / 20.0) * (connection.path.row(r) - connection.path.row(r - 1)).transpose();
        ASSERT_TRUE(scene.world->is_valid(shape, query)) << "row " << r << " sample " << s;
      }
  }
  EXPECT_GE(connected, 1);
}

// A curve that collides while converging is abandoned at the early checks:
// on the same pairs, with and without them, the colliding ones cost fewer
// iterations, and on these 40 pairs no abandoned curve would have connected
// (over planning runs the checks lose about 1 connection in 20; see
// ConnectorSettings::check_iteration).
TEST(ZpmConnector, AbandonsCurvesThatCollideWhileConverging) {
  const zpm::Scenario scene = zpm::load_emplacement(ZPM_DATA_DIR "/emplacement.json", 3);
  zpm::CollisionWorld::Scratch query(*scene.world);
  const zpm::MotionCheck valid = [&](const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
    return scene.world->is_motion_valid(a, b, query);
  };
  zpm::ConnectorSettings late;
  late.guesses = 1;
  late.check_iteration = 0;
  late.check_error = 0.0;
  zpm::ConnectorSettings early = late;
  early.check_iteration = zpm::ConnectorSettings().check_iteration;
  early.check_error = zpm::ConnectorSettings().check_error;
  zpm::ZpmConnector with_checks(scene.model, early), without(scene.model, late);
  int collided = 0, saved = 0, tried = 0;
  for (const auto& [from, to] : random_pairs(scene.goal.size(), 400, 0.4, 7)) {
    if (tried == 40) break;
    if (!scene.world->is_valid(from, query) || !scene.world->is_valid(to, query)) continue;
    ++tried;
    const zpm::ZpmConnection checked = with_checks.connect(from, to, valid);
    const zpm::ZpmConnection full = without.connect(from, to, valid);
    if (checked.status == zpm::ConnectionStatus::kInvalid && checked.iterations < full.iterations) {
      ++saved;
      // Abandoned early: the full solve found no valid curve either.
      EXPECT_FALSE(full.connected());
    }
    collided += full.status == zpm::ConnectionStatus::kInvalid;
    if (full.status == zpm::ConnectionStatus::kInvalid) EXPECT_FALSE(checked.connected());
  }
  EXPECT_GE(collided, 10);
  EXPECT_GE(saved, collided / 2);
}

TEST(ZpmConnector, HonoursItsTerminationConditionAndChecksSizes) {
  const auto model = swimmer(13);
  zpm::ZpmConnector connector(model, zpm::ConnectorSettings{});
  const auto [a, b] = random_pairs(model->chain().n_joints(), 1, 0.3, 1).front();
  const zpm::ZpmConnection stopped = connector.connect(a, b, {}, [] { return true; });
  EXPECT_EQ(stopped.status, zpm::ConnectionStatus::kInterrupted);
  EXPECT_THROW(connector.connect(a.head(3), b, {}), std::invalid_argument);
  Eigen::VectorXd bad = b;
  bad[0] = NAN;
  EXPECT_THROW(connector.connect(a, bad, {}), std::invalid_argument);
  zpm::ConnectorSettings settings;
  settings.modes = 0;
  EXPECT_THROW(zpm::ZpmConnector(model, settings), std::invalid_argument);
}

// A caller's bound on the arc refuses a curve the connector would otherwise
// return, with the status saying why; the bound is checked, like the ends.
TEST(ZpmConnector, RefusesCurvesLongerThanTheCallersBound) {
  const auto model = swimmer(13);
  zpm::ConnectorSettings settings;
  settings.guesses = 1;  // the chord only: other guesses might find a shorter curve
  zpm::ZpmConnector connector(model, settings);
  const auto [a, b] = random_pairs(model->chain().n_joints(), 1, 0.3, 2).front();
  const zpm::ZpmConnection free = connector.connect(a, b, {});
  ASSERT_TRUE(free.connected()) << zpm::to_string(free.status);
  // The refused curve is the coarse one, within a few percent of the refined arc.
  const zpm::ZpmConnection bounded = connector.connect(a, b, {}, {}, 0.8 * free.arc_length);
  EXPECT_EQ(bounded.status, zpm::ConnectionStatus::kTooLong) << zpm::to_string(bounded.status);
  const zpm::ZpmConnection loose = connector.connect(a, b, {}, {}, 1.2 * free.arc_length);
  EXPECT_TRUE(loose.connected()) << zpm::to_string(loose.status);
  EXPECT_NEAR(loose.arc_length, free.arc_length, 1e-9);
  EXPECT_THROW(connector.connect(a, b, {}, {}, NAN), std::invalid_argument);
}

// Far apart (1.5 rad), some pairs are out of the shooting's reach from the
// chord: their endpoint error crawls and the solve is abandoned once it
// stalls, long before its iteration budget; the rest connect as usual.
TEST(ZpmConnector, AbandonsSolvesThatStall) {
  const auto model = swimmer(13);
  zpm::ConnectorSettings settings;
  settings.guesses = 1;
  settings.max_iterations = 60;
  // The chord's solves, whose stalls this draw was chosen for (the loop's far curves: see the tuning notes).
  settings.bracket_guess = false;
  zpm::ZpmConnector connector(model, settings, 3);
  int not_converged = 0, abandoned = 0;
  for (const auto& [a, b] : random_pairs(model->chain().n_joints(), 16, 1.5, 11)) {
    const zpm::ZpmConnection connection = connector.connect(a, b, {});
    if (connection.connected()) continue;
    EXPECT_EQ(connection.status, zpm::ConnectionStatus::kNotConverged) << zpm::to_string(connection.status);
    ++not_converged;
    if (connection.iterations < settings.max_iterations) {
      ++abandoned;
      EXPECT_GT(connection.endpoint_error, 1e-2);  // stalled far from b, not crawling in at the end
    }
  }
  ASSERT_GE(not_converged, 2);  // else this draw says nothing
  EXPECT_GE(abandoned, not_converged - 1);
}

namespace {

// A 7-link swimmer without obstacles: goal 0.5 rad per joint, its 9 U-shapes.
struct SmallProblem {
  std::shared_ptr<const zpm::PerturbationModel> model = swimmer(7);
  std::shared_ptr<const zpm::CollisionWorld> world = std::make_shared<zpm::CollisionWorld>(
      model->chain(), zpm::RowMatrix(0, 3), 0.01, zpm::RowMatrix(Eigen::RowVector2d(-2, 2).replicate(6, 1)),
      zpm::Pose2::Zero());
  og::SimpleSetup setup{zpm::make_space_information(world, 3)};
  std::shared_ptr<zpm::ZPMRRT> planner = std::make_shared<zpm::ZPMRRT>(setup.getSpaceInformation(), model);

  SmallProblem() {
    planner->setLocalSeed(3);
    setup.setPlanner(planner);
    zpm::define_problem(*setup.getProblemDefinition(), Eigen::VectorXd::Constant(6, 0.5), zpm::u_shapes(model->chain()));
  }

  zpm::RowMatrix solution() {
    const og::PathGeometric& path = setup.getSolutionPath();
    zpm::RowMatrix rows(path.getStateCount(), 6);
    for (std::size_t k = 0; k < path.getStateCount(); ++k) rows.row(k) = zpm::as_vector(path.getState(k), 6);
    return rows;
  }
};

}  // namespace

TEST(ZPMRRT, ExactModeLiesOnTheManifoldFromStartToGoal) {
  SmallProblem problem;
  EXPECT_EQ(problem.planner->getConnection(), "exact");
  ASSERT_EQ(problem.setup.solve(30.0), ob::PlannerStatus::EXACT_SOLUTION);
  const zpm::RowMatrix path = problem.solution();
  EXPECT_EQ(problem.planner->getZpmStateCount(), static_cast<std::size_t>(path.rows()));
  EXPECT_TRUE(problem.setup.getSolutionPath().check());
  EXPECT_LE(largest_displacement(*problem.model, path), 1e-7);
  EXPECT_GE(problem.planner->getSmoothingReduction(), 0.0);
}

TEST(ZPMRRT, HopModeTakesTheHopOfLeastDisplacement) {
  SmallProblem problem;
  ASSERT_TRUE(problem.planner->params().setParam("connection", "hop"));
  ASSERT_EQ(problem.setup.solve(30.0), ob::PlannerStatus::EXACT_SOLUTION);
  const zpm::RowMatrix path = problem.solution();
  const std::size_t zpm_end = problem.planner->getZpmStateCount() - 1;
  ASSERT_LT(zpm_end, static_cast<std::size_t>(path.rows()));
  // The hop's vertex and every start within alpha of it with a valid hop: none moves the base less.
  const Eigen::VectorXd vertex = path.row(zpm_end).transpose();
  const zpm::RowMatrix starts = zpm::u_shapes(problem.model->chain());
  zpm::CollisionWorld::Scratch query(*problem.world);
  // The hop's end pose by a first-order Euler reference (2e5 substeps), not the planner's integrator.
  const auto hop_displacement = [&](const Eigen::VectorXd& to) {
    zpm::ChainData state(problem.model->chain());
    Eigen::Matrix3Xd p(3, 6);
    zpm::Pose2 g = zpm::Pose2::Zero();
    const int substeps = 200000;
    const Eigen::VectorXd step = (to - vertex) / substeps;
    for (int k = 0; k < substeps; ++k) {
      problem.model->perturbation_map(vertex + (k + 0.5) * step, state, p);
      g = zpm::compose(g, zpm::Pose2(p * step));
    }
    return g.head<2>().norm() + std::abs(g.z());  // body length 1
  };
  const double taken = hop_displacement(path.bottomRows(1).transpose());
  int candidates = 0;
  for (Eigen::Index r = 0; r < starts.rows(); ++r) {
    const Eigen::VectorXd start = starts.row(r).transpose();
    if ((start - vertex).norm() >= problem.planner->getAlpha() || !problem.world->is_motion_valid(vertex, start, query))
      continue;
    ++candidates;
    EXPECT_GE(hop_displacement(start), taken - 1e-6);
  }
  EXPECT_GE(candidates, 1);
}

namespace {

// A termination condition that fires from its k-th poll on (never when k is 0), and counts every poll.
struct StopAfter {
  long k = 0;
  std::shared_ptr<long> polls = std::make_shared<long>(0);
  std::shared_ptr<long> after_firing = std::make_shared<long>(0);
  bool operator()() const {
    const bool fire = k > 0 && ++*polls >= k;
    if (k == 0) ++*polls;
    if (fire && *polls > k) ++*after_firing;
    return fire;
  }
};

}  // namespace

// Stopped after k polls, from the first to the last of a full solve's: the
// connector returns within a poll of the one that stops it, interrupted (its
// best curve so far kept for diagnosis, not connected), or with a curve that
// converged and was checked.
TEST(ZpmConnector, StopsWithinAPollOfTheStopAndNeverReturnsAnUncheckedCurve) {
  const auto model = swimmer(13);
  const zpm::ConnectorSettings settings;
  zpm::ZpmConnector connector(model, settings);
  int interrupted = 0;
  for (const auto& [a, b] : random_pairs(model->chain().n_joints(), 3, 0.3, 5)) {
    StopAfter counting;
    const zpm::ZpmConnection full = connector.connect(a, b, {}, counting);
    ASSERT_TRUE(full.connected()) << zpm::to_string(full.status);
    const long total = *counting.polls;
    ASSERT_GE(total, 3);
    for (long k : {1L, 2L, total / 4, total / 2, (3 * total) / 4, total - 1, total}) {
      StopAfter stop{std::max(k, 1L)};
      const zpm::ZpmConnection connection = connector.connect(a, b, {}, stop);
      EXPECT_LE(*stop.after_firing, 1) << "polled on after stopping, k = " << k;
      if (connection.connected()) {
        EXPECT_LE(connection.endpoint_error, settings.tolerance);
        EXPECT_LE(largest_displacement(*model, connection.path), 1e-9);
        EXPECT_LE((connection.path.bottomRows<1>().transpose() - b).norm(), settings.tolerance);
      } else {
        EXPECT_EQ(connection.status, zpm::ConnectionStatus::kInterrupted) << zpm::to_string(connection.status);
        ++interrupted;
      }
    }
  }
  EXPECT_GE(interrupted, 12);  // most stops land mid-solve
}

// Exact-mode planning stopped after k polls of its termination condition,
// early (growing the tree) and late (in smoothing): it returns within a
// second of the stop, and whatever it returns lies on the ZPM and is valid.
TEST(ZPMRRT, ExactModeStoppedAfterKPollsReturnsPromptlyWithAValidPathOrNone) {
  long total = 0;
  {
    SmallProblem problem;
    StopAfter counting;
    ASSERT_EQ(problem.setup.solve(ob::PlannerTerminationCondition(counting)), ob::PlannerStatus::EXACT_SOLUTION);
    total = *counting.polls;
  }
  ASSERT_GE(total, 20);
  int solved = 0, stopped = 0;
  for (long k : {1L, 5L, total / 8, total / 4, total / 2, total - 20, total - 5, total - 1}) {
    SmallProblem problem;
    StopAfter stop{std::max(k, 1L)};
    std::chrono::steady_clock::time_point fired;
    const ob::PlannerStatus status = problem.setup.solve(ob::PlannerTerminationCondition([&] {
      const bool fire = stop();
      if (fire && *stop.after_firing == 0) fired = std::chrono::steady_clock::now();
      return fire;
    }));
    const double after = std::chrono::duration<double>(std::chrono::steady_clock::now() - fired).count();
    if (*stop.polls >= stop.k) EXPECT_LT(after, 1.0) << "k = " << k;
    if (status == ob::PlannerStatus::EXACT_SOLUTION) {
      ++solved;
      const zpm::RowMatrix path = problem.solution();
      EXPECT_TRUE(problem.setup.getSolutionPath().check()) << "k = " << k;
      EXPECT_EQ(problem.planner->getZpmStateCount(), static_cast<std::size_t>(path.rows()));
      EXPECT_LE(largest_displacement(*problem.model, path), 1e-7) << "k = " << k;
    } else {
      ++stopped;
      EXPECT_FALSE(problem.setup.haveExactSolutionPath()) << "k = " << k;
    }
  }
  EXPECT_GE(stopped, 2);  // stops while growing the tree
  EXPECT_GE(solved, 1);   // stops in smoothing keep the path found
}
