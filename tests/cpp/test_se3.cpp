// SE(3) algebra against 4x4 matrices: Eigen's matrix exponential and
// logarithm (a Pade/Schur method, not Rodrigues' formula), conjugation and
// commutators; the Magnus step against a fine Runge-Kutta solution of the
// matrix ODE g' = g hat(xi(t)).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>
#include <unsupported/Eigen/MatrixFunctions>

#include "zpm/math/se2.hpp"
#include "zpm/math/se3.hpp"

using namespace zpm;

namespace {

Twist3 vee_se3(const Eigen::Matrix4d& m) {
  Twist3 xi;
  xi << m(0, 3), m(1, 3), m(2, 3), m(2, 1), m(0, 2), m(1, 0);
  return xi;
}

Twist3 random_twist(std::mt19937& rng, double angle) {
  std::normal_distribution<double> normal;
  Eigen::Vector3d axis(normal(rng), normal(rng), normal(rng));
  Twist3 xi;
  xi.head<3>() = Eigen::Vector3d(normal(rng), normal(rng), normal(rng));
  xi.tail<3>() = angle * axis.normalized();
  return xi;
}

Pose3 from_matrix(const Eigen::Matrix4d& m) { return {m.topLeftCorner<3, 3>(), m.topRightCorner<3, 1>()}; }

// Rotation angles that exercise every branch: zero, the series, the closed
// forms, and up to pi.
const double kAngles[] = {0.0, 1e-9, 3e-5, 1e-3, 0.7, 2.0, 3.0, M_PI - 1e-3, M_PI - 1e-8};

}  // namespace

TEST(SE3, ExponentialMatchesTheMatrixExponential) {
  std::mt19937 rng(1);
  for (double angle : kAngles) {
    for (int trial = 0; trial < 5; ++trial) {
      const Twist3 xi = random_twist(rng, angle);
      const Eigen::Matrix4d reference = hat(xi).exp();
      EXPECT_TRUE(exp(xi).matrix().isApprox(reference, 1e-12)) << "angle " << angle;
      EXPECT_LT((exp(xi).rotation.transpose() * exp(xi).rotation - Eigen::Matrix3d::Identity()).norm(), 1e-14);
    }
  }
}

TEST(SE3, LogarithmInvertsTheExponential) {
  std::mt19937 rng(2);
  for (double angle : kAngles) {
    for (int trial = 0; trial < 5; ++trial) {
      const Twist3 xi = random_twist(rng, angle);
      const Pose3 g = from_matrix(hat(xi).exp());
      const Twist3 back = log(g);
      // At pi the axis is determined up to sign; exp of either is g.
      EXPECT_TRUE(exp(back).matrix().isApprox(g.matrix(), 1e-9)) << "angle " << angle;
      if (angle < 3.0) {
        EXPECT_LT((back - xi).norm(), 1e-9 * (1.0 + xi.norm())) << "angle " << angle;
        // Against Eigen's matrix logarithm, away from pi where it is unique.
        EXPECT_LT((vee_se3(g.matrix().log()) - back).norm(), 1e-9) << "angle " << angle;
      }
    }
  }
}

TEST(SE3, ComposeAndInverseMatchMatrices) {
  std::mt19937 rng(3);
  const Pose3 a = exp(random_twist(rng, 1.1)), b = exp(random_twist(rng, 2.5));
  EXPECT_TRUE(compose(a, b).matrix().isApprox(a.matrix() * b.matrix(), 1e-14));
  EXPECT_TRUE(inverse(a).matrix().isApprox(a.matrix().inverse(), 1e-13));
}

TEST(SE3, AdjointConjugatesAndBracketIsTheCommutator) {
  std::mt19937 rng(4);
  for (int trial = 0; trial < 10; ++trial) {
    const Pose3 g = exp(random_twist(rng, 0.3 * trial));
    const Twist3 xi = random_twist(rng, 0.9), eta = random_twist(rng, 1.7);
    const Eigen::Matrix4d conjugated = g.matrix() * hat(xi) * g.matrix().inverse();
    EXPECT_LT((adjoint(g) * xi - vee_se3(conjugated)).norm(), 1e-12);
    EXPECT_LT((bracket(xi, eta) - vee_se3(hat(xi) * hat(eta) - hat(eta) * hat(xi))).norm(), 1e-12);
    EXPECT_LT((ad(xi) * eta - bracket(xi, eta)).norm(), 1e-12);
    // Ad_exp(xi) = exp(ad_xi): the group and algebra adjoints agree.
    const Matrix6 exponential = ad(xi).exp();
    EXPECT_TRUE(adjoint(exp(xi)).isApprox(exponential, 1e-11));
  }
}

TEST(SE3, PlanarTwistsReproduceSE2) {
  const Twist2 planar(0.8, -0.3, 1.3);
  Twist3 xi = Twist3::Zero();
  xi << planar.x(), planar.y(), 0.0, 0.0, 0.0, planar.z();
  const Pose2 g2 = exp(planar);
  const Pose3 g3 = exp(xi);
  EXPECT_NEAR(g3.translation.x(), g2.x(), 1e-15);
  EXPECT_NEAR(g3.translation.y(), g2.y(), 1e-15);
  EXPECT_NEAR(std::atan2(g3.rotation(1, 0), g3.rotation(0, 0)), g2.z(), 1e-15);
}

namespace {

// A time-varying body twist with no closed-form flow.
Twist3 twist_field(double t) {
  Twist3 xi;
  xi << std::cos(2.0 * t), 0.5 * t, std::sin(t), 1.2 * std::sin(3.0 * t), 0.8, std::cos(t) - 0.3 * t;
  return xi;
}

Eigen::Matrix4d runge_kutta(double t_end, int steps) {
  Eigen::Matrix4d g = Eigen::Matrix4d::Identity();
  const double h = t_end / steps;
  auto f = [](const Eigen::Matrix4d& y, double t) -> Eigen::Matrix4d { return y * hat(twist_field(t)); };
  for (int k = 0; k < steps; ++k) {
    const double t = k * h;
    const Eigen::Matrix4d k1 = f(g, t), k2 = f(g + 0.5 * h * k1, t + 0.5 * h), k3 = f(g + 0.5 * h * k2, t + 0.5 * h),
                          k4 = f(g + h * k3, t + h);
    g += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }
  return g;
}

Pose3 magnus(double t_end, int steps) {
  Pose3 g;
  const double h = t_end / steps, node = std::sqrt(3.0) / 6.0;
  for (int k = 0; k < steps; ++k)
    g = magnus4_step(g, twist_field((k + 0.5 - node) * h), twist_field((k + 0.5 + node) * h), h);
  return g;
}

}  // namespace

TEST(SE3, MagnusStepConvergesAtFourthOrder) {
  const double t_end = 2.0;
  const Eigen::Matrix4d reference = runge_kutta(t_end, 200000);  // RK4 error ~1e-19 here
  double previous = 0.0;
  for (int steps : {10, 20, 40, 80}) {
    const double error = (magnus(t_end, steps).matrix() - reference).norm();
    if (previous > 0.0) {
      const double order = std::log2(previous / error);
      EXPECT_GT(order, 3.7) << steps << " steps";
      EXPECT_LT(order, 4.5) << steps << " steps";
    }
    previous = error;
  }
  // A constant twist is followed exactly, in one step.
  Twist3 xi;
  xi << 0.3, -0.2, 0.9, 1.1, -0.4, 0.6;
  EXPECT_TRUE(magnus4_step(Pose3::identity(), xi, xi, 1.0).matrix().isApprox(hat(xi).exp(), 1e-13));
}
