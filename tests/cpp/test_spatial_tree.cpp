// The zero-momentum map of spatial trees against momentum summed body by body:
// each body's velocity from finite differences of forward kinematics, its
// linear momentum m c_dot and its angular momentum c x m c_dot + I omega about
// the base origin, added up; with xi_b = P q_dot the total must vanish.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>

#include "spatial_helpers.hpp"
#include "zpm/spatial/spatial_tree.hpp"

using namespace zpm;
using zpm::testing::body_motions;
using zpm::testing::random_tree;
using zpm::testing::vee3;

namespace {

// Linear and angular momentum (about the base origin, base axes) of all bodies.
Twist3 momentum(const SpatialTree& tree, const Eigen::VectorXd& q, const Eigen::VectorXd& q_dot, const Twist3& xi_b) {
  const auto motions = body_motions(tree, q, q_dot, xi_b);
  Twist3 total = Twist3::Zero();
  for (int i = 0; i < tree.n_bodies(); ++i) {
    const auto& [g, g_dot] = motions[i];
    const BodyInertia& body = tree.body(i);
    const Eigen::Vector4d c(body.com.x(), body.com.y(), body.com.z(), 1.0);
    const Eigen::Vector3d position = (g * c).head<3>(), velocity = (g_dot * c).head<3>();
    const Eigen::Matrix3d r = g.topLeftCorner<3, 3>();
    const Eigen::Vector3d omega = vee3(g_dot.topLeftCorner<3, 3>() * r.transpose());
    total.head<3>() += body.mass * velocity;
    total.tail<3>() += body.mass * position.cross(velocity) + r * body.inertia * r.transpose() * omega;
  }
  return total;
}

}  // namespace

TEST(SpatialTree, ZeroMomentumMapCancelsTheMomentumOfEveryBody) {
  std::mt19937 rng(7);
  for (int n : {1, 3, 7, 12}) {
    const SpatialTree tree = random_tree(rng, n);
    SpatialTreeData data(tree);
    Eigen::Matrix<double, 6, Eigen::Dynamic> p(6, n);
    for (int trial = 0; trial < 5; ++trial) {
      const Eigen::VectorXd q = 2.0 * Eigen::VectorXd::Random(n), q_dot = Eigen::VectorXd::Random(n);
      zero_momentum_map(tree, q, data, p);
      const Twist3 xi_b = p * q_dot;
      EXPECT_GT(xi_b.norm(), 1e-3);  // the base does move
      EXPECT_LT(momentum(tree, q, q_dot, xi_b).norm(), 1e-7) << n << " joints";
      // And a base held still would carry momentum: the map is not trivially zero.
      EXPECT_GT(momentum(tree, q, q_dot, Twist3::Zero()).norm(), 1e-3);
    }
  }
}

TEST(SpatialTree, RefusesMalformedTrees) {
  BodyInertia base;
  base.mass = 1.0;
  base.inertia = Eigen::Matrix3d::Identity();
  RevoluteJoint bad_parent{2, Pose3::identity(), Eigen::Vector3d::UnitZ()};
  EXPECT_THROW(SpatialTree(base, {bad_parent}, {base}), std::invalid_argument);
  RevoluteJoint long_axis{0, Pose3::identity(), Eigen::Vector3d(0.0, 0.0, 2.0)};
  EXPECT_THROW(SpatialTree(base, {long_axis}, {base}), std::invalid_argument);
  BodyInertia negative = base;
  negative.inertia(0, 0) = -1.0;
  RevoluteJoint fine{0, Pose3::identity(), Eigen::Vector3d::UnitZ()};
  EXPECT_THROW(SpatialTree(base, {fine}, {negative}), std::invalid_argument);
  EXPECT_THROW(SpatialTree(base, {fine}, {}), std::invalid_argument);
  const SpatialTree tree(base, {fine}, {base});
  SpatialTreeData data(tree);
  Eigen::Matrix<double, 6, Eigen::Dynamic> p(6, 1);
  EXPECT_THROW(zero_momentum_map(tree, Eigen::VectorXd::Zero(2), data, p), std::invalid_argument);
  // Two point masses: no inertia about the line through them, no P.
  BodyInertia point;
  point.mass = 1.0;
  const SpatialTree dumbbell(point, {RevoluteJoint{0, exp(Twist3((Twist3() << 1, 0, 0, 0, 0, 0).finished())),
                                                   Eigen::Vector3d::UnitZ()}},
                             {point});
  SpatialTreeData dumbbell_data(dumbbell);
  EXPECT_THROW(zero_momentum_map(dumbbell, Eigen::VectorXd::Zero(1), dumbbell_data, p), std::invalid_argument);
}
