// Base reconstruction: the world pose of the base along a joint path.
//
// Sizes are checked: a theta, matrix or scratch state of the wrong size throws
// std::invalid_argument naming the argument (zpm/math/checks.hpp).
#pragma once

#include "zpm/math/se2.hpp"
#include "zpm/math/substeps.hpp"
#include "zpm/math/types.hpp"
#include "zpm/planar/perturbation_model.hpp"

namespace zpm {

// Integrates g_dot = g hat(xi), xi = P(theta) theta_dot, along the
// piecewise-linear joint path whose rows are shapes (k x n). Each segment is
// cut into ceil(|delta theta| / max_step) equal substeps (max_step in rad,
// Euclidean norm in joint space); each substep takes the fourth-order Magnus
// step with two Gauss points, exact SE(2) exponential, so the global error
// falls as max_step^4. Returns k x 3 world poses (x, y, psi) of the base, psi
// unwrapped, row 0 equal to start. Throws std::invalid_argument for a path
// needing over kMaxSubsteps substeps (check_substep_total).
RowMatrix integrate_base(const PerturbationModel& model, const Eigen::Ref<const RowMatrix>& path,
                         const Pose2& start, double max_step);

}  // namespace zpm
