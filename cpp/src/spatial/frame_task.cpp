#include "zpm/spatial/frame_task.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <stdexcept>
#include <string>

#include "zpm/math/checks.hpp"

namespace zpm {

namespace {

std::vector<TaskRows> frame_rows(const std::vector<FrameTarget>& targets) {
  std::vector<TaskRows> rows;
  int next = 0;
  for (const FrameTarget& target : targets) {
    rows.push_back({next, 3, target.tolerance});
    next += 3;
    if (target.rotation) {
      rows.push_back({next, 3, target.angle_tolerance});
      next += 3;
    }
  }
  return rows;
}

int joints_of(const std::shared_ptr<const SpatialTree>& tree) {
  if (!tree) throw std::invalid_argument("tree must not be null");
  return tree->n_joints();
}

// J_r(phi)^-1 = I + [phi]/2 + (1/t^2 - (1 + cos t) / (2 t sin t)) [phi]^2, t = |phi| (its series below 1e-4).
Eigen::Matrix3d right_jacobian_inverse(const Eigen::Vector3d& phi) {
  const double t = phi.norm();
  const Eigen::Matrix3d w = skew(phi);
  const double c = t < 1e-4 ? 1.0 / 12.0 + t * t / 720.0 : 1.0 / (t * t) - (1.0 + std::cos(t)) / (2.0 * t * std::sin(t));
  return Eigen::Matrix3d::Identity() + 0.5 * w + c * w * w;
}

struct FrameScratch final : TaskMap::Scratch {
  explicit FrameScratch(const SpatialTree& tree)
      : data(tree), centres(3, tree.n_bodies()), subtree_mass(tree.n_joints()), subtree_moment(3, tree.n_joints()) {}
  SpatialTreeData data;
  Eigen::Matrix3Xd centres;         ///< each body's centre of mass, base frame
  Eigen::VectorXd subtree_mass;     ///< mass that joint j carries
  Eigen::Matrix3Xd subtree_moment;  ///< sum of mass times centre over what joint j carries
};

}  // namespace

Eigen::Vector3d centre_of_mass(const SpatialTree& tree, const Eigen::Ref<const Eigen::VectorXd>& q) {
  SpatialTreeData data(tree);
  forward_kinematics(tree, q, data);
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();
  double mass = 0.0;
  for (int i = 0; i < tree.n_bodies(); ++i) {
    const BodyInertia& body = tree.body(i);
    moment += body.mass * (data.poses[i].rotation * body.com + data.poses[i].translation);
    mass += body.mass;
  }
  return moment / mass;
}

FrameTask::FrameTask(std::shared_ptr<const SpatialTree> tree, std::vector<FrameTarget> targets,
                     std::optional<Eigen::Vector3d> start_com)
    : TaskMap(joints_of(tree), frame_rows(targets)),
      tree_(std::move(tree)),
      targets_(std::move(targets)),
      start_com_(std::move(start_com)) {
  for (const FrameTarget& target : targets_) {
    if (target.body < 0 || target.body >= tree_->n_bodies())
      throw std::invalid_argument("body must be in [0, " + std::to_string(tree_->n_bodies() - 1) + "]");
    require_pose("frame", target.frame);
    if (!target.position.allFinite()) throw std::invalid_argument("position must be finite");
    if (target.rotation) require_pose("rotation", Pose3{*target.rotation, Eigen::Vector3d::Zero()});
  }
  if (start_com_ && !start_com_->allFinite()) throw std::invalid_argument("start_com must be finite");
  for (int i = 0; i < tree_->n_bodies(); ++i) total_mass_ += tree_->body(i).mass;
}

std::unique_ptr<TaskMap::Scratch> FrameTask::make_scratch() const { return std::make_unique<FrameScratch>(*tree_); }

void FrameTask::evaluate(const Eigen::Ref<const Eigen::VectorXd>& q, Scratch& scratch,
                         Eigen::Ref<Eigen::VectorXd> residual, Eigen::Ref<Eigen::MatrixXd> jacobian) const {
  auto& work = static_cast<FrameScratch&>(scratch);
  const SpatialTree& tree = *tree_;
  forward_kinematics(tree, q, work.data);
  const auto& poses = work.data.poses;
  const auto& twists = work.data.joint_twists;
  // The base's shift, c(q_start) - c(q), and its Jacobian -dc/dq: joint j moves
  // what it carries, sum m_i (v_j + w_j x c_i) over its subtree, out of M.
  Eigen::Vector3d shift = Eigen::Vector3d::Zero();
  if (start_com_) {
    work.subtree_mass.setZero();
    work.subtree_moment.setZero();
    Eigen::Vector3d moment = Eigen::Vector3d::Zero();
    for (int i = 0; i < tree.n_bodies(); ++i) {
      const BodyInertia& body = tree.body(i);
      work.centres.col(i) = poses[i].rotation * body.com + poses[i].translation;
      moment += body.mass * work.centres.col(i);
      for (int b = i; b > 0; b = tree.parent(b)) {
        work.subtree_mass(b - 1) += body.mass;
        work.subtree_moment.col(b - 1) += body.mass * work.centres.col(i);
      }
    }
    shift = *start_com_ - moment / total_mass_;
  }
  int row = 0;
  for (const FrameTarget& target : targets_) {
    const Pose3 frame = compose(poses[target.body], target.frame);
    residual.segment<3>(row) = target.position - (frame.translation + shift);
    auto position_rows = jacobian.middleRows<3>(row);
    position_rows.setZero();
    for (int b = target.body; b > 0; b = tree.parent(b)) {
      const int j = b - 1;
      position_rows.col(j) = twists[j].head<3>() + twists[j].tail<3>().cross(frame.translation);
    }
    if (start_com_)
      for (int j = 0; j < tree.n_joints(); ++j)
        position_rows.col(j) -= (work.subtree_mass(j) * twists[j].head<3>() +
                                 twists[j].tail<3>().cross(work.subtree_moment.col(j))) / total_mass_;
    row += 3;
    if (!target.rotation) continue;
    // The world-frame rotation vector phi = log(R_target R^T). Joint j turns R by w_j, which turns the
    // error by exp(-w_j dq) on its right, so d phi = -J_r^-1(phi) w_j dq (J_r: SO(3)'s right Jacobian).
    const Eigen::Vector3d phi =
        log(Pose3{*target.rotation * frame.rotation.transpose(), Eigen::Vector3d::Zero()}).tail<3>();
    residual.segment<3>(row) = phi;
    const Eigen::Matrix3d inverse_jacobian = right_jacobian_inverse(phi);
    auto rotation_rows = jacobian.middleRows<3>(row);
    rotation_rows.setZero();
    for (int b = target.body; b > 0; b = tree.parent(b))
      rotation_rows.col(b - 1) = inverse_jacobian * twists[b - 1].tail<3>();
    row += 3;
  }
}

}  // namespace zpm
