// Collision world: simple scenes whose distances are known by hand.
#include <gtest/gtest.h>

#include <cmath>

#include "zpm/planar/collision_world.hpp"

using namespace zpm;

namespace {

RowMatrix limits(int n, double bound) {
  RowMatrix l(n, 2);
  l.col(0).setConstant(-bound);
  l.col(1).setConstant(bound);
  return l;
}

}  // namespace

TEST(CollisionWorld, DistanceToACircleAboveTheStraightChain) {
  // Four links of length 0.25 along x from -0.625 to 0.375 (base link 2 at the
  // origin); a circle of radius 0.1 at (0.1, 0.3) is 0.3 - 0.1 - 0.02 away.
  const Chain chain(4, 2, 0.25);
  RowMatrix obstacles(1, 3);
  obstacles << 0.1, 0.3, 0.1;
  const CollisionWorld world(chain, obstacles, 0.02, limits(3, 2.0), Pose2::Zero());
  CollisionWorld::Scratch query(world);
  EXPECT_NEAR(world.clearance(Eigen::VectorXd::Zero(3), query), 0.18, 1e-12);
  EXPECT_TRUE(world.is_valid(Eigen::VectorXd::Zero(3), query));

  // Beyond the right end (0.375, 0): distance from the end point, 0.25 - 0.12
  // (below the 0.25 - 0.04 between links 0 and 2).
  obstacles << 0.575, 0.15, 0.1;
  const CollisionWorld end_world(chain, obstacles, 0.02, limits(3, 2.0), Pose2::Zero());
  CollisionWorld::Scratch end_query(end_world);
  EXPECT_NEAR(end_world.clearance(Eigen::VectorXd::Zero(3), end_query), 0.25 - 0.12, 1e-12);

  // A circle through the chain: invalid, negative clearance.
  obstacles << -0.3, 0.05, 0.1;
  const CollisionWorld hit(chain, obstacles, 0.02, limits(3, 2.0), Pose2::Zero());
  CollisionWorld::Scratch hit_query(hit);
  EXPECT_FALSE(hit.is_valid(Eigen::VectorXd::Zero(3), hit_query));
  EXPECT_NEAR(hit.clearance(Eigen::VectorXd::Zero(3), hit_query), 0.05 - 0.12, 1e-6);
}

TEST(CollisionWorld, JointLimitsAndSelfCollision) {
  const Chain chain(5, 0, 0.2);
  const CollisionWorld world(chain, RowMatrix(0, 3), 0.05, limits(4, 3.0), Pose2::Zero());
  CollisionWorld::Scratch query(world);
  Eigen::VectorXd theta = Eigen::VectorXd::Zero(4);
  EXPECT_TRUE(world.is_valid(theta, query));
  theta << 0.0, 3.0, 0.0, 0.0;  // links 2-3 fold back over links 0-1, 0.028 apart
  EXPECT_FALSE(world.is_valid(theta, query));
  theta << 0.0, 3.1, 0.0, 0.0;  // past the limit
  EXPECT_FALSE(world.within_limits(theta));
}
