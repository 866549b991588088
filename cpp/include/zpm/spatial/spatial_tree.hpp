/// @file
/// Spatial kinematic trees of rigid bodies joined by revolute joints, on a
/// floating base, and their zero-momentum perturbation map.
///
/// Body 0 is the base (the URDF root on a free joint); body i >= 1 hangs from
/// body parent[i] < i by revolute joint i - 1, so q[i - 1] is that joint's
/// angle and the joints are numbered in topological order, as Pinocchio
/// numbers them. Poses and twists follow se3.hpp: a twist is (v, omega),
/// linear part first. The base twist xi_b is the body twist of the base, in
/// the base frame (Pinocchio's free-flyer velocity, v[0:6]).
///
/// Sizes are checked: a q or matrix of the wrong size throws
/// std::invalid_argument naming the argument (zpm/math/checks.hpp).
#pragma once

#include <Eigen/Core>
#include <vector>

#include "zpm/manifold/metric_connection.hpp"
#include "zpm/math/se3.hpp"
#include "zpm/math/types.hpp"

namespace zpm {

/// Mass, centre of mass (body frame) and rotational inertia about the centre of
/// mass (body axes) of one body.
struct BodyInertia {
  double mass = 0.0;
  Eigen::Vector3d com = Eigen::Vector3d::Zero();
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();

  /// The 6x6 spatial inertia about the body origin, (v, omega) order:
  /// [[m I, -m skew(c)], [m skew(c), I_c - m skew(c)^2]].
  Matrix6 spatial() const;
};

/// A revolute joint: its frame in the parent body's frame at q = 0, and its unit
/// axis in that frame. The child body's frame is the joint frame turned by q.
struct RevoluteJoint {
  int parent = 0;
  Pose3 placement;
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
};

/// The constant description of a tree: the base inertia, then per joint its
/// geometry and the inertia of the body it carries.
class SpatialTree {
 public:
  /// Throws std::invalid_argument for a joint whose parent is not an earlier
  /// body, an axis that is not of unit length, an inertia that is not
  /// symmetric positive semi-definite, a negative mass, or a total mass <= 0.
  SpatialTree(const BodyInertia& base, std::vector<RevoluteJoint> joints, std::vector<BodyInertia> bodies);

  int n_joints() const { return static_cast<int>(joints_.size()); }
  int n_bodies() const { return n_joints() + 1; }
  const RevoluteJoint& joint(int j) const { return joints_[j]; }
  /// Body 0 is the base, body j + 1 the one joint j carries.
  const BodyInertia& body(int i) const { return bodies_[i]; }
  int parent(int body) const { return body == 0 ? -1 : joints_[body - 1].parent; }
  /// body(i).spatial(), computed once, for every body.
  const std::vector<Matrix6>& spatial_inertias() const { return spatial_; }

 private:
  std::vector<RevoluteJoint> joints_;
  std::vector<BodyInertia> bodies_;
  std::vector<Matrix6> spatial_;
};

/// Two rigidly joined bodies as one (both in the same frame): masses add, the
/// centre of mass is the weighted mean, inertias move to it by the
/// parallel-axis theorem.
BodyInertia combined(const BodyInertia& a, const BodyInertia& b);

/// The tree with `extra` fixed to its base (in the base's frame): a satellite's
/// bus under an arm read from a URDF, say.
SpatialTree with_base_body(const SpatialTree& tree, const BodyInertia& extra);

/// Bodies' inertia about the base frame's origin, in base axes, in the form
/// that adds up over bodies (Pinocchio's Inertia, kept summable): mass, first
/// moment m c and rotational inertia about the origin.
struct InertiaSum {
  double mass = 0.0;
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();
  Eigen::Matrix3d rotational = Eigen::Matrix3d::Zero();

  /// body's inertia with its frame at pose in the base frame.
  static InertiaSum placed(const BodyInertia& body, const Pose3& pose);
  InertiaSum& operator+=(const InertiaSum& other);
  /// The 6x6 spatial inertia [[m I, -skew(h)], [skew(h), I_o]].
  Matrix6 matrix() const;
  /// The momentum of the bodies moving with the twist xi, matrix() * xi.
  Twist3 momentum(const Twist3& xi) const;
};

// Inline: the sweeps call them per body.
inline InertiaSum InertiaSum::placed(const BodyInertia& body, const Pose3& pose) {
  InertiaSum out;
  out.mass = body.mass;
  const Eigen::Vector3d c = pose.rotation * body.com + pose.translation;
  out.moment = body.mass * c;
  // Parallel axes from the centre of mass to the origin: I_o = I_c + m (|c|^2 1 - c c^T).
  const Eigen::Matrix3d turned_inertia = pose.rotation * body.inertia;
  out.rotational.noalias() = turned_inertia * pose.rotation.transpose();
  out.rotational.noalias() -= out.moment * c.transpose();
  out.rotational.diagonal().array() += out.moment.dot(c);
  return out;
}

inline InertiaSum& InertiaSum::operator+=(const InertiaSum& other) {
  mass += other.mass;
  moment += other.moment;
  rotational += other.rotational;
  return *this;
}

inline Matrix6 InertiaSum::matrix() const {
  Matrix6 m;
  m.topLeftCorner<3, 3>() = mass * Eigen::Matrix3d::Identity();
  m.topRightCorner<3, 3>() = -skew(moment);
  m.bottomLeftCorner<3, 3>() = skew(moment);
  m.bottomRightCorner<3, 3>() = rotational;
  return m;
}

inline Twist3 InertiaSum::momentum(const Twist3& xi) const {
  const Eigen::Vector3d v = xi.head<3>(), w = xi.tail<3>();
  Twist3 out;
  out.head<3>() = mass * v - moment.cross(w);
  out.tail<3>().noalias() = rotational * w;
  out.tail<3>() += moment.cross(v);
  return out;
}

/// Per-query scratch, sized once for a tree: no allocation per query.
struct SpatialTreeData {
  explicit SpatialTreeData(const SpatialTree& tree);
  std::vector<Pose3> poses;              ///< body i in the base frame
  std::vector<Twist3> joint_twists;      ///< unit twist of joint j, in the base frame
  std::vector<Matrix6> composite;        ///< metric of the subtree of body i, base frame (metric_model_map)
  std::vector<InertiaSum> inertias;      ///< inertia of the subtree of body i (zero_momentum_map)
};

/// Fills data.poses and data.joint_twists for the joint angles q (n_joints).
void forward_kinematics(const SpatialTree& tree, const Eigen::Ref<const Eigen::VectorXd>& q, SpatialTreeData& data);

/// P(q), 6 x n_joints, with xi_b = P(q) q_dot for a connection given by one
/// symmetric positive semi-definite 6x6 metric per body (body frame, about
/// its origin, (v, omega) order): sum_i Ad_i^T M_i Ad_i (xi_b + sum_{j <= i}
/// S_j q_dot_j) = 0, momentum for inertias, force balance for drag. So
/// P = -(M_total)^-1 [M_subtree(j) S_j]_j with the metrics moved to the base
/// frame and S_j the joint twists there (composite bodies: one sweep out, one
/// back). With a record, also fills what metric_map_derivative needs. Throws
/// std::invalid_argument if the locked metric is singular at q (all mass, or
/// all drag, on one line), or for metrics not one per body.
void metric_model_map(const SpatialTree& tree, const std::vector<Matrix6>& metrics,
                           const Eigen::Ref<const Eigen::VectorXd>& q, SpatialTreeData& data,
                           Eigen::Ref<Eigen::Matrix<double, 6, Eigen::Dynamic>> p, MetricSweep<6>* record = nullptr);

/// Zero total momentum, the metrics being the bodies' inertias: the same P as
/// metric_model_map, by composite inertias in summable form (Pinocchio's
/// centroidal map: the locked inertia and the coupling of every joint) and a
/// solve about the centre of mass.
void zero_momentum_map(const SpatialTree& tree, const Eigen::Ref<const Eigen::VectorXd>& q, SpatialTreeData& data,
                       Eigen::Ref<Eigen::Matrix<double, 6, Eigen::Dynamic>> p, MetricSweep<6>* record = nullptr);

/// Whether turning joint k moves joint j (body j + 1 in body k + 1's subtree).
JointRelations joint_relations(const SpatialTree& tree);

}  // namespace zpm
