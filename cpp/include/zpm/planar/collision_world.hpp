/// @file
/// Validity of shapes in a planar scene, with the base held static at its pose
/// (the paper's definition of a collision-free path).
///
/// Links are capsules (segment of the link plus link_radius); obstacles are
/// circles (x, y, r) in the world frame; links that are not adjacent must not
/// touch; joints stay inside their limits. The narrow phase is FCL's. Circles
/// are FCL spheres centred in the plane z = 0 rather than cylinders: for a
/// capsule lying in that plane both give the same
/// distance (the closest points lie in the plane by symmetry), and FCL has a
/// closed form for sphere-capsule where a cylinder would go through GJK.
#pragma once

#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision_request.h>
#include <fcl/narrowphase/collision_result.h>

#include <Eigen/Geometry>
#include <memory>
#include <utility>
#include <vector>

#include "zpm/manifold/shape_validity.hpp"
#include "zpm/math/se2.hpp"
#include "zpm/math/types.hpp"
#include "zpm/planar/chain.hpp"

namespace zpm {

class CollisionWorld final : public ShapeValidity {
 public:
  /// obstacles: k x 3 rows (x, y, r) in the world frame, r >= 0;
  /// joint_limits: n x 2 rows (lower, upper); base_pose: world pose of the base.
  CollisionWorld(const Chain& chain, const Eigen::Ref<const RowMatrix>& obstacles, double link_radius,
                 const Eigen::Ref<const RowMatrix>& joint_limits, const Pose2& base_pose);

  /// Per-query scratch; one per thread. The world itself is immutable.
  class Scratch final : public ShapeValidity::Scratch {
   public:
    explicit Scratch(const CollisionWorld& world);

   private:
    friend class CollisionWorld;
    ChainData state;
    Eigen::VectorXd shape;
    Eigen::VectorXd turned;  ///< prefix sums of |delta theta| of the motion being certified
    std::vector<fcl::Transform3d> link_transforms;
    fcl::CollisionResultd result;
  };

  const Chain& chain() const { return chain_; }
  int n_joints() const override { return chain_.n_joints(); }
  std::unique_ptr<ShapeValidity::Scratch> make_scratch() const override { return std::make_unique<Scratch>(*this); }
  const RowMatrix& obstacles() const { return obstacles_in_world_; }  // (x, y, r) in the world frame, as given
  const RowMatrix& obstacles_in_base() const { return obstacles_; }  // (x, y, r) in the base frame
  const Pose2& base_pose() const { return base_pose_; }
  const RowMatrix& joint_limits() const override { return limits_; }
  double link_radius() const { return link_radius_; }

  bool within_limits(const Eigen::Ref<const Eigen::VectorXd>& theta) const;
  /// Inside the limits, no link touching an obstacle or a non-adjacent link.
  /// is_valid, clearance and is_motion_valid throw std::invalid_argument naming
  /// theta (a or b) if it is not a finite vector of n_joints values.
  /// query: a CollisionWorld::Scratch of this world.
  bool is_valid(const Eigen::Ref<const Eigen::VectorXd>& theta, ShapeValidity::Scratch& query) const override;
  /// Signed distance: the least gap between a link and an obstacle or between
  /// two non-adjacent links, negative when they overlap (penetration depth, exact
  /// unless two link axes cross, where it is -2 link_radius). Joint limits do
  /// not enter; +inf with nothing to measure against.
  double clearance(const Eigen::Ref<const Eigen::VectorXd>& theta, ShapeValidity::Scratch& query) const override;
  bool is_convex() const override { return false; }

  /// Whether the straight joint motion a -> b is valid throughout, not only at
  /// samples. Along the motion the gap between two links changes only through
  /// the joints between them, each moving one link relative to the other by at
  /// most |delta theta_j| times the chain length between them; a link's gap to
  /// an obstacle, through the joints between it and the base. A pair whose gap
  /// at a exceeds its bound is certified for the whole motion (the bounding
  /// circles of most pairs certify it without a narrow-phase query); otherwise
  /// the motion is bisected. A gap below kContactTolerance counts as contact,
  /// as does a motion still uncertified after kMaxBisections levels.
  /// If last_valid is given, it receives the fraction certified from a.
  static constexpr double kContactTolerance = 1e-9;
  static constexpr int kMaxBisections = 30;
  bool is_motion_valid(const Eigen::Ref<const Eigen::VectorXd>& a, const Eigen::Ref<const Eigen::VectorXd>& b,
                       ShapeValidity::Scratch& query, double* last_valid = nullptr) const override;

 private:
  void place_links(const Eigen::Ref<const Eigen::VectorXd>& theta, Scratch& query) const;
  /// Certifies a -> b (see is_motion_valid); 1 certified, 0 contact, -1 split needed.
  int certify(const Eigen::VectorXd& a, const Eigen::VectorXd& b, Scratch& query) const;
  std::pair<Eigen::Vector2d, Eigen::Vector2d> link_axis(int i, const Scratch& query) const;  ///< ends, base frame
  double pair_distance(int i, int k, Scratch& query) const;      ///< link i, link k (narrow phase)
  double obstacle_distance(int i, Eigen::Index k, Scratch& query) const;
  bool touches(const fcl::CollisionGeometryd& a, const fcl::Transform3d& ta, const fcl::CollisionGeometryd& b,
               const fcl::Transform3d& tb, Scratch& query) const;

  Chain chain_;
  RowMatrix obstacles_in_world_;
  RowMatrix obstacles_;  ///< in the base frame
  Pose2 base_pose_;
  RowMatrix limits_;
  double link_radius_;
  std::shared_ptr<fcl::Capsuled> link_shape_;
  std::vector<std::shared_ptr<fcl::Sphered>> obstacle_shapes_;
  std::vector<fcl::Transform3d> obstacle_transforms_;
};

}  // namespace zpm
