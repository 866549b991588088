/// @file
/// Hands of a planar chain at world points, optionally at world angles: the
/// TaskMap of a planar HandGoal. The base is held at its world pose (a plan
/// on the ZPM of a chain that holds all three base components keeps it
/// there), so a hand's world position is base_pose * hand(q).
#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "zpm/manifold/task_map.hpp"
#include "zpm/math/se2.hpp"
#include "zpm/planar/chain.hpp"

namespace zpm {

/// One hand's target: hand 0 the free end of link 0, hand 1 that of the last
/// link; angle, if given, the world angle of that link's x axis.
struct HandTarget {
  int hand = 1;
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  std::optional<double> angle;
  double tolerance = 1e-9;        ///< on the position error (the chain's length unit)
  double angle_tolerance = 1e-9;  ///< on the angle error (rad)
};

class HandTask final : public TaskMap {
 public:
  /// Rows per target: the position error (2), then the angle error (1) if
  /// given. Throws std::invalid_argument for no target, a hand other than 0
  /// or 1, or values that are not finite.
  HandTask(const Chain& chain, const Pose2& base_pose, std::vector<HandTarget> targets);

  const Chain& chain() const { return chain_; }
  const Pose2& base_pose() const { return base_pose_; }
  const std::vector<HandTarget>& targets() const { return targets_; }

  std::unique_ptr<Scratch> make_scratch() const override;
  void evaluate(const Eigen::Ref<const Eigen::VectorXd>& q, Scratch& scratch, Eigen::Ref<Eigen::VectorXd> residual,
                Eigen::Ref<Eigen::MatrixXd> jacobian) const override;

 private:
  Chain chain_;
  Pose2 base_pose_;
  std::vector<HandTarget> targets_;
};

}  // namespace zpm
