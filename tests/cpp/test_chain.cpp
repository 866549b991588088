// Chain kinematics: geometry invariants and the hand Jacobian.
#include <gtest/gtest.h>

#include <Eigen/Dense>

#include "zpm/planar/chain.hpp"

using namespace zpm;

TEST(Chain, RejectsBadDescriptions) {
  EXPECT_THROW(Chain(1, 0, 1.0), std::invalid_argument);
  EXPECT_THROW(Chain(5, 5, 1.0), std::invalid_argument);
  EXPECT_THROW(Chain(5, 2, 0.0), std::invalid_argument);
}

TEST(Chain, JointsAreLinkEndsAndTheBaseIsTheOrigin) {
  const Chain chain(9, 3, 0.25);
  ChainData state(chain);
  Eigen::VectorXd theta = Eigen::VectorXd::LinSpaced(8, -1.4, 1.9);
  forward_kinematics(chain, theta, state);
  EXPECT_LT(state.link_poses.col(3).norm(), 1e-15);
  for (int j = 0; j < chain.n_joints(); ++j) {
    for (int link : {j, j + 1}) {
      const Eigen::Vector2d centre = state.link_poses.block<2, 1>(0, link);
      EXPECT_NEAR((state.joint_points.col(j) - centre).norm(), 0.125, 1e-14);
    }
    EXPECT_NEAR(state.link_poses(2, j + 1) - state.link_poses(2, j), theta[j], 1e-14);
  }
}

TEST(Chain, HandJacobianMatchesFiniteDifferences) {
  const Chain chain(8, 5, 0.3);
  ChainData state(chain);
  const Eigen::VectorXd theta = Eigen::VectorXd::LinSpaced(7, 0.9, -1.1);
  Eigen::Matrix<double, 4, Eigen::Dynamic> jacobian(4, 7), numeric(4, 7);
  forward_kinematics(chain, theta, state);
  hand_jacobian(chain, state, jacobian);
  const double h = 1e-6;
  for (int j = 0; j < 7; ++j) {
    Eigen::VectorXd plus = theta, minus = theta;
    plus[j] += h;
    minus[j] -= h;
    forward_kinematics(chain, plus, state);
    const Eigen::Matrix2d hp = hand_positions(chain, state);
    forward_kinematics(chain, minus, state);
    const Eigen::Matrix2d hm = hand_positions(chain, state);
    numeric.col(j) << (hp.col(0) - hm.col(0)) / (2 * h), (hp.col(1) - hm.col(1)) / (2 * h);
  }
  EXPECT_LT((jacobian - numeric).cwiseAbs().maxCoeff(), 1e-8);
}

TEST(Chain, CachedDirectionsMatchTheAngles) {
  const Chain chain(7, 2, 0.3);
  ChainData state(chain);
  forward_kinematics(chain, Eigen::VectorXd::LinSpaced(6, -2.0, 1.5), state);
  for (int i = 0; i < chain.n_links; ++i) {
    EXPECT_NEAR(state.directions(0, i), std::cos(state.link_poses(2, i)), 1e-15);
    EXPECT_NEAR(state.directions(1, i), std::sin(state.link_poses(2, i)), 1e-15);
  }
}
