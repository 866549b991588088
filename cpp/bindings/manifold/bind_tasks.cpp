// Tasks on the robot's shape (goal regions): the TaskMap interface, its planar
// and spatial kinds, and goal shapes on a region (landing on one is with the
// steering, in bind_planning.cpp).
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <optional>

#include "bindings.hpp"
#include "zpm/manifold/shape_validity.hpp"
#include "zpm/manifold/task_goal.hpp"
#include "zpm/manifold/task_map.hpp"
#include "zpm/planar/hand_task.hpp"
#include "zpm/spatial/frame_task.hpp"

namespace zpm::bindings {

namespace py = pybind11;

namespace {
using TaskPtr = std::shared_ptr<const TaskMap>;
using WorldPtr = std::shared_ptr<const ShapeValidity>;
using HandTuple = std::tuple<int, Eigen::Vector2d, std::optional<double>, double, double>;
using FrameTuple = std::tuple<int, Eigen::Matrix4d, Eigen::Vector3d, std::optional<Eigen::Matrix3d>, double, double>;
}  // namespace

void bind_tasks(py::module_& m) {
  py::class_<TaskMap, std::shared_ptr<TaskMap>>(m, "TaskMap", "A task on the robot's shape: residual rows that vanish on a goal region.")
      .def_property_readonly("n_joints", &TaskMap::n_joints, "Joints.")
      .def_property_readonly("n_rows", &TaskMap::n_rows, "Residual rows.")
      .def_property_readonly(
          "groups",
          [](const TaskMap& task) {
            std::vector<std::tuple<int, int, double>> out;
            for (const TaskRows& g : task.groups()) out.emplace_back(g.first, g.size, g.tolerance);
            return out;
          },
          "(first row, rows, tolerance) of each group: a position or an orientation.")
      .def(
          "evaluate",
          [](const TaskMap& task, const Eigen::VectorXd& q) {
            Eigen::VectorXd residual(task.n_rows());
            Eigen::MatrixXd jacobian(task.n_rows(), task.n_joints());
            task.evaluate(q, *task.make_scratch(), residual, jacobian);
            return py::make_tuple(residual, jacobian);
          },
          py::arg("q"), "(residual, jacobian): the target less the kinematics at q, and the kinematics' Jacobian.")
      .def("error", &TaskMap::error, py::arg("residual"), "The largest group norm over its tolerance: at most 1 on the region.");

  py::class_<HandTask, TaskMap, std::shared_ptr<HandTask>>(m, "HandTask", "Hands of a planar chain at world targets.")
      .def(py::init([](const Chain& chain, const Eigen::Vector3d& base_pose, const std::vector<HandTuple>& targets) {
             std::vector<HandTarget> out;
             for (const auto& [hand, position, angle, tolerance, angle_tolerance] : targets)
               out.push_back({hand, position, angle, tolerance, angle_tolerance});
             return std::make_shared<HandTask>(chain, base_pose, std::move(out));
           }),
           py::arg("chain"), py::arg("base_pose"), py::arg("targets"),
           "targets: (hand 0 or 1, position (2,), world angle or None, tolerance, angle tolerance) each.");

  py::class_<FrameTask, TaskMap, std::shared_ptr<FrameTask>>(m, "FrameTask", "Frames on a spatial tree at world targets.")
      .def(py::init([](std::shared_ptr<const SpatialTree> tree, const std::vector<FrameTuple>& targets,
                       const std::optional<Eigen::Vector3d>& start_com) {
             std::vector<FrameTarget> out;
             for (const auto& [body, frame, position, rotation, tolerance, angle_tolerance] : targets)
               out.push_back({body, Pose3{frame.topLeftCorner<3, 3>(), frame.topRightCorner<3, 1>()}, position, rotation,
                              tolerance, angle_tolerance});
             return std::make_shared<FrameTask>(std::move(tree), std::move(out), start_com);
           }),
           py::arg("tree"), py::arg("targets"), py::arg("start_com").none(true),
           "targets: (body, frame in the body (4, 4), position (3,), rotation (3, 3) or None, tolerance, angle "
           "tolerance) each; start_com: the base-frame centre of mass at the start, for the virtual manipulator, "
           "or None for a base held in place.");
  m.def("centre_of_mass", &centre_of_mass, py::arg("tree"), py::arg("q"), "The tree's centre of mass in the base frame.");

  m.def(
      "solve_task",
      [](const TaskMap& task, const ShapeValidity& world, const Eigen::VectorXd& seed) {
        py::gil_scoped_release release;
        return solve_task(task, world, seed);
      },
      py::arg("task"), py::arg("world"), py::arg("seed"),
      "A valid shape on the task's region from seed by damped least squares, or None.");
}

}  // namespace zpm::bindings
