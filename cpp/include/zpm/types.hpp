// Shared matrix types: paths and pose lists are row-major so that each row is
// one sample, as numpy hands them over.
#pragma once

#include <Eigen/Core>

namespace zpm {

using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

}  // namespace zpm
