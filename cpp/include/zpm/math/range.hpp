/// @file
/// A setting's declared range, checked where the setting is set: the one
/// declaration of its bounds, read by the checks, OMPL's parameter
/// declarations and the bindings alike.
#pragma once

#include <string>

namespace zpm {

struct ParameterRange {
  double low, step, high;  ///< step: OMPL's suggested increment, for tools that sweep the parameter
  /// OMPL's range suggestion, "low:step:high".
  std::string suggestion() const;
  /// Returns value if finite and within [low, high]; otherwise throws
  /// std::invalid_argument naming the parameter.
  double check(const std::string& name, double value) const;
};

/// %g of value: how ranges and values are written in messages and suggestions.
std::string number_text(double value);

/// settings, after settings.check() (which throws naming a setting out of its
/// range): for a constructor's member initializer.
template <class Settings>
const Settings& checked(const Settings& settings) {
  settings.check();
  return settings;
}

}  // namespace zpm
