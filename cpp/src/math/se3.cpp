#include "zpm/math/se3.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <stdexcept>
#include <string>

#include "zpm/math/checks.hpp"

namespace zpm {

namespace {

// Below this rotation angle the closed forms lose digits to cancellation, and
// their Taylor series (to the printed order) are exact to double precision.
constexpr double kSmallAngle = 1e-4;

// Coefficients of Rodrigues' formula R = I + a W + b W^2 and of the left
// Jacobian V = I + b W + c W^2, W = skew(omega), t = |omega|:
// a = sin t / t, b = (1 - cos t) / t^2, c = (t - sin t) / t^3.
struct Coefficients {
  double a, b, c;
};

Coefficients coefficients(double t) {
  if (t < kSmallAngle) {
    const double t2 = t * t;
    return {1.0 - t2 / 6.0, 0.5 - t2 / 24.0, 1.0 / 6.0 - t2 / 120.0};
  }
  const double t2 = t * t;
  return {std::sin(t) / t, (1.0 - std::cos(t)) / t2, (t - std::sin(t)) / (t2 * t)};
}

}  // namespace

Eigen::Matrix4d Pose3::matrix() const {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.topLeftCorner<3, 3>() = rotation;
  m.topRightCorner<3, 1>() = translation;
  return m;
}

Eigen::Matrix4d hat(const Twist3& xi) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Zero();
  m.topLeftCorner<3, 3>() = skew(xi.tail<3>());
  m.topRightCorner<3, 1>() = xi.head<3>();
  return m;
}

Pose3 exp(const Twist3& xi) {
  const Eigen::Vector3d v = xi.head<3>(), w = xi.tail<3>();
  const Eigen::Matrix3d W = skew(w), W2 = W * W;
  const Coefficients k = coefficients(w.norm());
  const Eigen::Matrix3d V = Eigen::Matrix3d::Identity() + k.b * W + k.c * W2;
  return {Eigen::Matrix3d::Identity() + k.a * W + k.b * W2, V * v};
}

Twist3 log(const Pose3& g) {
  const Eigen::Matrix3d& R = g.rotation;
  const Eigen::Vector3d axial(R(2, 1) - R(1, 2), R(0, 2) - R(2, 0), R(1, 0) - R(0, 1));  // 2 sin t * axis
  // atan2, not acos of the trace: acos loses half the digits near 0 and pi.
  const double t = std::atan2(0.5 * axial.norm(), 0.5 * (R.trace() - 1.0));
  Eigen::Vector3d w;
  if (t < kSmallAngle) {
    w = 0.5 * (1.0 + t * t / 6.0) * axial;  // t / (2 sin t) to second order
  } else if (M_PI - t > 1e-6) {
    w = (t / (2.0 * std::sin(t))) * axial;
  } else {
    // Near pi the axial part vanishes; the axis is the dominant column of the
    // symmetric part of R + I, (1 + cos t) I + (1 - cos t) axis axis^T, its
    // sign taken from the axial part.
    const Eigen::Matrix3d S = 0.5 * (R + R.transpose()) + Eigen::Matrix3d::Identity();
    Eigen::Index column;
    S.diagonal().maxCoeff(&column);
    Eigen::Vector3d axis = S.col(column).normalized();
    if (axis.dot(axial) < 0.0) axis = -axis;
    w = t * axis;
  }
  // V^-1 = I - W/2 + (1/t^2) (1 - a / (2 b)) W^2, with a, b of Rodrigues' formula.
  const Eigen::Matrix3d W = skew(w), W2 = W * W;
  double d;
  if (t < kSmallAngle) {
    d = 1.0 / 12.0 + t * t / 720.0;
  } else {
    const Coefficients k = coefficients(t);
    d = (1.0 - k.a / (2.0 * k.b)) / (t * t);
  }
  Twist3 xi;
  xi.head<3>() = (Eigen::Matrix3d::Identity() - 0.5 * W + d * W2) * g.translation;
  xi.tail<3>() = w;
  return xi;
}

Matrix6 adjoint(const Pose3& g) {
  Matrix6 m = Matrix6::Zero();
  m.topLeftCorner<3, 3>() = g.rotation;
  m.topRightCorner<3, 3>() = skew(g.translation) * g.rotation;
  m.bottomRightCorner<3, 3>() = g.rotation;
  return m;
}

Matrix6 ad(const Twist3& xi) {
  Matrix6 m = Matrix6::Zero();
  const Eigen::Matrix3d W = skew(xi.tail<3>());
  m.topLeftCorner<3, 3>() = W;
  m.topRightCorner<3, 3>() = skew(xi.head<3>());
  m.bottomRightCorner<3, 3>() = W;
  return m;
}

Twist3 bracket(const Twist3& a, const Twist3& b) {
  Twist3 out;
  const Eigen::Vector3d va = a.head<3>(), wa = a.tail<3>(), vb = b.head<3>(), wb = b.tail<3>();
  out.head<3>() = wa.cross(vb) - wb.cross(va);
  out.tail<3>() = wa.cross(wb);
  return out;
}

Pose3 magnus4_step(const Pose3& g, const Twist3& xi1, const Twist3& xi2, double h) {
  const Twist3 omega = (0.5 * h) * (xi1 + xi2) + (std::sqrt(3.0) / 12.0 * h * h) * bracket(xi1, xi2);
  return compose(g, exp(omega));
}

void require_pose(const char* name, const Pose3& pose) {
  require_finite(name, pose.matrix());
  if ((pose.rotation.transpose() * pose.rotation - Eigen::Matrix3d::Identity()).norm() > 1e-9 ||
      pose.rotation.determinant() < 0.0)
    throw std::invalid_argument(std::string(name) + " must hold a rotation matrix");
}

}  // namespace zpm
