// pybind11 bindings: zpm._core. Thin by design: numerics live in the C++
// library, argument conversion and shape checks in arrays.hpp, and the
// numpy-style documentation in the Python package that wraps each of these.
// C++ std::invalid_argument surfaces as ValueError.
#include <ompl/util/Console.h>

#include "bindings.hpp"

PYBIND11_MODULE(_core, m) {
  m.doc() = "zpm compiled core (use the zpm package, not this module)";
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);  // OMPL's per-solve INFO lines would flood experiments
  // Types before the signatures that name them, so that docstrings and stubs name Python types.
  zpm::bindings::bind_models(m);
  zpm::bindings::bind_collision(m);
  zpm::bindings::bind_collision_shapes(m);
  zpm::bindings::bind_spatial(m);
  zpm::bindings::bind_spatial_collision(m);
  zpm::bindings::bind_tasks(m);
  zpm::bindings::bind_planning(m);
  zpm::bindings::bind_scenarios(m);
}
