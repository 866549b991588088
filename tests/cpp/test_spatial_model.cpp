// The 3D resistive-force map against drag summed along each rod: every rod's
// point velocities from finite differences of its pose (the base frame moving
// with xi_b = P q_dot), the drag force density -(t t^T + k (1 - t t^T)) v
// integrated by Gauss-Legendre quadrature (exact: the integrands are
// polynomials of degree <= 2 along a rod), its moment about the base origin,
// and the spin drag of the cylinder: force and torque must vanish.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>

#include "spatial_helpers.hpp"
#include "zpm/spatial/spatial_model.hpp"

using namespace zpm;
using zpm::testing::body_motions;
using zpm::testing::vee3;

namespace {

// A serial chain of rods of length l along their x axes, joints at the far
// ends about random unit axes.
std::shared_ptr<const SpatialTree> random_rod_chain(std::mt19937& rng, int n, double l) {
  std::normal_distribution<double> normal;
  BodyInertia rod;
  rod.mass = 1.0;
  rod.com = Eigen::Vector3d(0.5 * l, 0.0, 0.0);
  rod.inertia = Eigen::Vector3d(1e-4, l * l / 12, l * l / 12).asDiagonal();
  std::vector<RevoluteJoint> joints;
  for (int j = 0; j < n; ++j)
    joints.push_back({j, {Eigen::Matrix3d::Identity(), Eigen::Vector3d(l, 0.0, 0.0)},
                      Eigen::Vector3d(normal(rng), normal(rng), normal(rng)).normalized()});
  return std::make_shared<SpatialTree>(rod, joints, std::vector<BodyInertia>(n, rod));
}

// Total drag force and torque (base origin, base axes) on the rods.
Twist3 drag(const SpatialTree& tree, double l, double k, double radius, const Eigen::VectorXd& q,
            const Eigen::VectorXd& q_dot, const Twist3& xi_b) {
  const double nodes[] = {-std::sqrt(0.6), 0.0, std::sqrt(0.6)}, weights[] = {5.0 / 9, 8.0 / 9, 5.0 / 9};
  Twist3 total = Twist3::Zero();
  for (const auto& [g, g_dot] : body_motions(tree, q, q_dot, xi_b)) {
    const Eigen::Vector3d t = g.block<3, 1>(0, 0);
    const Eigen::Matrix3d resistance = t * t.transpose() + k * (Eigen::Matrix3d::Identity() - t * t.transpose());
    for (int m = 0; m < 3; ++m) {
      const double s = 0.5 * l * (1.0 + nodes[m]);
      const Eigen::Vector4d point(s, 0.0, 0.0, 1.0);
      const Eigen::Vector3d force = -resistance * (g_dot * point).head<3>() * (0.5 * l * weights[m]);
      total.head<3>() += force;
      total.tail<3>() += (g * point).head<3>().cross(force);
    }
    const Eigen::Vector3d omega = vee3(g_dot.topLeftCorner<3, 3>() * g.topLeftCorner<3, 3>().transpose());
    total.tail<3>() -= k * radius * radius * l * omega.dot(t) * t;
  }
  return total;
}

}  // namespace

TEST(SpatialModel, ViscousRodsBalanceTheirDrag) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const double l = 0.4, k = 2.0, radius = 0.02;
  for (int n : {1, 4, 9}) {
    const auto tree = random_rod_chain(rng, n, l);
    const SpatialModel viscous =
        spatial_viscous_rods(tree, std::vector<double>(n + 1, l), k, radius, kAllSpatialComponents);
    SpatialTreeData data(*tree);
    Eigen::Matrix<double, 6, Eigen::Dynamic> p(6, n);
    for (int trial = 0; trial < 5; ++trial) {
      const Eigen::VectorXd q = Eigen::VectorXd::NullaryExpr(n, [&] { return 2.0 * unit(rng); });
      const Eigen::VectorXd q_dot = Eigen::VectorXd::NullaryExpr(n, [&] { return unit(rng); });
      viscous.perturbation_map(q, data, p);
      const Twist3 xi_b = p * q_dot;
      EXPECT_GT(xi_b.norm(), 1e-3);
      // Finite differences of the poses leave errors near 1e-9 (h = 1e-6).
      EXPECT_LT(drag(*tree, l, k, radius, q, q_dot, xi_b).norm(), 1e-8) << "n = " << n;
      // A base held still is not in balance.
      EXPECT_GT(drag(*tree, l, k, radius, q, q_dot, Twist3::Zero()).norm(), 1e-3);
    }
  }
}
