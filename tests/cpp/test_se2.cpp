// SE(2) algebra against 3x3 homogeneous matrices.
#include <gtest/gtest.h>

#include <Eigen/Dense>

#include "zpm/math/se2.hpp"

using namespace zpm;

namespace {

Eigen::Matrix3d matrix_se2(const Pose2& g) {
  Eigen::Matrix3d m = Eigen::Matrix3d::Identity();
  m.topLeftCorner<2, 2>() = Eigen::Rotation2Dd(g.z()).toRotationMatrix();
  m.topRightCorner<2, 1>() = g.head<2>();
  return m;
}

Eigen::Matrix3d hat_se2(const Twist2& xi) {
  Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
  m(0, 1) = -xi.z();
  m(1, 0) = xi.z();
  m.topRightCorner<2, 1>() = xi.head<2>();
  return m;
}

Twist2 vee_se2(const Eigen::Matrix3d& m) { return Twist2(m(0, 2), m(1, 2), m(1, 0)); }

const Pose2 kA(0.3, -1.2, 0.7), kB(-0.4, 0.5, -2.1);
const Twist2 kXi(0.8, -0.3, 1.3), kEta(-0.2, 0.9, -0.6);

}  // namespace

TEST(SE2, ComposeAndInverseMatchMatrices) {
  EXPECT_TRUE(matrix_se2(compose(kA, kB)).isApprox(matrix_se2(kA) * matrix_se2(kB), 1e-14));
  EXPECT_TRUE(matrix_se2(inverse(kA)).isApprox(matrix_se2(kA).inverse(), 1e-14));
  EXPECT_LT(compose(kA, inverse(kA)).norm(), 1e-15);
}

TEST(SE2, AdjointConjugatesTwists) {
  const Eigen::Matrix3d conj = matrix_se2(kA) * hat_se2(kXi) * matrix_se2(kA).inverse();
  EXPECT_TRUE((adjoint(kA) * kXi).isApprox(vee_se2(conj), 1e-14));
}

TEST(SE2, ExponentialIsTheLimitOfSmallSteps) {
  for (const Twist2& xi : {kXi, Twist2(0.5, 0.2, 1e-7), Twist2(0.5, 0.2, 0.0)}) {
    Eigen::Matrix3d product = Eigen::Matrix3d::Identity();
    const int steps = 1 << 16;
    // (I + hat/steps + hat^2/(2 steps^2)) to the power steps converges at O(1/steps^2).
    const Eigen::Matrix3d h = hat_se2(xi) / steps;
    const Eigen::Matrix3d step = Eigen::Matrix3d::Identity() + h + 0.5 * h * h + h * h * h / 6.0;
    for (int i = 0; i < steps; ++i) product = product * step;
    EXPECT_TRUE(matrix_se2(exp(xi)).isApprox(product, 1e-10)) << xi.transpose();
  }
}

TEST(SE2, BracketIsTheMatrixCommutator) {
  EXPECT_TRUE(bracket(kXi, kEta).isApprox(vee_se2(hat_se2(kXi) * hat_se2(kEta) - hat_se2(kEta) * hat_se2(kXi)), 1e-14));
}

TEST(SE2, RotationTwistFixesItsCentre) {
  const Twist2 xi = rotation_twist(0.4, -0.7);
  const Eigen::Vector3d point(0.4, -0.7, 1.0);
  EXPECT_LT((hat_se2(xi) * point).norm(), 1e-15);
}
