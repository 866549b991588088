/// @file
/// Frames on a spatial tree's bodies at world positions, optionally at world
/// orientations: the TaskMap of a 3D HandGoal.
///
/// The world frame is the base's frame at the plan's start. A robot that
/// holds all six base components keeps its base there. A zero-momentum robot
/// that holds only its attitude keeps its centre of mass still instead, so
/// its base translates by the centre of mass's shift in the base frame,
/// c(q_start) - c(q): the frame's world position is p(q) - c(q) + c(q_start),
/// Vafa and Dubowsky's virtual manipulator.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <vector>

#include "zpm/manifold/task_map.hpp"
#include "zpm/math/se3.hpp"
#include "zpm/spatial/spatial_tree.hpp"

namespace zpm {

/// One frame's target: a frame fixed on body `body` (at `frame` in its body
/// frame) with its origin at `position` and, if given, its axes at `rotation`.
struct FrameTarget {
  int body = 0;
  Pose3 frame;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  std::optional<Eigen::Matrix3d> rotation;
  double tolerance = 1e-9;        ///< on the position error (m)
  double angle_tolerance = 1e-9;  ///< on the rotation error's angle (rad)
};

class FrameTask final : public TaskMap {
 public:
  /// Rows per target: the position error (3), then the rotation error as a
  /// rotation vector (3) if given. start_com: the base-frame centre of mass at
  /// the start shape for the virtual manipulator, or none for a base held in
  /// place. Throws std::invalid_argument for a null tree, no target, a body
  /// out of range, values that are not finite or a rotation that is not one.
  FrameTask(std::shared_ptr<const SpatialTree> tree, std::vector<FrameTarget> targets,
            std::optional<Eigen::Vector3d> start_com);

  const SpatialTree& tree() const { return *tree_; }

  std::unique_ptr<Scratch> make_scratch() const override;
  void evaluate(const Eigen::Ref<const Eigen::VectorXd>& q, Scratch& scratch, Eigen::Ref<Eigen::VectorXd> residual,
                Eigen::Ref<Eigen::MatrixXd> jacobian) const override;

 private:
  std::shared_ptr<const SpatialTree> tree_;
  std::vector<FrameTarget> targets_;
  std::optional<Eigen::Vector3d> start_com_;
  double total_mass_ = 0.0;
};

/// The tree's centre of mass in the base frame at q.
Eigen::Vector3d centre_of_mass(const SpatialTree& tree, const Eigen::Ref<const Eigen::VectorXd>& q);

}  // namespace zpm
