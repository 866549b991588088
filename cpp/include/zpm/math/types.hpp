/// @file
/// Shared matrix types: paths and pose lists are row-major so that each row is
/// one sample, as numpy hands them over.
#pragma once

#include <Eigen/Core>
#include <functional>

namespace zpm {

using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// Validity of the straight joint motion between two shapes (collisions and
/// joint limits), as steering, connections and smoothing consult it.
using MotionCheck = std::function<bool(const Eigen::VectorXd& from, const Eigen::VectorXd& to)>;

}  // namespace zpm
