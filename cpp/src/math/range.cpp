#include "zpm/math/range.hpp"

#include <cstdio>
#include <stdexcept>

namespace zpm {

std::string number_text(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", value);
  return text;
}

std::string ParameterRange::suggestion() const {
  return number_text(low) + ":" + number_text(step) + ":" + number_text(high);
}

double ParameterRange::check(const std::string& name, double value) const {
  if (!(value >= low && value <= high))  // also refuses NaN
    throw std::invalid_argument(name + " must be in [" + number_text(low) + ", " + number_text(high) + "], got " +
                                number_text(value));
  return value;
}

}  // namespace zpm
