#include "zpm/spatial/spatial_tree.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <stdexcept>
#include <string>

#include "zpm/math/checks.hpp"

namespace zpm {

namespace {

void check_inertia(const BodyInertia& body, const std::string& name) {
  if (!(body.mass >= 0.0) || !std::isfinite(body.mass)) throw std::invalid_argument(name + ".mass must be >= 0");
  require_finite((name + ".com").c_str(), body.com);
  require_finite((name + ".inertia").c_str(), body.inertia);
  if ((body.inertia - body.inertia.transpose()).norm() > 1e-9 * (1.0 + body.inertia.norm()))
    throw std::invalid_argument(name + ".inertia must be symmetric");
  if (Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(body.inertia).eigenvalues().minCoeff() <
      -1e-12 * (1.0 + body.inertia.norm()))
    throw std::invalid_argument(name + ".inertia must be positive semi-definite");
}

// Rotation by angle about a unit axis (Rodrigues).
Eigen::Matrix3d rotation(const Eigen::Vector3d& axis, double angle) {
  return Eigen::AngleAxisd(angle, axis).toRotationMatrix();
}

}  // namespace

Matrix6 BodyInertia::spatial() const {
  const Eigen::Matrix3d c = skew(com);
  Matrix6 m;
  m.topLeftCorner<3, 3>() = mass * Eigen::Matrix3d::Identity();
  m.topRightCorner<3, 3>() = -mass * c;
  m.bottomLeftCorner<3, 3>() = mass * c;
  m.bottomRightCorner<3, 3>() = inertia - mass * c * c;
  return m;
}

SpatialTree::SpatialTree(const BodyInertia& base, std::vector<RevoluteJoint> joints, std::vector<BodyInertia> bodies)
    : joints_(std::move(joints)) {
  if (bodies.size() != joints_.size())
    throw std::invalid_argument("bodies must have one entry per joint, got " + std::to_string(bodies.size()) +
                                " for " + std::to_string(joints_.size()) + " joints");
  bodies_.reserve(bodies.size() + 1);
  bodies_.push_back(base);
  for (auto& body : bodies) bodies_.push_back(body);
  double total = 0.0;
  for (int i = 0; i < n_bodies(); ++i) {
    check_inertia(bodies_[i], i == 0 ? "base" : "bodies[" + std::to_string(i - 1) + "]");
    total += bodies_[i].mass;
  }
  if (!(total > 0.0)) throw std::invalid_argument("the total mass must be positive");
  for (int j = 0; j < n_joints(); ++j) {
    const RevoluteJoint& joint = joints_[j];
    const std::string name = "joints[" + std::to_string(j) + "]";
    if (joint.parent < 0 || joint.parent > j)
      throw std::invalid_argument(name + ".parent must be an earlier body (0 .. " + std::to_string(j) + "), got " +
                                  std::to_string(joint.parent));
    if (std::abs(joint.axis.norm() - 1.0) > 1e-9) throw std::invalid_argument(name + ".axis must be a unit vector");
    require_pose((name + ".placement").c_str(), joint.placement);
  }
  spatial_.reserve(bodies_.size());
  for (const BodyInertia& body : bodies_) spatial_.push_back(body.spatial());
}

SpatialTreeData::SpatialTreeData(const SpatialTree& tree)
    : poses(tree.n_bodies()), joint_twists(tree.n_joints()), composite(tree.n_bodies()) {}

void forward_kinematics(const SpatialTree& tree, const Eigen::Ref<const Eigen::VectorXd>& q, SpatialTreeData& data) {
  const int n = tree.n_joints();
  require_size("q", q.size(), n);
  require_finite("q", q);
  require_size("data", static_cast<Eigen::Index>(data.poses.size()), tree.n_bodies());
  data.poses[0] = Pose3::identity();
  for (int j = 0; j < n; ++j) {
    const RevoluteJoint& joint = tree.joint(j);
    const Pose3 frame = compose(data.poses[joint.parent], joint.placement);
    // Turning about the axis leaves it in place: the joint's unit twist is
    // that of a rotation about the line through the frame's origin.
    const Eigen::Vector3d w = frame.rotation * joint.axis;
    data.joint_twists[j].head<3>() = -w.cross(frame.translation);
    data.joint_twists[j].tail<3>() = w;
    data.poses[j + 1] = {frame.rotation * rotation(joint.axis, q[j]), frame.translation};
  }
}

void metric_model_map(const SpatialTree& tree, const std::vector<Matrix6>& metrics,
                           const Eigen::Ref<const Eigen::VectorXd>& q, SpatialTreeData& data,
                           Eigen::Ref<Eigen::Matrix<double, 6, Eigen::Dynamic>> p) {
  const int n = tree.n_joints();
  require_shape("p", p.rows(), p.cols(), 6, n);
  require_size("metrics", static_cast<Eigen::Index>(metrics.size()), tree.n_bodies());
  forward_kinematics(tree, q, data);
  // Each body's metric in the base frame, Ad^-T M Ad^-1, then the subtree
  // sums from the leaves up (a child's index is above its parent's).
  for (int i = 0; i < tree.n_bodies(); ++i) {
    const Matrix6 to_body = adjoint(inverse(data.poses[i]));
    data.composite[i].noalias() = to_body.transpose() * metrics[i] * to_body;
  }
  for (int i = tree.n_bodies() - 1; i >= 1; --i) data.composite[tree.parent(i)] += data.composite[i];
  const Eigen::LDLT<Matrix6> total(data.composite[0]);
  // All mass (or drag) on a line, point masses in a row say, leaves the
  // locked metric singular: there is no P, and a solve would return noise.
  const auto pivots = total.vectorD();  // all positive for a positive-definite metric (rcond skips zero pivots)
  if (total.info() != Eigen::Success || !(pivots.minCoeff() > 1e-12 * pivots.cwiseAbs().maxCoeff()))
    throw std::invalid_argument("q: the locked metric (inertia or drag) of the robot is singular at this configuration");
  for (int j = 0; j < n; ++j) p.col(j).noalias() = -(total.solve(data.composite[j + 1] * data.joint_twists[j]));
}

void zero_momentum_map(const SpatialTree& tree, const Eigen::Ref<const Eigen::VectorXd>& q, SpatialTreeData& data,
                       Eigen::Ref<Eigen::Matrix<double, 6, Eigen::Dynamic>> p) {
  metric_model_map(tree, tree.spatial_inertias(), q, data, p);
}

BodyInertia combined(const BodyInertia& a, const BodyInertia& b) {
  BodyInertia out;
  out.mass = a.mass + b.mass;
  if (out.mass <= 0.0) return out;
  out.com = (a.mass * a.com + b.mass * b.com) / out.mass;
  auto shifted = [&](const BodyInertia& body) {
    const Eigen::Vector3d d = body.com - out.com;
    return Eigen::Matrix3d(body.inertia + body.mass * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose()));
  };
  out.inertia = shifted(a) + shifted(b);
  return out;
}

SpatialTree with_base_body(const SpatialTree& tree, const BodyInertia& extra) {
  std::vector<RevoluteJoint> joints;
  std::vector<BodyInertia> bodies;
  for (int j = 0; j < tree.n_joints(); ++j) {
    joints.push_back(tree.joint(j));
    bodies.push_back(tree.body(j + 1));
  }
  return SpatialTree(combined(tree.body(0), extra), std::move(joints), std::move(bodies));
}

}  // namespace zpm
