// Validity of shapes in a planar scene, with the base held static at its pose
// (the paper's definition of a collision-free path).
//
// Links are capsules (segment of the link plus link_radius); obstacles are
// circles (x, y, r) in the world frame; links that are not adjacent must not
// touch; joints stay inside their limits. The narrow phase is FCL's. Circles
// are FCL spheres centred in the plane z = 0 rather than the cylinders
// DESIGN.md names: for a capsule lying in that plane both give the same
// distance (the closest points lie in the plane by symmetry), and FCL has a
// closed form for sphere-capsule where a cylinder would go through GJK.
#pragma once

#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision_request.h>
#include <fcl/narrowphase/collision_result.h>

#include <Eigen/Geometry>
#include <memory>
#include <vector>

#include "zpm/chain.hpp"
#include "zpm/se2.hpp"
#include "zpm/types.hpp"

namespace zpm {

class CollisionWorld {
 public:
  // obstacles: k x 3 rows (x, y, r) in the world frame, r >= 0;
  // joint_limits: n x 2 rows (lower, upper); base_pose: world pose of the base.
  CollisionWorld(const Chain& chain, const Eigen::Ref<const RowMatrix>& obstacles, double link_radius,
                 const Eigen::Ref<const RowMatrix>& joint_limits, const Pose2& base_pose);

  // Per-query scratch; one per thread. The world itself is immutable.
  class Query {
   public:
    explicit Query(const CollisionWorld& world);

   private:
    friend class CollisionWorld;
    ChainState state;
    std::vector<fcl::Transform3d> link_transforms;
    fcl::CollisionResultd result;
  };

  const Chain& chain() const { return chain_; }
  const RowMatrix& obstacles_in_base() const { return obstacles_; }  // (x, y, r) in the base frame
  const RowMatrix& joint_limits() const { return limits_; }
  double link_radius() const { return link_radius_; }

  bool within_limits(const Eigen::Ref<const Eigen::VectorXd>& theta) const;
  // Finite, inside the limits, no link touching an obstacle or a non-adjacent link.
  bool is_valid(const Eigen::Ref<const Eigen::VectorXd>& theta, Query& query) const;
  // Signed distance: the least gap between a link and an obstacle or between
  // two non-adjacent links, negative when they overlap (penetration depth from
  // FCL's EPA, approximate). Joint limits do not enter; +inf with nothing to
  // measure against.
  double clearance(const Eigen::Ref<const Eigen::VectorXd>& theta, Query& query) const;

 private:
  void place_links(const Eigen::Ref<const Eigen::VectorXd>& theta, Query& query) const;
  bool touches(const fcl::CollisionGeometryd& a, const fcl::Transform3d& ta, const fcl::CollisionGeometryd& b,
               const fcl::Transform3d& tb, Query& query) const;

  Chain chain_;
  RowMatrix obstacles_;
  RowMatrix limits_;
  double link_radius_;
  std::shared_ptr<fcl::Capsuled> link_shape_;
  std::vector<std::shared_ptr<fcl::Sphered>> obstacle_shapes_;
  std::vector<fcl::Transform3d> obstacle_transforms_;
};

}  // namespace zpm
