// Scenes: the generic validity interface, the planar collision world (obstacles,
// capsule links, self-collision, joint limits) and joint limits alone.
#include <pybind11/eigen.h>

#include "arrays.hpp"
#include "bindings.hpp"
#include "zpm/planar/collision_world.hpp"

namespace zpm::bindings {

namespace {

ConstVectorMap shape_arg(const ShapeValidity& world, const DoubleArray& theta, const char* name) {
  return vector_arg(theta, name, world.n_joints());
}

}  // namespace

void bind_collision(py::module_& m) {
  py::class_<ShapeValidity, std::shared_ptr<ShapeValidity>>(
      m, "ShapeValidity", "A scene: which shapes, and which straight joint motions, are valid; immutable.")
      .def_property_readonly("n_joints", &ShapeValidity::n_joints, "Joints.")
      .def_property_readonly("joint_limits", &ShapeValidity::joint_limits, "(lower, upper) per joint, (n_joints, 2).")
      .def(
          "is_valid",
          [](const ShapeValidity& w, const py::handle& theta_in) {
            const DoubleArray theta = as_double_array(theta_in, "theta");
            return w.is_valid(shape_arg(w, theta, "theta"), *w.make_scratch());
          },
          py::arg("theta"), "Valid: inside the joint limits and, in a collision world, nothing touching.")
      .def(
          "clearance",
          [](const ShapeValidity& w, const py::handle& theta_in) {
            const DoubleArray theta = as_double_array(theta_in, "theta");
            return w.clearance(shape_arg(w, theta, "theta"), *w.make_scratch());
          },
          py::arg("theta"), "Distance to the nearest invalid shape in the scene's measure (zero or negative inside).")
      .def(
          "is_motion_valid",
          [](const ShapeValidity& w, const py::handle& start_in, const py::handle& end_in) {
            const DoubleArray start = as_double_array(start_in, "start"), end = as_double_array(end_in, "end");
            const ConstVectorMap a = shape_arg(w, start, "start"), b = shape_arg(w, end, "end");
            py::gil_scoped_release release;
            return w.is_motion_valid(a, b, *w.make_scratch());
          },
          py::arg("start"), py::arg("end"), "The straight joint motion start -> end is valid throughout (certified).");

  py::class_<CollisionWorld, ShapeValidity, std::shared_ptr<CollisionWorld>>(
      m, "CollisionWorld", "Circular obstacles, capsule links, self-collision and joint limits; immutable.")
      .def(py::init<const Chain&, const Eigen::Ref<const RowMatrix>&, double, const Eigen::Ref<const RowMatrix>&,
                    const Eigen::Vector3d&>(),
           py::arg("chain"), py::arg("obstacles"), py::arg("link_radius"), py::arg("joint_limits"),
           py::arg("base_pose"),
           "obstacles (k, 3) circles (x, y, r) in the world frame; joint_limits (n_joints, 2); base_pose (x, y, psi).")
      .def_property_readonly("chain", &CollisionWorld::chain, "The chain.")
      .def_property_readonly("obstacles", &CollisionWorld::obstacles, "Circles (x, y, r) in the world frame, (k, 3).")
      .def_property_readonly("obstacles_in_base", &CollisionWorld::obstacles_in_base,
                             "Circles (x, y, r) in the base frame, (k, 3).")
      .def_property_readonly("link_radius", &CollisionWorld::link_radius, "Capsule radius of the links.")
      .def_property_readonly("base_pose", &CollisionWorld::base_pose, "World pose (x, y, psi) of the base.");

  py::class_<JointLimits, ShapeValidity, std::shared_ptr<JointLimits>>(
      m, "JointLimits", "Joint limits alone: free space, for robots whose geometry is not modelled.")
      .def(py::init<const Eigen::Ref<const RowMatrix>&>(), py::arg("limits"), "limits (n_joints, 2) rows (lower, upper).");
}

}  // namespace zpm::bindings
