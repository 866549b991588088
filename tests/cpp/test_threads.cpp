// Several threads planning on one model and world, querying shared worlds,
// and calling a callback model: the same answers as one thread.
// `make tsan` runs these under ThreadSanitizer, which reports any data race
// on the way (shared scratch, lazy caches, unsynchronised statics).
#include <gtest/gtest.h>

#include <functional>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "helpers.hpp"
#include "zpm/planar/scenario.hpp"
#include "zpm/planning/planning.hpp"
#include "zpm/spatial/collision_shape.hpp"
#include "zpm/spatial/spatial_collision_world.hpp"
#include "zpm/spatial/spatial_model.hpp"

using namespace zpm;

namespace {

constexpr int kThreads = 3;

// Runs job(k) for k = 0 .. count - 1 on kThreads threads at once; the results in order.
template <class Result>
std::vector<Result> in_threads(int count, const std::function<Result(int)>& job) {
  std::vector<Result> results(count);
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t)
    threads.emplace_back([&, t] {
      for (int k = t; k < count; k += kThreads) results[k] = job(k);
    });
  for (auto& thread : threads) thread.join();
  return results;
}

template <class Result>
std::vector<Result> alone(int count, const std::function<Result(int)>& job) {
  std::vector<Result> results;
  for (int k = 0; k < count; ++k) results.push_back(job(k));
  return results;
}

std::shared_ptr<const SpatialTree> rods(int n) {
  BodyInertia rod;
  rod.mass = 1.0;
  rod.com = Eigen::Vector3d(0.15, 0.0, 0.0);
  rod.inertia = Eigen::Vector3d(1e-4, 0.008, 0.008).asDiagonal();
  std::vector<RevoluteJoint> joints;
  std::vector<BodyInertia> bodies;
  for (int j = 0; j < n; ++j) {
    joints.push_back({j, {Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.3, 0.0, 0.0)},
                      j % 2 == 0 ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitY()});
    bodies.push_back(rod);
  }
  BodyInertia base = rod;
  base.mass = 5.0;
  return std::make_shared<SpatialTree>(base, joints, bodies);
}

RowMatrix limits(int n, double bound) {
  RowMatrix out(n, 2);
  out.col(0).setConstant(-bound);
  out.col(1).setConstant(bound);
  return out;
}

// A 7-link swimmer among two circles, its goal 0.5 rad per joint, its U-shapes as starts: plans of a few
// hundred milliseconds, so that ThreadSanitizer's tenfold slowdown stays affordable.
PlanRequest small_request(std::shared_ptr<const PerturbationModel> model) {
  RowMatrix obstacles(2, 3);
  obstacles << 0.3, 0.45, 0.05, -0.35, 0.4, 0.05;
  PlanRequest request;
  request.world = std::make_shared<CollisionWorld>(model->chain(), obstacles, 0.01, limits(6, 2.0), Pose2::Zero());
  request.starts = u_shapes(model->chain());
  request.model = std::move(model);
  request.goal = Eigen::VectorXd::Constant(6, 0.5);
  request.time_limit = 600.0;  // the plans are the same whatever the time, until a timeout
  return request;
}

std::shared_ptr<const PerturbationModel> swimmer7() {
  return std::make_shared<MetricModel>(viscous_model(Chain(7, 3, 1.0 / 7), 10.0, kAllComponents));
}

// Plans request with seeds 0 .. kThreads - 1 (connection by seed) alone, then all at once: the same paths.
void expect_the_same_plans_in_threads(const PlanRequest& shared, const std::function<std::string(int)>& connection) {
  const std::function<RowMatrix(int)> job = [&](int seed) {
    PlanRequest request = shared;
    request.seed = static_cast<std::uint32_t>(seed);
    request.params = {{"connection", connection(seed)}};
    return plan_once(request).path;
  };
  const auto expected = alone<RowMatrix>(kThreads, job);
  const auto got = in_threads<RowMatrix>(kThreads, job);
  for (int k = 0; k < kThreads; ++k) {
    ASSERT_GT(expected[k].rows(), 0) << k;
    EXPECT_EQ(got[k], expected[k]) << k;
  }
}

}  // namespace

TEST(Threads, PlanarPlansOnASharedSceneMatchOneThread) {
  expect_the_same_plans_in_threads(small_request(swimmer7()), [](int seed) { return seed % 2 ? "hop" : "exact"; });
}

TEST(Threads, SpatialPlansAndACallbackConnectionFromSeveralThreads) {
  const int n = 6;
  const auto tree = rods(n);
  const auto spatial = std::make_shared<SpatialModel>(spatial_zero_momentum(tree, kRotation));
  const auto world = std::make_shared<JointLimits>(limits(n, 3.0));
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const Eigen::VectorXd goal = Eigen::VectorXd::NullaryExpr(n, [&] { return unit(rng); });
  const RowMatrix starts = goal.transpose().replicate(3, 1) + 0.25 * RowMatrix::NullaryExpr(3, n, [&] { return unit(rng); });
  PlanRequest request;
  request.model = spatial;
  request.world = world;
  request.goal = goal;
  request.starts = starts;
  request.time_limit = 600.0;
  expect_the_same_plans_in_threads(request, [](int) { return "exact"; });

  // A user's map behind a callback, called from every planning thread at once.
  const auto metric = swimmer7();
  const auto callback = std::make_shared<CallbackModel>(
      metric->chain(),
      [metric](const Eigen::VectorXd& theta, Eigen::Matrix3Xd& p) { p = zpm::testing::evaluate(*metric, theta); },
      metric->components());
  expect_the_same_plans_in_threads(small_request(callback), [](int) { return "hop"; });
}

TEST(Threads, SharedWorldsAnswerConcurrentQueriesAsAlone) {
  const Scenario scene = load_emplacement(ZPM_DATA_DIR "/emplacement.json", 3);
  const int n = 4;
  std::vector<CollisionShape> capsules;
  for (int body = 0; body <= n; ++body) {
    CollisionShape capsule;
    capsule.kind = CollisionShape::Kind::kCapsule;
    capsule.body = body;
    capsule.placement.rotation << 0, 0, 1, 0, 1, 0, -1, 0, 0;
    capsule.placement.translation = Eigen::Vector3d(0.15, 0.0, 0.0);
    capsule.size = Eigen::Vector3d(0.02, 0.24, 0.0);
    capsules.push_back(capsule);
  }
  CollisionShape ball;
  ball.placement.translation = Eigen::Vector3d(0.6, 0.3, 0.1);
  ball.size = Eigen::Vector3d(0.15, 0.0, 0.0);
  const SpatialCollisionWorld spatial(rods(n), capsules, {ball}, limits(n, 3.0), Pose3::identity());
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> unit(-2.0, 2.0);
  const int count = 64;
  std::vector<Eigen::VectorXd> planar_shapes, spatial_shapes;
  for (int k = 0; k < count + 1; ++k) {
    planar_shapes.push_back(Eigen::VectorXd::NullaryExpr(scene.world->n_joints(), [&] { return unit(rng); }));
    spatial_shapes.push_back(Eigen::VectorXd::NullaryExpr(n, [&] { return unit(rng); }));
  }
  // Each thread its own query objects, as the interface asks; the worlds shared.
  const std::function<Eigen::Vector4d(int)> job = [&](int k) {
    auto planar_query = scene.world->make_scratch();
    auto spatial_query = spatial.make_scratch();
    return Eigen::Vector4d(scene.world->clearance(planar_shapes[k], *planar_query),
                           scene.world->is_motion_valid(planar_shapes[k], planar_shapes[k + 1], *planar_query),
                           spatial.clearance(spatial_shapes[k], *spatial_query),
                           spatial.is_motion_valid(spatial_shapes[k], spatial_shapes[k + 1], *spatial_query));
  };
  const auto expected = alone<Eigen::Vector4d>(count, job);
  const auto got = in_threads<Eigen::Vector4d>(count, job);
  int valid = 0;
  for (int k = 0; k < count; ++k) {
    EXPECT_EQ(got[k], expected[k]) << k;
    valid += expected[k][3] > 0.0;
  }
  EXPECT_GT(valid, 0);
  EXPECT_LT(valid, count);
}
