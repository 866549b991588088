#include "zpm/planning/parameters.hpp"

#include <ompl/base/GenericParam.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace zpm {

namespace {

std::vector<std::string> split(const std::string& text, char separator) {
  std::vector<std::string> parts;
  std::stringstream stream(text);
  for (std::string part; std::getline(stream, part, separator);) parts.push_back(part);
  return parts;
}

// The whole of text as a double, or false.
bool parse(const std::string& text, double& value) {
  if (text.empty()) return false;
  char* end = nullptr;
  value = std::strtod(text.c_str(), &end);
  return end == text.c_str() + text.size();
}

bool is_integer_text(const std::string& text) {
  const std::size_t digits = text.find_first_not_of("+-");
  return digits != std::string::npos && digits <= 1 &&
         text.find_first_not_of("0123456789", digits) == std::string::npos;
}

}  // namespace

void check_declared_value(const std::string& name, const std::string& value, const std::string& range,
                          bool integer) {
  if (range.empty()) return;
  if (range.find(':') == std::string::npos) {
    const std::vector<std::string> allowed = split(range, ',');
    if (std::find(allowed.begin(), allowed.end(), value) != allowed.end()) return;
    throw std::invalid_argument(name + " must be one of {" + range + "}, got '" + value + "'");
  }
  const std::vector<std::string> bounds = split(range, ':');
  double low = 0.0, high = 0.0, parsed = 0.0;
  if (bounds.size() < 2 || !parse(bounds.front(), low) || !parse(bounds.back(), high))
    throw std::logic_error("parameter " + name + " declares the malformed range '" + range + "'");
  if (!parse(value, parsed) || (integer && !is_integer_text(value)))
    throw std::invalid_argument(name + " must be " + (integer ? "an integer" : "a number") + ", got '" + value + "'");
  ParameterRange{low, 0.0, high}.check(name, parsed);
}

void set_parameter(ompl::base::ParamSet& params, const std::string& name, const std::string& value) {
  if (!params.hasParam(name)) {
    std::vector<std::string> names;
    params.getParamNames(names);
    std::string known;
    for (const std::string& n : names) known += (known.empty() ? "" : ", ") + n;
    throw std::invalid_argument("unknown parameter '" + name + "' (known: " + known + ")");
  }
  const ompl::base::GenericParamPtr& param = params.getParams().at(name);
  namespace ob = ompl::base;
  const bool integer = dynamic_cast<const ob::SpecificParam<int>*>(param.get()) ||
                       dynamic_cast<const ob::SpecificParam<unsigned int>*>(param.get()) ||
                       dynamic_cast<const ob::SpecificParam<long>*>(param.get()) ||
                       dynamic_cast<const ob::SpecificParam<unsigned long>*>(param.get());
  check_declared_value(name, value, param->getRangeSuggestion(), integer);
  if (!param->setValue(value)) throw std::invalid_argument(name + " cannot take the value '" + value + "'");
}

}  // namespace zpm
