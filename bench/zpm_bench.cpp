// zpm_bench: the compiled core's speed, measured with Google Benchmark
// (warm-up, repetitions, medians), plus planning trials on the emplacement
// scenes.
//
//   zpm_bench [--data FILE] [--planning_out FILE] [--planning_seeds N]
//             [--planning_time_limit S] [Google Benchmark flags]
//
//             [--connection_pairs N] [--connections_out FILE] [--urdf FILE]
//
// --planning_seeds 0 skips the planning trials, --connection_pairs 0 the
// connector trials; --urdf adds kernels for that robot on a free base (P and
// the ZPM step of its attitude; zpm bench passes example-robot-data's Panda). Kernel timings go where
// --benchmark_out says (JSON with --benchmark_out_format=json).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <numeric>
#include <ompl/util/Console.h>

#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "zpm/manifold/brackets.hpp"
#include "zpm/manifold/zero_perturbation_step.hpp"
#include "zpm/manifold/zpm_connector.hpp"
#include "zpm/manifold/zpm_steering.hpp"
#include "zpm/math/null_space.hpp"
#include "zpm/manifold/base_integration.hpp"
#include "zpm/planar/collision_world.hpp"
#include "zpm/planar/perturbation_model.hpp"
#include "zpm/planar/scenario.hpp"
#include "zpm/planning/planning.hpp"
#include "zpm/spatial/spatial_model.hpp"
#include "zpm/spatial/urdf_robot.hpp"

namespace {

using namespace zpm;

std::string g_data = ZPM_DATA_DIR "/emplacement.json";

// A generic shape of the chain: smooth, away from the straight singularity.
Eigen::VectorXd test_shape(int n_joints) {
  Eigen::VectorXd theta(n_joints);
  for (int j = 0; j < n_joints; ++j) theta[j] = 0.6 * std::sin(1.3 * j + 0.4) * 13.0 / (n_joints + 1);
  return theta;
}

std::shared_ptr<const PerturbationModel> viscous(int n_links) {
  return std::make_shared<MetricModel>(
      viscous_model(Chain(n_links, (n_links - 1) / 2, 1.0 / n_links), 10.0, kAllComponents));
}

void BM_PerturbationMapViscous(benchmark::State& state) {
  const auto model = viscous(static_cast<int>(state.range(0)));
  const Eigen::VectorXd theta = test_shape(model->chain().n_joints());
  ChainData scratch(model->chain());
  Eigen::Matrix3Xd p(3, theta.size());
  for (auto _ : state) {
    model->perturbation_map(theta, scratch, p);
    benchmark::DoNotOptimize(p.data());
  }
}

void BM_PerturbationMapFreeFloating(benchmark::State& state) {
  const int n_links = static_cast<int>(state.range(0));
  const auto model = mechanical_model(Chain(n_links, (n_links - 1) / 2, 1.0 / n_links), 1.0, 5.0, 0.1,
                                           kAllComponents);
  const Eigen::VectorXd theta = test_shape(n_links - 1);
  ChainData scratch(model.chain());
  Eigen::Matrix3Xd p(3, theta.size());
  for (auto _ : state) {
    model.perturbation_map(theta, scratch, p);
    benchmark::DoNotOptimize(p.data());
  }
}

void BM_PerturbationMapDerivative(benchmark::State& state) {
  const auto model = viscous(static_cast<int>(state.range(0)));
  const Eigen::VectorXd theta = test_shape(model->chain().n_joints());
  const int n = static_cast<int>(theta.size());
  const auto scratch = model->make_scratch();
  Eigen::Matrix3Xd p(3, n), d(3, n * n);
  for (auto _ : state) {
    model->perturbation_map_derivative(theta, *scratch, p, d);
    benchmark::DoNotOptimize(d.data());
  }
}

// A serial arm of n_links uniform rods on a free base, joint axes turning
// z, y, x along it: the spatial kernels' counterpart of the planar chains.
std::shared_ptr<const SpatialTree> rod_arm(int n_links) {
  const double length = 1.0 / n_links;
  BodyInertia rod;
  rod.mass = 1.0 / n_links;
  rod.com = Eigen::Vector3d(0.5 * length, 0.0, 0.0);
  rod.inertia = Eigen::Vector3d(1e-4, 1.0, 1.0).asDiagonal() * (rod.mass * length * length / 12.0);
  std::vector<RevoluteJoint> joints;
  for (int j = 0; j < n_links - 1; ++j)
    joints.push_back({j, Pose3{Eigen::Matrix3d::Identity(), Eigen::Vector3d(j == 0 ? 0.5 * length : length, 0, 0)},
                      Eigen::Vector3d::Unit(2 - j % 3)});
  return std::make_shared<SpatialTree>(rod, joints, std::vector<BodyInertia>(joints.size(), rod));
}

template <bool kDerivative>
void BM_SpatialPerturbationMap(benchmark::State& state) {
  const SpatialModel model = spatial_zero_momentum(rod_arm(static_cast<int>(state.range(0))));
  const int n = model.n_joints();
  const Eigen::VectorXd q = test_shape(n);
  const auto scratch = model.make_scratch();
  Eigen::MatrixXd rows(6, n), d(6, n * n);
  for (auto _ : state) {
    if (kDerivative) model.selected_rows_derivative(q, *scratch, rows, d);
    else model.selected_rows(q, *scratch, rows);
    benchmark::DoNotOptimize(d.data());
    benchmark::DoNotOptimize(rows.data());
  }
}

// A second generic shape, the target of the benchmarked steps; the walk from
// test_shape towards it stays away from the straight chain (where P loses
// rank and the projector falls back to the SVD).
Eigen::VectorXd target_shape(int n_joints) {
  Eigen::VectorXd theta(n_joints);
  for (int j = 0; j < n_joints; ++j) theta[j] = 0.6 * std::cos(0.9 * j + 1.1) * 13.0 / (n_joints + 1) + 0.5 * 13.0 / (n_joints + 1);
  return theta;
}

// One first-order ZPM step as the paper writes it: P, the projection of the
// remaining gap onto null(P), and theta += dt * unit(projection). The state
// walks (reset every 200 steps), so the step sees a new shape each iteration.
template <bool kUseSvd>
void BM_ZpmStep(benchmark::State& state) {
  const auto model = viscous(static_cast<int>(state.range(0)));
  const int n = model->chain().n_joints();
  const Eigen::VectorXd start = test_shape(n);
  const Eigen::VectorXd target = target_shape(n);
  Eigen::VectorXd theta = start, delta(n), projected(n);
  ChainData scratch(model->chain());
  Eigen::Matrix3Xd p(3, n);
  Eigen::MatrixXd rows(3, n), basis;
  NullSpaceProjector projector(n);
  const double dt = 1e-3;
  long steps = 0;
  for (auto _ : state) {
    model->perturbation_map(theta, scratch, p);
    model->select_rows(p, rows);
    delta = target - theta;
    if constexpr (kUseSvd) {
      null_space_basis(rows, kDefaultRankTolerance, basis);
      projected.noalias() = basis * (basis.transpose() * delta);
    } else {
      projector.project(rows, delta, projected);
    }
    theta.noalias() += (dt / projected.norm()) * projected;
    if (++steps % 200 == 0) theta = start;  // stay in the same region of shapes
    benchmark::DoNotOptimize(theta.data());
  }
}

// zpm's own step: fourth order, null space of P averaged over two Gauss points
// by fixed-point iteration (several P evaluations per step).
void BM_SteeringStep(benchmark::State& state) {
  const auto model = viscous(static_cast<int>(state.range(0)));
  const int n = model->chain().n_joints();
  SteeringSettings settings;
  settings.dt = 0.05;
  ZpmSteering steering(model, settings);
  const Eigen::VectorXd start = test_shape(n);
  const Eigen::VectorXd target = target_shape(n);
  Eigen::VectorXd theta = start, step(n);
  long steps = 0;
  for (auto _ : state) {
    if (!steering.step(theta, target, step) || ++steps % 20 == 0) theta = start;
    theta += step;
    benchmark::DoNotOptimize(theta.data());
  }
}

// A URDF robot on a free base: every joint it has planned, at a fixed shape.
std::shared_ptr<const SpatialTree> urdf_tree(const std::string& path) {
  return std::make_shared<SpatialTree>(load_urdf(path, "", {}).tree);
}

Eigen::VectorXd arm_shape(int n) { return 0.5 * Eigen::VectorXd::LinSpaced(n, 0.3, n - 0.7).array().sin(); }

// The whole 6 x n P(q) (Pinocchio's computeCentroidalMap does the like).
void BM_ArmPerturbationMap(benchmark::State& state, const std::string& path) {
  const SpatialModel model = spatial_zero_momentum(urdf_tree(path));
  const Eigen::VectorXd q = arm_shape(model.n_joints());
  SpatialTreeData data(model.tree());
  Eigen::Matrix<double, 6, Eigen::Dynamic> p(6, model.n_joints());
  for (auto _ : state) {
    model.perturbation_map(q, data, p);
    benchmark::DoNotOptimize(p.data());
  }
}

void BM_ArmPerturbationMapDerivative(benchmark::State& state, const std::string& path) {
  const SpatialModel model = spatial_zero_momentum(urdf_tree(path));
  const int n = model.n_joints();
  const Eigen::VectorXd q = arm_shape(n);
  const auto scratch = model.make_scratch();
  Eigen::Matrix<double, 6, Eigen::Dynamic> p(6, n), d(6, n * n);
  for (auto _ : state) {
    model.perturbation_map_derivative(q, *scratch, p, d);
    benchmark::DoNotOptimize(d.data());
  }
}

// One fourth-order zero-perturbation step of 0.05 rad keeping the attitude
// (the arm's planning map), walking from a fixed shape, reset every 20 steps.
void BM_ArmZpmStep(benchmark::State& state, const std::string& path) {
  const auto model = std::make_shared<SpatialModel>(spatial_zero_momentum(urdf_tree(path), kRotation));
  const int n = model->n_joints();
  const SteeringSettings settings;
  ZeroPerturbationStep step(model, settings.max_iterations, settings.residual_tolerance, settings.rank_tolerance);
  const Eigen::VectorXd start = arm_shape(n), direction = Eigen::VectorXd::LinSpaced(n, 1.0, -1.0);
  Eigen::VectorXd q = start, d(n);
  long steps = 0;
  for (auto _ : state) {
    if (!step.solve(q, direction, 0.05, d) || ++steps % 20 == 0) q = start;
    q += d;
    benchmark::DoNotOptimize(q.data());
  }
}

struct Scene {
  Scenario scenario = load_emplacement(g_data, 3);
};

void BM_CollisionCheck(benchmark::State& state) {
  static const Scene scene;
  const CollisionWorld& world = *scene.scenario.world;
  CollisionWorld::Scratch query(world);
  const Eigen::VectorXd goal = scene.scenario.goal;
  for (auto _ : state) benchmark::DoNotOptimize(world.is_valid(goal, query));
}

void BM_MotionCheck(benchmark::State& state) {
  static const Scene scene;
  const CollisionWorld& world = *scene.scenario.world;
  CollisionWorld::Scratch query(world);
  const Eigen::VectorXd goal = scene.scenario.goal;
  const Eigen::VectorXd next = goal + 0.1 * Eigen::VectorXd::LinSpaced(goal.size(), -1.0, 1.0).normalized();
  for (auto _ : state) benchmark::DoNotOptimize(world.is_motion_valid(goal, next, query));
}

// ExtendAlongZPM of a fixed arc (2 rad at dt 0.1) from the goal shape of
// emplacement-3 towards a far shape, every step motion-checked.
void BM_ExtendAlongZpm(benchmark::State& state) {
  static const Scene scene;
  const CollisionWorld& world = *scene.scenario.world;
  CollisionWorld::Scratch query(world);
  SteeringSettings settings;
  settings.max_arc = 2.0;
  ZpmSteering steering(scene.scenario.model, settings);
  const Eigen::VectorXd target = scene.scenario.goal + Eigen::VectorXd::Constant(scene.scenario.goal.size(), -0.6);
  const MotionCheck valid = [&](const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
    return world.is_motion_valid(a, b, query);
  };
  const ZpmSteering::StepCallback none;
  Eigen::VectorXd current;
  int steps = 0;
  for (auto _ : state) {
    current = scene.scenario.goal;
    steps = steering.extend(current, target, 1e-9, valid, none).steps;
    benchmark::DoNotOptimize(current.data());
  }
  state.counters["steps"] = steps;
}

// One integration of a connection curve (32 steps, 4 modes) on the 13-link
// swimmer, with and without the variational equation: the ratio is what a
// finite-difference Jacobian (modes * n = 48 extra passes) would cost against it.
void BM_ConnectorShoot(benchmark::State& state) {
  const auto model = viscous(13);
  const int n = model->chain().n_joints();
  ZpmConnector connector(model, ConnectorSettings{});
  const Eigen::VectorXd a = test_shape(n);
  Eigen::VectorXd c = Eigen::VectorXd::Zero(4 * n);
  c.head(n) = target_shape(n) - a;
  c.segment(n, n).setConstant(0.3);
  const bool jacobian = state.range(0) != 0;
  for (auto _ : state) benchmark::DoNotOptimize(connector.shoot(a, c, jacobian));
}

// ZPM-RRT*'s distance estimate: the brackets at a shape, then the loop length of a gap.
void BM_DistanceEstimate(benchmark::State& state) {
  const auto model = viscous(13);
  const int n = model->chain().n_joints();
  ZpmDistanceEstimate estimate(*model, SteeringSettings{}.rank_tolerance);
  Eigen::VectorXd q = test_shape(n);
  const Eigen::VectorXd gap = 0.1 * (target_shape(n) - q);
  for (auto _ : state) {
    q[0] += 1e-9;  // a new shape each time: at() keeps the brackets of the same one
    estimate.at(q);
    benchmark::DoNotOptimize(estimate.of(gap).loop);
  }
}

const std::vector<int64_t> kLinkCounts{5, 13, 25, 51, 101};

BENCHMARK(BM_PerturbationMapViscous)->ArgName("links")->ArgsProduct({kLinkCounts});
BENCHMARK(BM_PerturbationMapFreeFloating)->ArgName("links")->ArgsProduct({kLinkCounts});
BENCHMARK(BM_PerturbationMapDerivative)->ArgName("links")->ArgsProduct({kLinkCounts});
BENCHMARK(BM_SpatialPerturbationMap<false>)->Name("BM_SpatialPerturbationMap")->ArgName("links")->ArgsProduct({kLinkCounts});
BENCHMARK(BM_SpatialPerturbationMap<true>)->Name("BM_SpatialPerturbationMapDerivative")->ArgName("links")->ArgsProduct({kLinkCounts});
BENCHMARK(BM_ZpmStep<false>)->Name("BM_ZpmStepProjector")->ArgName("links")->ArgsProduct({kLinkCounts});
BENCHMARK(BM_ZpmStep<true>)->Name("BM_ZpmStepJacobiSVD")->ArgName("links")->ArgsProduct({kLinkCounts});
BENCHMARK(BM_SteeringStep)->ArgName("links")->ArgsProduct({kLinkCounts});
BENCHMARK(BM_CollisionCheck);
BENCHMARK(BM_MotionCheck);
BENCHMARK(BM_ExtendAlongZpm)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_DistanceEstimate)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ConnectorShoot)->ArgName("jacobian")->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

double percentile(std::vector<double> values, double q) {
  std::sort(values.begin(), values.end());
  const double position = q * (values.size() - 1);
  const std::size_t low = static_cast<std::size_t>(std::floor(position));
  const std::size_t high = std::min(low + 1, values.size() - 1);
  return values[low] + (position - low) * (values[high] - values[low]);
}

// Connections between random pairs of shapes a fixed distance apart
// (obstacle-free 13-link swimmer, shapes uniform in +-1.5 rad, default
// settings): success rate and time per connection.
void run_connections(int pairs, double distance, const std::string& out) {
  const auto model = viscous(13);
  const int n = model->chain().n_joints();
  ZpmConnector connector(model, ConnectorSettings{}, 1);
  std::mt19937 generator(1);
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> uniform(-1.5, 1.5);
  std::vector<double> times, arcs;
  int connected = 0;
  Eigen::VectorXd a(n), direction(n);
  for (int k = 0; k < pairs; ++k) {
    for (int j = 0; j < n; ++j) a[j] = uniform(generator), direction[j] = normal(generator);
    const Eigen::VectorXd b = a + distance * direction.normalized();
    const auto begin = std::chrono::steady_clock::now();
    const ZpmConnection connection = connector.connect(a, b, {});
    times.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count());
    if (connection.connected()) ++connected, arcs.push_back(connection.arc_length);
  }
  const double median = percentile(times, 0.5), p90 = percentile(times, 0.9);
  const double arc = arcs.empty() ? 0.0 : percentile(arcs, 0.5);
  std::printf("connections %d pairs at %.2f rad: connected %d/%d  median %.2f ms  p90 %.2f ms  median arc %.2f rad\n",
              pairs, distance, connected, pairs, 1e3 * median, 1e3 * p90, arc);
  if (out.empty()) return;
  std::ofstream(out) << "{\"pairs\": " << pairs << ", \"distance\": " << distance << ", \"connected\": " << connected
                     << ", \"median_s\": " << median << ", \"p90_s\": " << p90 << ", \"mean_s\": "
                     << std::accumulate(times.begin(), times.end(), 0.0) / pairs << ", \"arc_median\": " << arc
                     << "}\n";
}

// The U-shape (row of the obstacle-free scene's 36 starts) that
// zpm.experiments.run_tvlqr draws for seeds 0..29:
// numpy.random.default_rng(seed).integers(36). A pytest checks this table.
constexpr int kTvlqrStarts[30] = {30, 17, 30, 29, 26, 24, 16, 34, 25, 15, 27, 4, 22, 32, 5,
                                  33, 19, 26, 32, 21, 32, 10, 27, 1, 13, 18, 31, 0, 23, 33};

struct Method {
  std::string label, planner;
  std::map<std::string, std::string> params;
  double time_limit = 0.0;  ///< seconds per plan; 0: the run's
};

// ZPM-RRT* is anytime: it plans for its whole limit, and is judged at 5 s.
constexpr double kAnytimeLimit = 5.0;
constexpr double kCostCheckpoints[] = {1.0, 2.0, 5.0};  // whole seconds: they name JSON keys

// The best cost (rad) at `seconds` from a cost history, infinite before the first solution.
double best_cost_at(const std::vector<std::pair<double, double>>& history, double seconds) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& [at, cost] : history)
    if (at <= seconds) best = cost;
  return best;
}

std::string json_number(double value) {
  if (!std::isfinite(value)) return "null";
  char text[32];
  std::snprintf(text, sizeof text, "%.4f", value);
  return text;
}

// Planning trials: each emplacement scene with the U set, and the obstacle-free
// scene from the single U-shape the TVLQR comparison draws for the seed
// (seed mod 30); ZPM-RRT
// exact, ZPM-RRT hop, ZPM-RRT* (kAnytimeLimit seconds, its best cost logged
// at kCostCheckpoints) and RRT; seeds 0..seeds-1, one attempt of time_limit
// seconds each (success means first attempt). Whole-path base displacement
// (the largest of |(x, y)| in body lengths and |psi| along the executed
// path, integrated at 1e-3 rad substeps) and arc length of solved plans, per
// seed too (null where unsolved) so that methods compare on the same seeds.
void run_planning(int seeds, double time_limit, const std::string& out) {
  const std::vector<Method> methods{
      {"zpm-rrt", "zpm-rrt", {{"connection", "exact"}}}, {"zpm-rrt-hop", "zpm-rrt", {{"connection", "hop"}}},
      {"zpm-rrt*", "zpm-rrt*", {}, kAnytimeLimit}, {"rrt", "rrt", {}}};
  std::string json = "[\n";
  bool first = true;
  for (int layout : {1, 2, 3, 0}) {
    Scenario scene = load_emplacement(g_data, layout);
    const RowMatrix all_starts = scene.starts;
    if (layout == 0) scene.name += " single-U";
    const double body = scene.model->chain().n_links * scene.model->chain().link_length;
    for (const Method& method : methods) {
      if (layout == 0 && method.time_limit > 0.0) continue;  // ZPM-RRT* is judged on the emplacement scenes
      std::vector<double> times, displacements, arcs;
      std::vector<std::vector<double>> costs_at(std::size(kCostCheckpoints));
      std::string seed_arcs;
      int solved = 0;
      for (int seed = 0; seed < seeds; ++seed) {
        PlanRequest request;
        request.model = scene.model;
        request.world = scene.world;
        request.goal = scene.goal;
        request.starts = layout == 0 ? RowMatrix(all_starts.row(kTvlqrStarts[seed % 30])) : all_starts;
        request.planner = method.planner;
        request.params = method.params;
        request.seed = static_cast<std::uint32_t>(seed);
        request.time_limit = method.time_limit > 0.0 ? method.time_limit : time_limit;
        const PlanAttempt outcome = plan_once(request);
        solved += outcome.solved;
        times.push_back(outcome.planning_time);
        for (std::size_t c = 0; c < std::size(kCostCheckpoints) && method.time_limit > 0.0; ++c)
          costs_at[c].push_back(best_cost_at(outcome.cost_history, kCostCheckpoints[c]));
        seed_arcs += seed_arcs.empty() ? "" : ", ";
        if (!outcome.solved) {
          seed_arcs += "null";
          continue;
        }
        const RowMatrix poses = as_rows(integrate_base(*scene.model, outcome.path, Pose2::Zero(), 1e-3));
        double largest = 0.0, arc = 0.0;
        for (Eigen::Index r = 0; r < poses.rows(); ++r)
          largest = std::max({largest, poses.row(r).head<2>().norm() / body, std::abs(poses(r, 2))});
        for (Eigen::Index r = 1; r < outcome.path.rows(); ++r) arc += (outcome.path.row(r) - outcome.path.row(r - 1)).norm();
        displacements.push_back(largest);
        arcs.push_back(arc);
        seed_arcs += json_number(arc);
      }
      const double median = percentile(times, 0.5), p90 = percentile(times, 0.9);
      const double d_median = displacements.empty() ? NAN : percentile(displacements, 0.5);
      const double d_max = displacements.empty() ? NAN : percentile(displacements, 1.0);
      const double arc_median = arcs.empty() ? NAN : percentile(arcs, 0.5);
      std::printf("planning %-24s %-12s solved %2d/%d  median %.4f s  p90 %.4f s  displacement median %.1e max %.1e  "
                  "arc median %.1f rad\n",
                  scene.name.c_str(), method.label.c_str(), solved, seeds, median, p90, d_median, d_max, arc_median);
      char row[768];
      std::snprintf(row, sizeof row,
                    "%s  {\"scenario\": \"%s\", \"planner\": \"%s\", \"seeds\": %d, \"time_limit\": %g, "
                    "\"solved\": %d, \"median_s\": %.6f, \"p90_s\": %.6f, \"max_s\": %.6f, "
                    "\"displacement_median\": %.3e, \"displacement_max\": %.3e, \"arc_median\": %.4f}",
                    first ? "" : ",\n", scene.name.c_str(), method.label.c_str(), seeds, time_limit, solved, median,
                    p90, *std::max_element(times.begin(), times.end()), d_median, d_max, arc_median);
      json += row;
      json.pop_back();  // the closing brace: per-seed arcs and, for ZPM-RRT*, its best cost over time follow
      json += ", \"time_limit_used\": " + json_number(method.time_limit > 0.0 ? method.time_limit : time_limit) +
              ", \"arcs\": [" + seed_arcs + "]";
      if (method.time_limit > 0.0) {
        json += ", \"best_cost_median_at\": {";
        for (std::size_t c = 0; c < std::size(kCostCheckpoints); ++c)
          json += (c ? ", \"" : "\"") + std::to_string(static_cast<int>(kCostCheckpoints[c])) + "\": " +
                  json_number(percentile(costs_at[c], 0.5));
        json += "}";
      }
      json += "}";
      first = false;
    }
  }
  json += "\n]\n";
  // JSON has no NaN: a method that solved nothing reports null.
  for (std::size_t at; (at = json.find("nan")) != std::string::npos;) json.replace(at, 3, "null");
  if (!out.empty()) std::ofstream(out) << json;
}

}  // namespace

int main(int argc, char** argv) {
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  int seeds = 30, connection_pairs = 1000;
  double time_limit = 10.0;
  std::string planning_out, connections_out, urdf;
  std::vector<char*> rest{argv[0]};
  for (int i = 1; i < argc; ++i) {
    auto value = [&](const char* flag) -> const char* {
      const std::size_t len = std::strlen(flag);
      if (std::strncmp(argv[i], flag, len) == 0 && argv[i][len] == '=') return argv[i] + len + 1;
      return nullptr;
    };
    if (const char* v = value("--data")) g_data = v;
    else if (const char* v = value("--planning_seeds")) seeds = std::stoi(v);
    else if (const char* v = value("--planning_time_limit")) time_limit = std::stod(v);
    else if (const char* v = value("--planning_out")) planning_out = v;
    else if (const char* v = value("--connection_pairs")) connection_pairs = std::stoi(v);
    else if (const char* v = value("--connections_out")) connections_out = v;
    else if (const char* v = value("--urdf")) urdf = v;
    else rest.push_back(argv[i]);
  }
  if (!urdf.empty()) {
    benchmark::RegisterBenchmark("BM_ArmPerturbationMap", BM_ArmPerturbationMap, urdf);
    benchmark::RegisterBenchmark("BM_ArmPerturbationMapDerivative", BM_ArmPerturbationMapDerivative, urdf);
    benchmark::RegisterBenchmark("BM_ArmZpmStep", BM_ArmZpmStep, urdf);
  }
  int rest_argc = static_cast<int>(rest.size());
  benchmark::Initialize(&rest_argc, rest.data());
  if (benchmark::ReportUnrecognizedArguments(rest_argc, rest.data())) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  if (connection_pairs > 0) run_connections(connection_pairs, 0.3, connections_out);
  if (seeds > 0) run_planning(seeds, time_limit, planning_out);
  return 0;
}
