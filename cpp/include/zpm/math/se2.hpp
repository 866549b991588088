/// @file
/// SE(2) algebra on poses (x, y, psi) and twists (v_x, v_y, omega).
///
/// A pose g = (R(psi), t) maps points of its frame into the parent frame. A
/// twist is a body velocity unless a function says otherwise; hat(xi) is the
/// 3x3 matrix [[omega * J, v], [0, 0]] with J the quarter turn.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "zpm/math/types.hpp"

namespace zpm {

using Pose2 = Eigen::Vector3d;   ///< (x, y, psi), psi not wrapped
using Twist2 = Eigen::Vector3d;  ///< (v_x, v_y, omega)

inline Pose2 compose(const Pose2& a, const Pose2& b) {
  const double c = std::cos(a.z()), s = std::sin(a.z());
  return Pose2(a.x() + c * b.x() - s * b.y(), a.y() + s * b.x() + c * b.y(), a.z() + b.z());
}

inline Pose2 inverse(const Pose2& g) {
  const double c = std::cos(g.z()), s = std::sin(g.z());
  return Pose2(-c * g.x() - s * g.y(), s * g.x() - c * g.y(), -g.z());
}

/// Ad_g: maps a twist expressed in g's frame to the parent frame,
/// Ad_g (v, w) = (R v + w (t_y, -t_x), w).
inline Eigen::Matrix3d adjoint(const Pose2& g) {
  const double c = std::cos(g.z()), s = std::sin(g.z());
  Eigen::Matrix3d ad;
  ad << c, -s, g.y(),
        s, c, -g.x(),
        0, 0, 1;
  return ad;
}

/// Twist of a unit-rate rotation about the point q, expressed in q's frame.
inline Twist2 rotation_twist(double qx, double qy) { return Twist2(qy, -qx, 1.0); }

/// exp(hat(xi)) as a pose: the displacement after following the constant body
/// twist xi for unit time.
inline Pose2 exp(const Twist2& xi) {
  const double w = xi.z();
  double a, b;  // sin(w)/w and (1 - cos(w))/w, by series near w = 0
  if (std::abs(w) < 1e-4) {
    const double w2 = w * w;
    a = 1.0 - w2 / 6.0 + w2 * w2 / 120.0;
    b = w / 2.0 - w * w2 / 24.0;
  } else {
    a = std::sin(w) / w;
    b = (1.0 - std::cos(w)) / w;
  }
  return Pose2(a * xi.x() - b * xi.y(), b * xi.x() + a * xi.y(), w);
}

/// Lie bracket [a, b] = hat(a) hat(b) - hat(b) hat(a), as a twist.
inline Twist2 bracket(const Twist2& a, const Twist2& b) {
  return Twist2(-a.z() * b.y() + b.z() * a.y(), a.z() * b.x() - b.z() * a.x(), 0.0);
}

/// One fourth-order Magnus step of length h for g_dot = g hat(xi(t)), from the
/// body twists at the two Gauss points (as in se3.hpp's magnus4_step).
inline Pose2 magnus4_step(const Pose2& g, const Twist2& xi1, const Twist2& xi2, double h) {
  const Twist2 omega = (0.5 * h) * (xi1 + xi2) + (std::sqrt(3.0) / 12.0 * h * h) * bracket(xi1, xi2);
  return compose(g, exp(omega));
}

/// Throws std::invalid_argument naming the argument unless pose is finite.
inline void require_pose(const char* name, const Pose2& pose) {
  if (!pose.allFinite()) throw std::invalid_argument(std::string(name) + " must be finite (no NaN or inf)");
}

/// Poses stacked as the rows (x, y, psi) of a k x 3 matrix.
inline RowMatrix as_rows(const std::vector<Pose2>& poses) {
  RowMatrix rows(static_cast<Eigen::Index>(poses.size()), 3);
  for (std::size_t k = 0; k < poses.size(); ++k) rows.row(static_cast<Eigen::Index>(k)) = poses[k].transpose();
  return rows;
}

}  // namespace zpm
