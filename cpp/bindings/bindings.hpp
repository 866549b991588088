// The bindings of zpm._core, one function per topic (one file each).
#pragma once

#include <pybind11/pybind11.h>

namespace zpm::bindings {

void bind_models(pybind11::module_& m);      // chains, perturbation models, base integration
void bind_collision(pybind11::module_& m);   // the collision world
void bind_planning(pybind11::module_& m);    // planning, parameters, steering, connections
void bind_scenarios(pybind11::module_& m);   // the Scenario type and the paper's scenes
void bind_collision_shapes(pybind11::module_& m);  // 3D collision shapes (before the trees that carry them)
void bind_spatial(pybind11::module_& m);     // 3D floating-base trees and URDF input
void bind_spatial_collision(pybind11::module_& m);  // 3D collision worlds
void bind_tasks(pybind11::module_& m);       // tasks (goal regions), landing on them, goal shapes

}  // namespace zpm::bindings
