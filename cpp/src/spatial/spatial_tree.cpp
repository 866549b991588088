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

// r turned by angle about the unit axis (in r's frame). About a coordinate
// axis, the usual URDF joint, two columns mix and one stays: 12 products in
// place of Rodrigues' matrix and a 3x3 product.
Eigen::Matrix3d turned(const Eigen::Matrix3d& r, const Eigen::Vector3d& axis, double angle) {
  for (int a = 0; a < 3; ++a) {
    const int u = (a + 1) % 3, v = (a + 2) % 3;
    if (axis[u] != 0.0 || axis[v] != 0.0) continue;
    const double c = std::cos(angle), s = axis[a] > 0.0 ? std::sin(angle) : -std::sin(angle);
    Eigen::Matrix3d out;
    out.col(a) = r.col(a);
    out.col(u) = c * r.col(u) + s * r.col(v);
    out.col(v) = c * r.col(v) - s * r.col(u);
    return out;
  }
  return r * Eigen::AngleAxisd(angle, axis).toRotationMatrix();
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
    : poses(tree.n_bodies()), joint_twists(tree.n_joints()), composite(tree.n_bodies()), inertias(tree.n_bodies()) {}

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
    data.poses[j + 1] = {turned(frame.rotation, joint.axis, q[j]), frame.translation};
  }
}

namespace {

// body's metric m (body frame, about its origin) in the base frame, Ad^T m Ad
// with Ad = Ad(pose^-1) = [[R^T, -R^T skew(p)], [0, R^T]], by 3x3 blocks.
Matrix6 metric_in_base(const Matrix6& m, const Pose3& pose) {
  const Eigen::Matrix3d& r = pose.rotation;
  const Eigen::Matrix3d ps = skew(pose.translation);
  const Eigen::Matrix3d a = r * m.topLeftCorner<3, 3>() * r.transpose();
  const Eigen::Matrix3d b = r * m.topRightCorner<3, 3>() * r.transpose();
  const Eigen::Matrix3d c = r * m.bottomRightCorner<3, 3>() * r.transpose();
  Matrix6 w;
  const Eigen::Matrix3d upper = b - a * ps;
  w.topLeftCorner<3, 3>() = a;
  w.topRightCorner<3, 3>() = upper;
  w.bottomLeftCorner<3, 3>() = upper.transpose();
  w.bottomRightCorner<3, 3>() = c + ps * upper - b.transpose() * ps;
  return w;
}

// All mass (or drag) on a line, point masses in a row say, leaves the locked
// metric singular: there is no P, and a solve would return noise.
template <class Pivots>
void require_regular(bool factored, const Pivots& pivots) {
  if (!factored || !(pivots.minCoeff() > 1e-12 * pivots.cwiseAbs().maxCoeff()))
    throw std::invalid_argument("q: the locked metric (inertia or drag) of the robot is singular at this configuration");
}

void check_map_sizes(const SpatialTree& tree, const Eigen::Ref<Eigen::Matrix<double, 6, Eigen::Dynamic>>& p,
                     const MetricSweep<6>* record) {
  require_shape("p", p.rows(), p.cols(), 6, tree.n_joints());
  if (record) require_size("record", static_cast<Eigen::Index>(record->moved.size()), tree.n_joints());
}

}  // namespace

void metric_model_map(const SpatialTree& tree, const std::vector<Matrix6>& metrics,
                           const Eigen::Ref<const Eigen::VectorXd>& q, SpatialTreeData& data,
                           Eigen::Ref<Eigen::Matrix<double, 6, Eigen::Dynamic>> p, MetricSweep<6>* record) {
  const int n = tree.n_joints();
  check_map_sizes(tree, p, record);
  require_size("metrics", static_cast<Eigen::Index>(metrics.size()), tree.n_bodies());
  forward_kinematics(tree, q, data);
  // Each body's metric in the base frame, then the subtree sums from the
  // leaves up (a child's index is above its parent's).
  for (int i = 0; i < tree.n_bodies(); ++i) data.composite[i] = metric_in_base(metrics[i], data.poses[i]);
  for (int i = tree.n_bodies() - 1; i >= 1; --i) data.composite[tree.parent(i)] += data.composite[i];
  const Eigen::LDLT<Matrix6> total(data.composite[0]);
  require_regular(total.info() == Eigen::Success, total.vectorD());  // D all positive for a positive-definite metric
  for (int j = 0; j < n; ++j) p.col(j).noalias() = data.composite[j + 1] * data.joint_twists[j];
  if (record) {
    record->coupling = p;
    for (int j = 0; j < n; ++j) {
      record->moved[j] = data.composite[j + 1];
      record->twists.col(j) = data.joint_twists[j];
    }
    record->locked_inverse = total.solve(Matrix6::Identity());
  }
  total.solveInPlace(p);
  p = -p;
}

void zero_momentum_map(const SpatialTree& tree, const Eigen::Ref<const Eigen::VectorXd>& q, SpatialTreeData& data,
                       Eigen::Ref<Eigen::Matrix<double, 6, Eigen::Dynamic>> p, MetricSweep<6>* record) {
  const int n = tree.n_joints();
  check_map_sizes(tree, p, record);
  forward_kinematics(tree, q, data);
  for (int i = 0; i < tree.n_bodies(); ++i) data.inertias[i] = InertiaSum::placed(tree.body(i), data.poses[i]);
  for (int i = tree.n_bodies() - 1; i >= 1; --i) data.inertias[tree.parent(i)] += data.inertias[i];
  // M (x, y) = (a, b) about the centre of mass c: I_c y = b - c x a, x = a / m + c x y,
  // with I_c = I_o - m (|c|^2 1 - c c^T) the locked inertia about c.
  const InertiaSum& total = data.inertias[0];
  const Eigen::Vector3d c = total.moment / total.mass;
  Eigen::Matrix3d about_centre = total.rotational + total.moment * c.transpose();
  about_centre.diagonal().array() -= total.moment.dot(c);
  const Eigen::LLT<Eigen::Matrix3d> factored(about_centre);
  require_regular(factored.info() == Eigen::Success, factored.matrixLLT().diagonal().cwiseAbs2());
  const Eigen::Matrix3d rotational = about_centre.inverse();  // by cofactors: a product per column, not a solve
  auto solve = [&](const Twist3& rhs) {
    Twist3 out;
    out.tail<3>().noalias() = rotational * (rhs.tail<3>() - c.cross(rhs.head<3>()));
    out.head<3>() = rhs.head<3>() / total.mass + c.cross(Eigen::Vector3d(out.tail<3>()));
    return out;
  };
  for (int j = 0; j < n; ++j) {
    const Twist3 coupling = data.inertias[j + 1].momentum(data.joint_twists[j]);
    p.col(j) = -solve(coupling);
    if (!record) continue;
    record->coupling.col(j) = coupling;
    record->moved[j] = data.inertias[j + 1].matrix();
    record->twists.col(j) = data.joint_twists[j];
  }
  if (record)
    for (int i = 0; i < 6; ++i) record->locked_inverse.col(i) = solve(Twist3::Unit(i));
}

JointRelations joint_relations(const SpatialTree& tree) {
  return JointRelations(tree.n_joints(), [&](int k, int j) {
    int body = j + 1;
    while (body > k + 1) body = tree.parent(body);
    return body == k + 1;
  });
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
