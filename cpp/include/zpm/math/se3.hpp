/// @file
/// SE(3) algebra on poses (R, p) and twists (v, omega).
///
/// A pose g = (R, p) maps points of its frame into the parent frame:
/// x_parent = R x + p. A twist is a body velocity (v, omega), linear part
/// first (Pinocchio's Motion order), unless a function says otherwise;
/// hat(xi) is the 4x4 matrix [[hat(omega), v], [0, 0]]. The planar se2.hpp is
/// the special case of rotations about z.
#pragma once

#include <Eigen/Core>

namespace zpm {

using Twist3 = Eigen::Matrix<double, 6, 1>;  ///< (v_x, v_y, v_z, omega_x, omega_y, omega_z)
using Matrix6 = Eigen::Matrix<double, 6, 6>;

struct Pose3 {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();

  static Pose3 identity() { return {}; }
  /// The homogeneous 4x4 matrix [[R, p], [0, 1]].
  Eigen::Matrix4d matrix() const;
};

// compose, inverse and skew are inline: the kinematic sweeps call them per body.

/// a * b: first b's frame in a's, then a's in the parent.
inline Pose3 compose(const Pose3& a, const Pose3& b) {
  return {a.rotation * b.rotation, a.rotation * b.translation + a.translation};
}

inline Pose3 inverse(const Pose3& g) {
  const Eigen::Matrix3d rt = g.rotation.transpose();
  return {rt, -(rt * g.translation)};
}

/// The skew matrix of w: skew(w) x = w x x.
inline Eigen::Matrix3d skew(const Eigen::Vector3d& w) {
  Eigen::Matrix3d m;
  m << 0.0, -w.z(), w.y(),
       w.z(), 0.0, -w.x(),
       -w.y(), w.x(), 0.0;
  return m;
}
/// hat(xi) = [[skew(omega), v], [0, 0]].
Eigen::Matrix4d hat(const Twist3& xi);

/// exp(hat(xi)): the displacement after following the constant body twist xi
/// for unit time (Rodrigues' formula and its left Jacobian, series near 0).
Pose3 exp(const Twist3& xi);
/// The twist xi with exp(xi) = g and |omega| <= pi (at a rotation by pi, one of
/// the two opposite axes).
Twist3 log(const Pose3& g);

/// Ad_g: maps a twist expressed in g's frame to the parent frame,
/// hat(Ad_g xi) = g hat(xi) g^-1; Ad_g = [[R, skew(p) R], [0, R]].
Matrix6 adjoint(const Pose3& g);
/// ad_xi: the matrix of the bracket with xi, ad_xi = [[skew(w), skew(v)], [0, skew(w)]].
Matrix6 ad(const Twist3& xi);
/// Lie bracket [a, b] = hat(a) hat(b) - hat(b) hat(a), as a twist.
Twist3 bracket(const Twist3& a, const Twist3& b);

/// One step of g_dot = g hat(xi(t)) over [t, t + h] by the fourth-order
/// Magnus method with two Gauss points: xi1 = xi(t + (1/2 - sqrt(3)/6) h),
/// xi2 = xi(t + (1/2 + sqrt(3)/6) h), g <- g exp(h/2 (xi1 + xi2) +
/// sqrt(3) h^2 / 12 [xi1, xi2]) (the bracket's order is that of a body twist,
/// g on the left). Global error O(h^4).
Pose3 magnus4_step(const Pose3& g, const Twist3& xi1, const Twist3& xi2, double h);

/// Throws std::invalid_argument naming the argument unless pose is finite and
/// its rotation orthonormal (to 1e-9) with determinant +1.
void require_pose(const char* name, const Pose3& pose);

}  // namespace zpm
