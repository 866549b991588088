// Body motions of a spatial tree for the physics tests, from forward
// kinematics alone: no adjoints, no composite bodies.
#pragma once

#include <Eigen/Core>
#include <random>
#include <utility>
#include <vector>

#include "zpm/math/se3.hpp"
#include "zpm/spatial/spatial_tree.hpp"

namespace zpm::testing {

// Each body's pose g (base frame) and its rate g_dot when the joints move at
// q_dot and the base frame itself moves with body twist xi_b: central
// differences of the poses, h = 1e-6, errors near 1e-10.
inline std::vector<std::pair<Eigen::Matrix4d, Eigen::Matrix4d>> body_motions(const SpatialTree& tree,
                                                                              const Eigen::VectorXd& q,
                                                                              const Eigen::VectorXd& q_dot,
                                                                              const Twist3& xi_b) {
  const double h = 1e-6;
  SpatialTreeData at(tree), ahead(tree), behind(tree);
  forward_kinematics(tree, q, at);
  forward_kinematics(tree, q + h * q_dot, ahead);
  forward_kinematics(tree, q - h * q_dot, behind);
  std::vector<std::pair<Eigen::Matrix4d, Eigen::Matrix4d>> motions;
  for (int i = 0; i < tree.n_bodies(); ++i) {
    const Eigen::Matrix4d g = at.poses[i].matrix();
    motions.emplace_back(g, hat(xi_b) * g + (ahead.poses[i].matrix() - behind.poses[i].matrix()) / (2 * h));
  }
  return motions;
}

// A random tree of n joints: each joint on a random earlier body, random
// placements, unit axes and inertias (branching as often as not).
inline SpatialTree random_tree(std::mt19937& rng, int n) {
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> unit(0.2, 1.5);
  auto vector = [&] { return Eigen::Vector3d(normal(rng), normal(rng), normal(rng)); };
  auto body = [&] {
    BodyInertia b;
    b.mass = unit(rng);
    b.com = 0.2 * vector();
    const Eigen::Matrix3d a = Eigen::Matrix3d::Random();
    b.inertia = 0.05 * (a * a.transpose() + 0.1 * Eigen::Matrix3d::Identity());
    return b;
  };
  std::vector<RevoluteJoint> joints;
  std::vector<BodyInertia> bodies;
  for (int j = 0; j < n; ++j) {
    Twist3 xi;
    xi.head<3>() = 0.3 * vector();
    xi.tail<3>() = vector();
    joints.push_back({std::uniform_int_distribution<int>(0, j)(rng), exp(xi), vector().normalized()});
    bodies.push_back(body());
  }
  return SpatialTree(body(), joints, bodies);
}

inline Eigen::Vector3d vee3(const Eigen::Matrix3d& w) { return Eigen::Vector3d(w(2, 1), w(0, 2), w(1, 0)); }

}  // namespace zpm::testing
