/// @file
/// Base reconstruction: the world pose of the base along a joint path, one
/// integrator for every model whose base moves on a Lie group (the planar
/// models on SE(2), the spatial ones on SE(3)).
///
/// A Model provides `Pose` (its group element), `Data` (kinematic workspace,
/// from model.make_data()), kTwistSize and perturbation_map(q, data, p) with
/// p kTwistSize x n_joints; the group (math/se2.hpp, math/se3.hpp) provides
/// magnus4_step and require_pose.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "zpm/math/checks.hpp"
#include "zpm/math/se2.hpp"
#include "zpm/math/se3.hpp"
#include "zpm/math/substeps.hpp"
#include "zpm/math/types.hpp"

namespace zpm {

/// Integrates g_dot = g hat(xi), xi = P(q) q_dot, along the piecewise-linear
/// joint path whose rows are configurations (k x n), from `base_pose`. Each
/// segment is cut into ceil(|delta q| / max_step) equal substeps (max_step in
/// rad, Euclidean norm in joint space), each a fourth-order Magnus step with
/// two Gauss points and the group's exact exponential, so the global error
/// falls as max_step^4. Returns the k poses, the first equal to base_pose. Throws
/// std::invalid_argument for a path of the wrong width or not finite, a
/// base_pose that is not a pose, or a path needing over kMaxSubsteps substeps.
template <class Model>
std::vector<typename Model::Pose> integrate_base(const Model& model, const Eigen::Ref<const RowMatrix>& path,
                                                 const typename Model::Pose& base_pose, double max_step) {
  const int n = model.n_joints();
  if (path.cols() != n) throw std::invalid_argument("path must have n_joints = " + std::to_string(n) + " columns");
  require_finite("path", path);
  require_pose("base_pose", base_pose);
  check_substep_total(path, max_step);
  using Twist = Eigen::Matrix<double, Model::kTwistSize, 1>;
  const double node = std::sqrt(3.0) / 6.0;  // Gauss-Legendre nodes at 1/2 -+ node
  typename Model::Data data = model.make_data();
  Eigen::Matrix<double, Model::kTwistSize, Eigen::Dynamic> p(Model::kTwistSize, n);
  Eigen::VectorXd from(n), step(n), q(n);
  auto twist = [&](double fraction) {  // the base twist per substep, at from + fraction * step
    q = from + fraction * step;
    model.perturbation_map(q, data, p);
    return Twist(p * step);
  };
  std::vector<typename Model::Pose> poses;
  poses.reserve(static_cast<std::size_t>(path.rows()));
  typename Model::Pose g = base_pose;
  for (Eigen::Index k = 0; k < path.rows(); ++k) {
    if (k > 0) {
      const Eigen::VectorXd delta = path.row(k).transpose() - path.row(k - 1).transpose();
      const long substeps = substep_count(delta.norm(), max_step);
      step = delta / static_cast<double>(substeps);
      for (long m = 0; m < substeps; ++m) {
        from = path.row(k - 1).transpose() + static_cast<double>(m) * step;
        g = magnus4_step(g, twist(0.5 - node), twist(0.5 + node), 1.0);
      }
    }
    poses.push_back(g);
  }
  return poses;
}

}  // namespace zpm
