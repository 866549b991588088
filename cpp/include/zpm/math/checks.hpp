/// @file
/// Argument checks of the core's entry points. Each throws
/// std::invalid_argument naming the argument, the one exception type of the
/// core (the OMPL planner layer throws ompl::Exception); pybind11 turns it into
/// Python's ValueError. They cost a comparison or two, nothing in a hot loop.
#pragma once

#include <Eigen/Core>
#include <stdexcept>
#include <string>

namespace zpm {

inline void require_size(const char* name, Eigen::Index size, Eigen::Index expected) {
  if (size != expected)
    throw std::invalid_argument(std::string(name) + " must have " + std::to_string(expected) + " entries, got " +
                                std::to_string(size));
}

inline void require_shape(const char* name, Eigen::Index rows, Eigen::Index cols, Eigen::Index expected_rows,
                          Eigen::Index expected_cols) {
  if (rows != expected_rows || cols != expected_cols)
    throw std::invalid_argument(std::string(name) + " must be " + std::to_string(expected_rows) + " x " +
                                std::to_string(expected_cols) + ", got " + std::to_string(rows) + " x " +
                                std::to_string(cols));
}

template <typename Derived>
void require_finite(const char* name, const Eigen::DenseBase<Derived>& value) {
  if (!value.allFinite()) throw std::invalid_argument(std::string(name) + " must be finite (no NaN or inf)");
}

}  // namespace zpm
