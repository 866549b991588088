/// @file
/// Validity of shapes of a 3D floating-base robot among obstacles, with the
/// base held static at its pose: the 3D sibling of CollisionWorld.
///
/// The robot's collision shapes ride on the bodies of its SpatialTree;
/// obstacles are shapes in the world frame; shapes on the same body or on a
/// parent and its child never count as touching (adjacent links overlap at
/// their joints in most URDFs); joints stay inside their limits. The narrow
/// phase is FCL's (its own GJK, distances to 1e-6 m), meshes as their convex
/// hulls.
#pragma once

#include <fcl/geometry/collision_geometry.h>
#include <fcl/narrowphase/collision_result.h>

#include <Eigen/Core>
#include <memory>
#include <utility>
#include <vector>

#include "zpm/manifold/shape_validity.hpp"
#include "zpm/math/types.hpp"
#include "zpm/spatial/collision_shape.hpp"
#include "zpm/spatial/spatial_tree.hpp"

namespace zpm {

class SpatialCollisionWorld final : public ShapeValidity {
 public:
  /// robot: shapes on bodies of tree (body in 0 .. n_bodies - 1); obstacles:
  /// shapes in the world frame; joint_limits: n x 2 (lower, upper);
  /// base_pose: the base's world pose. Throws std::invalid_argument naming the
  /// argument that is out of range.
  SpatialCollisionWorld(std::shared_ptr<const SpatialTree> tree, std::vector<CollisionShape> robot,
                        std::vector<CollisionShape> obstacles, const Eigen::Ref<const RowMatrix>& joint_limits,
                        const Pose3& base_pose);

  class Scratch final : public ShapeValidity::Scratch {
   public:
    explicit Scratch(const SpatialCollisionWorld& world);

   private:
    friend class SpatialCollisionWorld;
    SpatialTreeData data;
    std::vector<fcl::Transform3d> transforms;  ///< robot shapes, base frame
    std::vector<Eigen::Vector3d> centres;      ///< of their bounding spheres, base frame
    Eigen::VectorXd turned;                    ///< |delta theta| of the motion being certified
    fcl::CollisionResultd result;
  };

  int n_joints() const override { return tree_->n_joints(); }
  const RowMatrix& joint_limits() const override { return limits_; }
  std::unique_ptr<ShapeValidity::Scratch> make_scratch() const override { return std::make_unique<Scratch>(*this); }
  const SpatialTree& tree() const { return *tree_; }
  const std::vector<CollisionShape>& robot_shapes() const { return robot_; }
  const std::vector<CollisionShape>& obstacles() const { return obstacles_; }
  const Pose3& base_pose() const { return base_pose_; }
  /// Pairs of robot shapes that are checked (not on one body, nor on a parent and its child).
  const std::vector<std::pair<int, int>>& self_pairs() const { return self_pairs_; }

  /// Inside the limits, and no robot shape touching an obstacle or a robot
  /// shape it may not touch. is_valid, clearance and is_motion_valid throw
  /// std::invalid_argument naming theta (a or b) unless it is a finite vector
  /// of n_joints values.
  bool is_valid(const Eigen::Ref<const Eigen::VectorXd>& theta, ShapeValidity::Scratch& query) const override;
  /// The least gap between two shapes that may not touch, 0 when some touch
  /// (FCL measures no penetration depth for meshes); +inf with no such pair.
  double clearance(const Eigen::Ref<const Eigen::VectorXd>& theta, ShapeValidity::Scratch& query) const override;
  bool is_convex() const override { return false; }
  /// Valid throughout: along a straight joint motion, a point of a shape moves
  /// relative to another shape by at most sum_j |delta theta_j| r_j over the
  /// joints between them, r_j bounding its distance from joint j's axis (the
  /// joint offsets down to its body plus its bounding sphere). A pair whose gap
  /// exceeds that bound is certified; otherwise the motion is bisected. A gap
  /// below kContactTolerance counts as contact, as does a motion still
  /// uncertified after kMaxBisections levels.
  static constexpr double kContactTolerance = 1e-9;
  static constexpr int kMaxBisections = 30;
  bool is_motion_valid(const Eigen::Ref<const Eigen::VectorXd>& a, const Eigen::Ref<const Eigen::VectorXd>& b,
                       ShapeValidity::Scratch& query, double* last_valid = nullptr) const override;

 private:
  /// A pair to check: robot shape first, then a robot shape or an obstacle;
  /// levers (joint, r_j) of the joints whose motion moves one relative to the other.
  struct Pair {
    int first, second;
    bool obstacle;
    std::vector<std::pair<int, double>> levers;
  };

  void place(const Eigen::Ref<const Eigen::VectorXd>& theta, Scratch& query) const;
  double centre_gap(const Pair& pair, const Scratch& query) const;  ///< bounding spheres
  double distance(const Pair& pair, Scratch& query) const;           ///< narrow phase, unsigned (< 0: overlap)
  bool touches(const Pair& pair, Scratch& query) const;
  int certify(const Eigen::VectorXd& a, const Eigen::VectorXd& b, Scratch& query) const;

  std::shared_ptr<const SpatialTree> tree_;
  std::vector<CollisionShape> robot_, obstacles_;
  RowMatrix limits_;
  Pose3 base_pose_;
  std::vector<std::shared_ptr<fcl::CollisionGeometryd>> robot_geometry_, obstacle_geometry_;
  std::vector<Eigen::Vector3d> robot_centres_;  ///< bounding-sphere centres in the body frame
  std::vector<double> robot_radii_, obstacle_radii_;
  std::vector<Eigen::Vector3d> obstacle_centres_;         ///< base frame
  std::vector<fcl::Transform3d> obstacle_transforms_;     ///< base frame
  std::vector<std::pair<int, int>> self_pairs_;
  std::vector<Pair> pairs_;
};

}  // namespace zpm
