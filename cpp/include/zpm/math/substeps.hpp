/// @file
/// Substeps of the fourth-order base integrators (planar and spatial) along a
/// piecewise-linear joint path: each segment cut into equal pieces of at most
/// max_step rad.
#pragma once

#include "zpm/math/types.hpp"

namespace zpm {

/// A path needing more substeps than this would integrate for hours: refused.
inline constexpr double kMaxSubsteps = 1e8;

/// Equal substeps of at most max_step (> 0) for a segment of the given
/// joint-space length: at least one; throws std::invalid_argument past kMaxSubsteps.
long substep_count(double length, double max_step);

/// Throws std::invalid_argument naming path unless max_step is positive and the
/// whole path needs at most kMaxSubsteps substeps.
void check_substep_total(const Eigen::Ref<const RowMatrix>& path, double max_step);

}  // namespace zpm
