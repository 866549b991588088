// Scenarios: the one Scenario type, the U-shapes and the paper's emplacement scenes.
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include "arrays.hpp"
#include "bindings.hpp"
#include "zpm/planar/collision_world.hpp"
#include "zpm/planar/perturbation_model.hpp"
#include "zpm/planar/scenario.hpp"

namespace zpm::bindings {

void bind_scenarios(py::module_& m) {
  py::class_<Scenario>(m, "Scenario", "A planning problem: model, world, goal shape, start shapes, hand targets.")
      .def(py::init(&make_scenario), py::arg("name"), py::arg("model"), py::arg("world"), py::arg("goal"),
           py::arg("starts"), py::arg("targets"), "ValueError names a part that does not fit the others.")
      .def_readonly("name", &Scenario::name, "Identifier, e.g. emplacement-3.")
      .def_readonly("model", &Scenario::model, "The robot.")
      .def_readonly("world", &Scenario::world, "The scene.")
      .def_readonly("goal", &Scenario::goal, "The shape to reach precisely, (n_joints,).")
      .def_readonly("starts", &Scenario::starts, "Acceptable start shapes, (m, n_joints).")
      .def_readonly("targets", &Scenario::targets, "World positions the hands must reach, (2, 2), left hand first.");
  m.def("u_shapes", &u_shapes, py::arg("chain"), "The generalized U-shapes of the chain, one per row.");
  m.def("load_emplacement", &load_emplacement, py::arg("path"), py::arg("n_obstacles"),
        "Layout n_obstacles (0, 1, 2 or 3) of the emplacement data file.");
}

}  // namespace zpm::bindings
