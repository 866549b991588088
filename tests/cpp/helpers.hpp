// Small helpers shared by the C++ tests.
#pragma once

#include <Eigen/Core>
#include <cmath>

#include "zpm/planar/perturbation_model.hpp"
#include "zpm/planar/scenario.hpp"
#include "zpm/planning/planning.hpp"

namespace zpm::testing {

inline Eigen::Matrix3Xd evaluate(const PerturbationModel& model, const Eigen::VectorXd& theta) {
  ChainData state(model.chain());
  Eigen::Matrix3Xd p(3, model.chain().n_joints());
  model.perturbation_map(theta, state, p);
  return p;
}

// The rows of P(theta) that count as perturbation.
inline Eigen::MatrixXd selected_rows(const PerturbationModel& model, const Eigen::VectorXd& theta) {
  Eigen::MatrixXd rows(model.n_selected(), model.chain().n_joints());
  model.select_rows(evaluate(model, theta), rows);
  return rows;
}

// The mean of the selected rows at the two Gauss points of the step d from
// current: the rows a zero-perturbation step d must be in the null space of.
inline Eigen::MatrixXd mean_rows(const PerturbationModel& model, const Eigen::VectorXd& current,
                                 const Eigen::VectorXd& d) {
  const double offset = std::sqrt(3.0) / 6.0;
  return 0.5 * (selected_rows(model, current + (0.5 - offset) * d) +
                selected_rows(model, current + (0.5 + offset) * d));
}

// A planning request for scene: its model, world, goal and starts.
inline PlanRequest scene_request(const Scenario& scene) {
  PlanRequest request;
  request.model = scene.model;
  request.world = scene.world;
  request.goal = scene.goal;
  request.starts = scene.starts;
  return request;
}

}  // namespace zpm::testing
