/// @file
/// Shared matrix types: paths and pose lists are row-major so that each row is
/// one sample, as numpy hands them over.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <vector>

namespace zpm {

using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// Validity of the straight joint motion between two shapes (collisions and
/// joint limits), as steering, connections and smoothing consult it.
using MotionCheck = std::function<bool(const Eigen::VectorXd& from, const Eigen::VectorXd& to)>;

/// The states as the rows of one matrix (states.size() x their length).
inline RowMatrix stack_rows(const std::vector<Eigen::VectorXd>& states) {
  RowMatrix rows(static_cast<Eigen::Index>(states.size()), states.empty() ? 0 : states.front().size());
  for (std::size_t k = 0; k < states.size(); ++k) rows.row(static_cast<Eigen::Index>(k)) = states[k].transpose();
  return rows;
}

}  // namespace zpm
