// ZPMRRT on a 3D robot: the planner, written against PerturbationMap and
// ShapeValidity, plans on the six-row map of a spatial tree as on a planar
// chain, and the base's attitude, integrated afresh along the returned path
// with fine substeps, does not change anywhere along it.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "zpm/manifold/base_integration.hpp"
#include "zpm/manifold/shape_validity.hpp"
#include "zpm/math/se3.hpp"
#include "zpm/planning/planning.hpp"
#include "zpm/spatial/collision_shape.hpp"
#include "zpm/spatial/spatial_collision_world.hpp"
#include "zpm/spatial/spatial_model.hpp"

using namespace zpm;

namespace {

// Ten solid rods in series, joints alternating about z and y.
std::shared_ptr<const SpatialTree> rod_chain(int n) {
  const double length = 0.3, radius = 0.015;
  auto rod = [&](double mass) {
    BodyInertia b;
    b.mass = mass;
    b.com = Eigen::Vector3d(0.5 * length, 0.0, 0.0);
    const double across = mass * (3.0 * radius * radius + length * length) / 12.0;
    b.inertia = Eigen::Vector3d(0.5 * mass * radius * radius, across, across).asDiagonal();
    return b;
  };
  std::vector<RevoluteJoint> joints;
  std::vector<BodyInertia> bodies;
  for (int j = 0; j < n; ++j) {
    joints.push_back({j, {Eigen::Matrix3d::Identity(), Eigen::Vector3d(length, 0.0, 0.0)},
                      j % 2 == 0 ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitY()});
    bodies.push_back(rod(1.0));
  }
  return std::make_shared<SpatialTree>(rod(5.0), joints, bodies);
}

}  // namespace

TEST(SpatialPlanning, ExactPlansKeepTheBasesAttitude) {
  const int n = 10;
  const auto tree = rod_chain(n);
  PlanRequest request;
  const auto model = std::make_shared<SpatialModel>(spatial_zero_momentum(tree, kRotation));
  request.model = model;
  RowMatrix limits(n, 2);
  limits.col(0).setConstant(-3.0);
  limits.col(1).setConstant(3.0);
  request.world = std::make_shared<JointLimits>(limits);
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  request.goal = Eigen::VectorXd::NullaryExpr(n, [&] { return unit(rng); });
  request.starts = RowMatrix(4, n);
  for (Eigen::Index r = 0; r < request.starts.rows(); ++r)
    request.starts.row(r) = request.goal.transpose() + 0.6 * RowMatrix::NullaryExpr(1, n, [&] { return unit(rng); });
  // Steps of 0.05 rad: a step's drift is O(dt^5), and single 0.1-rad steps of
  // this chain turn the base by up to 1.7e-8 rad (measured), so that a path
  // of a few dozen could reach the bound; at 0.05 they turn it by < 1e-9.
  request.params = {{"connection", "exact"}, {"dt", "0.05"}};
  // A bound, not a speed test: Release plans this draw in 0.2 s (55 vertices;
  // draw 4 took 1.6 s, 122 s sanitized); the sanitized build, on a loaded
  // 2-core machine, once timed out at 20 s (the plan is the same whatever the
  // time, until a timeout).
  request.time_limit = 300.0;
  const PlanAttempt outcome = plan_once(request);
  ASSERT_TRUE(outcome.solved) << outcome.status;
  EXPECT_TRUE(outcome.exact);
  EXPECT_EQ((outcome.path.row(0) - request.starts.row(outcome.start_index)).norm(), 0.0);
  EXPECT_LT((outcome.path.bottomRows<1>().transpose() - request.goal).norm(), 1e-12);
  // Along the whole path, not only at its end.
  const std::vector<Pose3> poses = integrate_base(*model, outcome.path, Pose3::identity(), 1e-3);
  double turned = 0.0;
  for (const Pose3& pose : poses) turned = std::max(turned, log(pose).tail<3>().norm());
  EXPECT_LT(turned, 1e-7);
  // Its position is not held (the arm moves the centre of mass): it does move.
  EXPECT_GT(poses.back().translation.norm(), 1e-3);
}

TEST(SpatialPlanning, ComponentMasksAreChecked) {
  const auto tree = rod_chain(3);
  EXPECT_THROW(spatial_zero_momentum(tree, 0u), std::invalid_argument);
  EXPECT_THROW(spatial_zero_momentum(tree, 64u), std::invalid_argument);
  EXPECT_THROW(spatial_zero_momentum(nullptr), std::invalid_argument);
  EXPECT_EQ(spatial_zero_momentum(tree, kRotation).n_selected(), 3);
  EXPECT_THROW(spatial_viscous_rods(tree, {1.0, 1.0}, 2.0, 0.01), std::invalid_argument);  // 4 bodies
  EXPECT_THROW(spatial_viscous_rods(tree, {1.0, 1.0, 1.0, 0.0}, 2.0, 0.01), std::invalid_argument);
  EXPECT_THROW(spatial_viscous_rods(tree, {1.0, 1.0, 1.0, 1.0}, 0.0, 0.01), std::invalid_argument);
  std::vector<Matrix6> asymmetric(4, Matrix6::Identity());
  asymmetric[2](0, 1) = 1.0;
  EXPECT_THROW(SpatialModel(tree, asymmetric, kRotation), std::invalid_argument);
}

// Among obstacles: spheres placed where the links pass halfway along the
// straight joint-space line from a start to the goal, so that line collides;
// the exact plan goes around them, valid under dense sampling, and keeps the
// base's attitude along the whole path.
TEST(SpatialPlanning, ExactPlansAmongObstaclesAreValidAndKeepTheAttitude) {
  const int n = 7;
  const double length = 0.3;
  const auto tree = rod_chain(n);
  std::vector<CollisionShape> capsules;
  Eigen::Matrix3d z_to_x;
  z_to_x << 0, 0, 1, 0, 1, 0, -1, 0, 0;
  for (int body = 0; body <= n; ++body) {
    CollisionShape capsule;
    capsule.kind = CollisionShape::Kind::kCapsule;
    capsule.body = body;
    capsule.placement.rotation = z_to_x;
    capsule.placement.translation = Eigen::Vector3d(0.5 * length, 0.0, 0.0);
    capsule.size = Eigen::Vector3d(0.02, 0.8 * length, 0.0);
    capsules.push_back(capsule);
  }
  RowMatrix limits(n, 2);
  limits.col(0).setConstant(-3.0);
  limits.col(1).setConstant(3.0);
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const Eigen::VectorXd goal = Eigen::VectorXd::NullaryExpr(n, [&] { return unit(rng); });
  RowMatrix starts(3, n);
  for (Eigen::Index r = 0; r < starts.rows(); ++r)
    starts.row(r) = goal.transpose() + 0.8 * RowMatrix::NullaryExpr(1, n, [&] { return unit(rng); });
  const Eigen::VectorXd chord_start = starts.row(0).transpose();
  SpatialTreeData halfway(*tree);
  forward_kinematics(*tree, 0.5 * (chord_start + goal), halfway);
  std::vector<CollisionShape> obstacles;
  std::shared_ptr<SpatialCollisionWorld> world;
  for (int body = n; body >= 2 && obstacles.size() < 2; --body) {
    CollisionShape ball;
    ball.kind = CollisionShape::Kind::kSphere;
    const Pose3& link = halfway.poses[body];
    ball.placement.translation = link.translation + link.rotation * Eigen::Vector3d(0.5 * length, 0.0, 0.0);
    ball.size = Eigen::Vector3d(0.05, 0.0, 0.0);
    std::vector<CollisionShape> trial = obstacles;
    trial.push_back(ball);
    const auto candidate = std::make_shared<SpatialCollisionWorld>(tree, capsules, trial, limits, Pose3::identity());
    auto query = candidate->make_scratch();
    bool clear = candidate->is_valid(goal, *query);
    for (Eigen::Index r = 0; r < starts.rows(); ++r) clear = clear && candidate->is_valid(starts.row(r).transpose(), *query);
    if (!clear) continue;
    obstacles = trial;
    world = candidate;
  }
  ASSERT_GE(obstacles.size(), 1u);
  auto query = world->make_scratch();
  ASSERT_FALSE(world->is_motion_valid(chord_start, goal, *query)) << "the obstacles must block the straight line";

  PlanRequest request;
  const auto model = std::make_shared<SpatialModel>(spatial_zero_momentum(tree, kRotation));
  request.model = model;
  request.world = world;
  request.goal = goal;
  request.starts = starts;
  request.params = {{"connection", "exact"}, {"dt", "0.05"}};
  request.time_limit = 300.0;  // a bound for the sanitized build, not a speed test
  const PlanAttempt outcome = plan_once(request);
  ASSERT_TRUE(outcome.solved) << outcome.status;
  EXPECT_TRUE(outcome.exact);
  EXPECT_LT((outcome.path.bottomRows<1>().transpose() - goal).norm(), 1e-12);
  for (Eigen::Index r = 0; r + 1 < outcome.path.rows(); ++r)
    for (int s = 0; s <= 16; ++s) {
      const Eigen::VectorXd q = outcome.path.row(r) + (s / 16.0) * (outcome.path.row(r + 1) - outcome.path.row(r));
      ASSERT_TRUE(world->is_valid(q, *query)) << "row " << r << ", sample " << s;
    }
  const std::vector<Pose3> poses = integrate_base(*model, outcome.path, Pose3::identity(), 1e-3);
  double turned = 0.0;
  for (const Pose3& pose : poses) turned = std::max(turned, log(pose).tail<3>().norm());
  EXPECT_LT(turned, 1e-7);
}
