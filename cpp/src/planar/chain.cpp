#include "zpm/planar/chain.hpp"
#include "zpm/math/checks.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace zpm {

Chain::Chain(int n_links_, int base_link_, double link_length_)
    : n_links(n_links_), base_link(base_link_), link_length(link_length_) {
  if (n_links < 2) throw std::invalid_argument("n_links must be at least 2, got " + std::to_string(n_links));
  if (base_link < 0 || base_link >= n_links)
    throw std::invalid_argument("base_link must be in [0, n_links), got " + std::to_string(base_link));
  if (!(link_length > 0.0) || !std::isfinite(link_length))
    throw std::invalid_argument("link_length must be positive and finite");
}

ChainData::ChainData(const Chain& chain)
    : link_poses(3, chain.n_links), directions(2, chain.n_links), joint_points(2, chain.n_joints()) {}

void forward_kinematics(const Chain& chain, const Eigen::Ref<const Eigen::VectorXd>& theta,
                        ChainData& state) {
  require_size("theta", theta.size(), chain.n_joints());
  require_size("state.link_poses", state.link_poses.cols(), chain.n_links);
  const int b = chain.base_link;
  const double half = 0.5 * chain.link_length;
  auto& poses = state.link_poses;
  auto& dirs = state.directions;
  auto& joints = state.joint_points;
  poses.col(b).setZero();
  dirs.col(b) << 1.0, 0.0;
  // Rightwards: joint i-1 is the right end of link i-1, the left end of link i.
  for (int i = b + 1; i < chain.n_links; ++i) {
    const double angle = poses(2, i - 1) + theta[i - 1];
    dirs.col(i) << std::cos(angle), std::sin(angle);
    joints.col(i - 1) = poses.block<2, 1>(0, i - 1) + half * dirs.col(i - 1);
    poses.block<2, 1>(0, i) = joints.col(i - 1) + half * dirs.col(i);
    poses(2, i) = angle;
  }
  // Leftwards: joint i is the left end of link i+1, the right end of link i.
  for (int i = b - 1; i >= 0; --i) {
    const double angle = poses(2, i + 1) - theta[i];
    dirs.col(i) << std::cos(angle), std::sin(angle);
    joints.col(i) = poses.block<2, 1>(0, i + 1) - half * dirs.col(i + 1);
    poses.block<2, 1>(0, i) = joints.col(i) - half * dirs.col(i);
    poses(2, i) = angle;
  }
}

Eigen::Matrix2d hand_positions(const Chain& chain, const ChainData& state) {
  require_size("state.link_poses", state.link_poses.cols(), chain.n_links);
  const double half = 0.5 * chain.link_length;
  const auto& p = state.link_poses;
  const auto& d = state.directions;
  const int last = chain.n_links - 1;
  Eigen::Matrix2d hands;
  hands.col(0) = p.block<2, 1>(0, 0) - half * d.col(0);
  hands.col(1) = p.block<2, 1>(0, last) + half * d.col(last);
  return hands;
}

void hand_jacobian(const Chain& chain, const ChainData& state,
                   Eigen::Ref<Eigen::Matrix<double, 4, Eigen::Dynamic>> jacobian) {
  require_size("jacobian columns", jacobian.cols(), chain.n_joints());
  const Eigen::Matrix2d hands = hand_positions(chain, state);
  jacobian.setZero();
  for (int j = 0; j < chain.n_joints(); ++j) {
    // A joint turns only the hand on its distal side: d h = s * z x (h - q).
    const int hand = j >= chain.base_link ? 1 : 0;
    const double s = chain.joint_sign(j);
    const Eigen::Vector2d r = hands.col(hand) - state.joint_points.col(j);
    jacobian(2 * hand, j) = -s * r.y();
    jacobian(2 * hand + 1, j) = s * r.x();
  }
}

}  // namespace zpm
