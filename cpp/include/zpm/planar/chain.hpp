/// @file
/// Planar serial chain kinematics in the base frame.
///
/// Conventions (README, "Conventions"): links 0..n_links-1 left to right, joint j joins
/// link j and link j+1, theta[j] = angle(link j+1) - angle(link j). The base
/// frame sits at the centre of link base_link with its x-axis towards link
/// base_link + 1. Lengths are in the caller's unit (body lengths by default).
///
/// Sizes are checked: a theta, matrix or scratch state of the wrong size throws
/// std::invalid_argument naming the argument (zpm/math/checks.hpp).
#pragma once

#include <Eigen/Core>

namespace zpm {

/// The constant description of a chain.
struct Chain {
  Chain(int n_links, int base_link, double link_length);

  int n_links;
  int base_link;
  double link_length;

  int n_joints() const { return n_links - 1; }
  /// +1 if joint j lies right of the base (its distal side is links j+1..),
  /// -1 if left (distal side links ..j); raising theta[j] turns the distal side
  /// by that sign about the joint.
  int joint_sign(int j) const { return j >= base_link ? 1 : -1; }
  /// Whether link i is on the distal side of joint j.
  bool moves_with(int j, int i) const { return j >= base_link ? i > j : i <= j; }
};

/// Per-query results of forward kinematics; sized once for a chain.
struct ChainData {
  explicit ChainData(const Chain& chain);
  Eigen::Matrix3Xd link_poses;    ///< column i: (x, y, angle) of link i's centre
  Eigen::Matrix2Xd directions;    ///< column i: (cos, sin) of link i's angle
  Eigen::Matrix2Xd joint_points;  ///< column j: position of joint j
};

/// Fills state with the link poses and joint positions for theta (n_joints).
void forward_kinematics(const Chain& chain, const Eigen::Ref<const Eigen::VectorXd>& theta,
                        ChainData& state);

/// Hands from a state filled by forward_kinematics: column 0 the free end of
/// link 0 (left hand), column 1 that of the last link (right hand).
Eigen::Matrix2d hand_positions(const Chain& chain, const ChainData& state);

/// d(hand position)/d(theta) in the base frame with the base held fixed:
/// rows 0-1 the left hand, rows 2-3 the right hand.
void hand_jacobian(const Chain& chain, const ChainData& state,
                   Eigen::Ref<Eigen::Matrix<double, 4, Eigen::Dynamic>> jacobian);

}  // namespace zpm
