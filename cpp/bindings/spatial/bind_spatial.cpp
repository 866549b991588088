// Spatial trees on a floating base (3D robots) and URDF input.
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <memory>

#include "arrays.hpp"
#include "bindings.hpp"
#include "zpm/manifold/base_integration.hpp"
#include "zpm/spatial/spatial_model.hpp"
#include "zpm/spatial/spatial_tree.hpp"
#include "zpm/spatial/urdf_robot.hpp"

namespace zpm::bindings {

namespace {

using TreePtr = std::shared_ptr<SpatialTree>;  // pybind11 holders are not const; nothing mutates it

TreePtr make_tree(const py::handle& parents_in, const py::handle& placements_in, const py::handle& axes_in,
                  const py::handle& masses_in, const py::handle& coms_in, const py::handle& inertias_in) {
  const DoubleArray parents = as_double_array(parents_in, "parents");
  if (parents.ndim() != 1) throw py::value_error("parents must have shape (n,), got " + shape_text(parents));
  const py::ssize_t n = parents.shape(0);
  const DoubleArray placements = as_double_array(placements_in, "placements"), axes = as_double_array(axes_in, "axes"),
                    masses = as_double_array(masses_in, "masses"), coms = as_double_array(coms_in, "coms"),
                    inertias = as_double_array(inertias_in, "inertias");
  const double* placement = shaped_arg(placements, "placements", {n, 4, 4});
  const double* axis = shaped_arg(axes, "axes", {n, 3});
  const ConstVectorMap mass = vector_arg(masses, "masses", n + 1);
  const double* com = shaped_arg(coms, "coms", {n + 1, 3});
  const double* inertia = shaped_arg(inertias, "inertias", {n + 1, 3, 3});
  auto body = [&](py::ssize_t i) {
    BodyInertia b;
    b.mass = mass[i];
    b.com = Eigen::Map<const Eigen::Vector3d>(com + 3 * i);
    b.inertia = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(inertia + 9 * i);
    return b;
  };
  std::vector<RevoluteJoint> joints(n);
  std::vector<BodyInertia> bodies;
  for (py::ssize_t j = 0; j < n; ++j) {
    const double parent = parents.data()[j];
    if (parent != static_cast<int>(parent)) throw py::value_error("parents must hold integers");
    const Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>> m(placement + 16 * j);
    joints[j] = {static_cast<int>(parent), {m.topLeftCorner<3, 3>(), m.topRightCorner<3, 1>()},
                 Eigen::Map<const Eigen::Vector3d>(axis + 3 * j)};
    bodies.push_back(body(j + 1));
  }
  return std::make_shared<SpatialTree>(body(0), std::move(joints), std::move(bodies));
}

// Scratch kept per thread between calls (resized for a tree of another size):
// the map itself allocates nothing, and neither does a repeated call.
struct TreeScratch {
  std::unique_ptr<SpatialTreeData> data;
  Eigen::Matrix<double, 6, Eigen::Dynamic> p;

  static TreeScratch& for_tree(const SpatialTree& tree) {
    thread_local TreeScratch kept;
    if (!kept.data || static_cast<int>(kept.data->poses.size()) != tree.n_bodies()) {
      kept.data = std::make_unique<SpatialTreeData>(tree);
      kept.p.resize(6, tree.n_joints());
    }
    return kept;
  }
};

// P(q) for one shape (n,) -> (6, n), or for a batch (k, n) -> (k, 6, n).
DoubleArray spatial_perturbation_map(const SpatialModel& model, const py::handle& q_in) {
  const DoubleArray q = as_double_array(q_in, "q");
  TreeScratch& scratch = TreeScratch::for_tree(model.tree());
  return map_shapes(q, "q", 6, model.n_joints(), [&](const ConstVectorMap& shape, auto& out) {
    model.perturbation_map(shape, *scratch.data, scratch.p);
    out = scratch.p;
  });
}

DoubleArray body_poses(const SpatialTree& tree, const py::handle& q_in) {
  const DoubleArray q = as_double_array(q_in, "q");
  SpatialTreeData data(tree);
  forward_kinematics(tree, vector_arg(q, "q", tree.n_joints()), data);
  DoubleArray out = new_array({tree.n_bodies(), 4, 4});
  for (int i = 0; i < tree.n_bodies(); ++i)
    Eigen::Map<Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>(out.mutable_data() + 16 * i) = data.poses[i].matrix();
  return out;
}

DoubleArray base_poses(const SpatialModel& model, const py::handle& path_in, const py::handle& pose_in,
                       double max_step) {
  const DoubleArray path = as_double_array(path_in, "path"), pose = as_double_array(pose_in, "base_pose");
  const ConstRowMap rows = matrix_arg(path, "path", model.n_joints(), 1);
  const Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>> g(shaped_arg(pose, "base_pose", {4, 4}));
  std::vector<Pose3> poses;
  {
    py::gil_scoped_release release;
    poses = zpm::integrate_base(model, rows, {g.topLeftCorner<3, 3>(), g.topRightCorner<3, 1>()}, max_step);
  }
  DoubleArray out = new_array({static_cast<py::ssize_t>(poses.size()), 4, 4});
  for (std::size_t k = 0; k < poses.size(); ++k)
    Eigen::Map<Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>(out.mutable_data() + 16 * k) = poses[k].matrix();
  return out;
}

}  // namespace

void bind_spatial(py::module_& m) {
  py::class_<SpatialTree, TreePtr>(m, "SpatialTree", "A floating-base tree of rigid bodies and revolute joints.")
      .def(py::init(&make_tree), py::arg("parents"), py::arg("placements"), py::arg("axes"), py::arg("masses"),
           py::arg("coms"), py::arg("inertias"),
           "parents (n,), placements (n, 4, 4), axes (n, 3); masses (n + 1,), coms (n + 1, 3), inertias "
           "(n + 1, 3, 3), body 0 the base.")
      .def_property_readonly("n_joints", &SpatialTree::n_joints, "Revolute joints.")
      .def_property_readonly("n_bodies", &SpatialTree::n_bodies, "Bodies, the base included.")
      .def_property_readonly(
          "masses",
          [](const SpatialTree& tree) {
            DoubleArray out = new_array({tree.n_bodies()});
            for (int i = 0; i < tree.n_bodies(); ++i) out.mutable_data()[i] = tree.body(i).mass;
            return out;
          },
          "(n_bodies,) mass of each body.")
      .def_property_readonly(
          "coms",
          [](const SpatialTree& tree) {
            DoubleArray out = new_array({tree.n_bodies(), 3});
            for (int i = 0; i < tree.n_bodies(); ++i) as_rows(out, tree.n_bodies(), 3).row(i) = tree.body(i).com.transpose();
            return out;
          },
          "(n_bodies, 3) centre of mass of each body in its frame.")
      .def_property_readonly(
          "inertias",
          [](const SpatialTree& tree) {
            DoubleArray out = new_array({tree.n_bodies(), 3, 3});
            for (int i = 0; i < tree.n_bodies(); ++i)
              Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(out.mutable_data() + 9 * i) = tree.body(i).inertia;
            return out;
          },
          "(n_bodies, 3, 3) rotational inertia of each body about its centre of mass, body axes.")
      .def_property_readonly(
          "parents",
          [](const SpatialTree& tree) {
            py::array_t<int> out(tree.n_joints());
            for (int j = 0; j < tree.n_joints(); ++j) out.mutable_data()[j] = tree.joint(j).parent;
            return out;
          },
          "(n_joints,) body each joint hangs from.")
      .def_property_readonly(
          "placements",
          [](const SpatialTree& tree) {
            DoubleArray out = new_array({tree.n_joints(), 4, 4});
            for (int j = 0; j < tree.n_joints(); ++j)
              Eigen::Map<Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>(out.mutable_data() + 16 * j) =
                  tree.joint(j).placement.matrix();
            return out;
          },
          "(n_joints, 4, 4) pose of each joint's frame in its parent body's frame at q = 0.")
      .def_property_readonly(
          "axes",
          [](const SpatialTree& tree) {
            DoubleArray out = new_array({tree.n_joints(), 3});
            for (int j = 0; j < tree.n_joints(); ++j) as_rows(out, tree.n_joints(), 3).row(j) = tree.joint(j).axis.transpose();
            return out;
          },
          "(n_joints, 3) unit axis of each joint in its frame.")
      .def("body_poses", &body_poses, py::arg("q"), "(n_bodies, 4, 4) poses of the bodies in the base frame.");

  py::class_<SpatialModel, PerturbationMap, std::shared_ptr<SpatialModel>>(
      m, "SpatialModel", "A tree's perturbation map (zero momentum or drag) as a PerturbationMap, for planning.")
      .def_property_readonly("length_scale", &SpatialModel::length_scale,
                             "The robot's reach: the longest sum of joint offsets to the root.")
      .def_property_readonly("parameters", &SpatialModel::parameters, "Physical constants, by name.")
      .def("perturbation_map", &spatial_perturbation_map, py::arg("q"), "P(q), (6, n), for q of shape (n,); for (k, n), shape (k, 6, n).")
      .def(
          "perturbation_map_derivative",
          [](const SpatialModel& model, const py::handle& q_in) {
            const int n = model.n_joints();
            const DoubleArray q = as_double_array(q_in, "q");
            const auto scratch = model.make_scratch();
            Eigen::Matrix<double, 6, Eigen::Dynamic> p(6, n), d(6, n * n);
            model.perturbation_map_derivative(vector_arg(q, "q", n), *scratch, p, d);
            return Eigen::MatrixXd(d);
          },
          py::arg("q"), "dP/dq as 6 x n^2: block j (columns j n .. j n + n - 1) is dP/dq_j.");
  m.def("integrate_base", &base_poses, py::arg("model"), py::arg("path"), py::arg("base_pose"), py::arg("max_step"),
        "(k, 4, 4) world poses of the base along the joint path (k, n) from base_pose (4, 4); fourth-order Magnus "
        "steps of at most max_step rad.");
  m.def(
      "spatial_zero_momentum",
      [](const TreePtr& tree, unsigned components) {
        return std::make_shared<SpatialModel>(spatial_zero_momentum(tree, components));
      },
      py::arg("tree"), py::arg("components"),
      "Zero total momentum; components: bit mask over (v_x, v_y, v_z, omega_x, omega_y, omega_z), 1 .. 63.");
  m.def(
      "spatial_viscous_rods",
      [](const TreePtr& tree, const std::vector<double>& lengths, double drag_ratio, double radius,
         unsigned components) {
        return std::make_shared<SpatialModel>(spatial_viscous_rods(tree, lengths, drag_ratio, radius, components));
      },
      py::arg("tree"), py::arg("lengths"), py::arg("drag_ratio"), py::arg("radius"), py::arg("components"),
      "Resistive-force theory for bodies that are rods along their x axes (see zpm/spatial/spatial_model.hpp).");
  m.def(
      "with_base_body",
      [](const SpatialTree& tree, double mass, const Eigen::Vector3d& com, const Eigen::Matrix3d& inertia) {
        return std::make_shared<SpatialTree>(with_base_body(tree, BodyInertia{mass, com, inertia}));
      },
      py::arg("tree"), py::arg("mass"), py::arg("com"), py::arg("inertia"),
      "The tree with a body (mass, centre of mass in the base frame, inertia about it) fixed to its base.");
  py::class_<UrdfRobot>(m, "UrdfRobot", "A SpatialTree read from a URDF file, with its joint and body names.")
      .def_property_readonly("tree", [](const UrdfRobot& robot) { return std::make_shared<SpatialTree>(robot.tree); },
                             "The tree.")
      .def_readonly("joint_names", &UrdfRobot::joint_names, "Name of each planned joint, in q's order.")
      .def_readonly("body_names", &UrdfRobot::body_names, "URDF link of each body (0: the root).")
      .def_readonly("joint_limits", &UrdfRobot::joint_limits, "(lower, upper) per planned joint, (n_joints, 2).")
      .def_readonly("velocity_limits", &UrdfRobot::velocity_limits, "(n_joints,) rad/s; inf where the URDF gives none.")
      .def_readonly("effort_limits", &UrdfRobot::effort_limits, "(n_joints,) N m; inf where the URDF gives none.")
      .def_readonly("collision", &UrdfRobot::collision, "Collision shapes of the links, on their bodies.");
  m.def("load_urdf", &load_urdf, py::arg("path"), py::arg("base_link"), py::arg("joints"),
        py::arg("with_collision") = false, py::arg("package_dirs") = std::vector<std::string>{},
        "Read a URDF file into a floating-base SpatialTree (see zpm/spatial/urdf_robot.hpp).");
}

}  // namespace zpm::bindings
