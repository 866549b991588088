/// @file
/// Planner and steering parameters: their ranges, declared once and checked
/// where they are set.
///
/// OMPL declares a parameter's range as a suggestion string ("low:step:high",
/// or a comma-separated list of the allowed values) and does not enforce it.
/// zpm enforces it: ZPM-RRT's setters check their values against the same
/// ParameterRange they declare, and set_parameter checks any planner's value
/// (OMPL's RRT too) against its declared suggestion before setting it.
#pragma once

#include <string>

#include "zpm/math/range.hpp"

namespace ompl::base {
class ParamSet;
}

namespace zpm {

/// Throws std::invalid_argument naming the parameter unless `value` is allowed
/// by OMPL's range suggestion `range`: a number within "low:step:high" (an
/// integer if the parameter is), or one of the comma-separated values of a
/// list; an empty suggestion allows anything.
void check_declared_value(const std::string& name, const std::string& value, const std::string& range,
                          bool integer);

/// Checks `value` against the parameter's declared range, then sets it.
/// Throws std::invalid_argument for an unknown name or a value out of range.
void set_parameter(ompl::base::ParamSet& params, const std::string& name, const std::string& value);

}  // namespace zpm
