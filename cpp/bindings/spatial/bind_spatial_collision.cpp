// 3D collision geometry: shapes, STL meshes and the spatial collision world.
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <memory>
#include <optional>

#include "arrays.hpp"
#include "bindings.hpp"
#include "zpm/spatial/spatial_collision_world.hpp"

namespace zpm::bindings {

namespace {

Pose3 pose_arg(const py::handle& in, const char* name) {
  const DoubleArray array = as_double_array(in, name);
  const Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>> g(shaped_arg(array, name, {4, 4}));
  return {g.topLeftCorner<3, 3>(), g.topRightCorner<3, 1>()};
}

CollisionShape::Kind kind_arg(const std::string& kind) {
  if (kind == "sphere") return CollisionShape::Kind::kSphere;
  if (kind == "box") return CollisionShape::Kind::kBox;
  if (kind == "cylinder") return CollisionShape::Kind::kCylinder;
  if (kind == "capsule") return CollisionShape::Kind::kCapsule;
  if (kind == "mesh") return CollisionShape::Kind::kMesh;
  throw py::value_error("kind must be one of sphere, box, cylinder, capsule, mesh; got '" + kind + "'");
}

// A mesh's list of 3-vectors (vertices or triangles) as a (k, 3) array; empty without a mesh.
template <typename Scalar>
Eigen::Matrix<Scalar, Eigen::Dynamic, 3, Eigen::RowMajor> stacked(const CollisionShape& shape,
                                                                  std::vector<Eigen::Matrix<Scalar, 3, 1>> TriangleMesh::*rows) {
  const Eigen::Index k = shape.mesh ? static_cast<Eigen::Index>(((*shape.mesh).*rows).size()) : 0;
  Eigen::Matrix<Scalar, Eigen::Dynamic, 3, Eigen::RowMajor> out(k, 3);
  for (Eigen::Index r = 0; r < k; ++r) out.row(r) = ((*shape.mesh).*rows)[r].transpose();
  return out;
}

const char* kind_name(CollisionShape::Kind kind) {
  switch (kind) {
    case CollisionShape::Kind::kSphere: return "sphere";
    case CollisionShape::Kind::kBox: return "box";
    case CollisionShape::Kind::kCylinder: return "cylinder";
    case CollisionShape::Kind::kCapsule: return "capsule";
    case CollisionShape::Kind::kMesh: return "mesh";
  }
  return "";
}

CollisionShape make_shape(const std::string& kind, int body, const py::handle& placement, const Eigen::Vector3d& size,
                          const std::optional<Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>>& vertices,
                          const std::optional<Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor>>& triangles) {
  CollisionShape shape;
  shape.kind = kind_arg(kind);
  shape.body = body;
  shape.placement = pose_arg(placement, "placement");
  shape.size = size;
  if (shape.kind == CollisionShape::Kind::kMesh) {
    if (!vertices || !triangles) throw py::value_error("a mesh needs vertices and triangles");
    auto mesh = std::make_shared<TriangleMesh>();
    for (Eigen::Index r = 0; r < vertices->rows(); ++r) mesh->vertices.push_back(vertices->row(r).transpose());
    for (Eigen::Index r = 0; r < triangles->rows(); ++r) mesh->triangles.push_back(triangles->row(r).transpose());
    shape.mesh = std::move(mesh);
  }
  check_shape(shape, "shape");
  return shape;
}

}  // namespace

void bind_collision_shapes(py::module_& m) {
  py::class_<CollisionShape>(m, "CollisionShape", "A sphere, box, cylinder, capsule or triangle mesh, placed in a frame.")
      .def(py::init(&make_shape), py::arg("kind"), py::arg("body"), py::arg("placement"), py::arg("size"),
           py::arg("vertices") = py::none(), py::arg("triangles") = py::none(),
           "kind: sphere (size[0] the radius), box (lengths), cylinder or capsule (radius, length along z); "
           "mesh (vertices (k, 3), triangles (m, 3)). placement (4, 4) in the body's (or the world) frame.")
      .def_property_readonly("kind", [](const CollisionShape& s) { return kind_name(s.kind); }, "The kind of shape.")
      .def_readonly("body", &CollisionShape::body, "The body carrying it.")
      .def_property_readonly("placement", [](const CollisionShape& s) { return Eigen::Matrix4d(s.placement.matrix()); },
                             "(4, 4) pose in its body's frame.")
      .def_readonly("size", &CollisionShape::size, "Sizes (see the constructor).")
      .def_property_readonly(
          "vertices", [](const CollisionShape& s) { return stacked(s, &TriangleMesh::vertices); },
          "A mesh's vertices (k, 3); empty for the primitives.")
      .def_property_readonly(
          "triangles", [](const CollisionShape& s) { return stacked(s, &TriangleMesh::triangles); },
          "A mesh's triangles (m, 3); empty for the primitives.");
  m.def(
      "load_stl",
      [](const std::string& path, const Eigen::Vector3d& scale) {
        CollisionShape shape;
        shape.kind = CollisionShape::Kind::kMesh;
        shape.mesh = std::make_shared<TriangleMesh>(load_stl(path, scale));
        return shape;
      },
      py::arg("path"), py::arg("scale"), "A mesh shape (body 0, no offset) read from a binary or ASCII STL file.");
}

void bind_spatial_collision(py::module_& m) {
  py::class_<SpatialCollisionWorld, ShapeValidity, std::shared_ptr<SpatialCollisionWorld>>(
      m, "SpatialCollisionWorld", "A 3D robot's collision shapes among obstacles, with joint limits; immutable.")
      .def(py::init([](std::shared_ptr<SpatialTree> tree, std::vector<CollisionShape> robot,
                       std::vector<CollisionShape> obstacles, const Eigen::Ref<const RowMatrix>& joint_limits,
                       const py::handle& base_pose) {
             return std::make_shared<SpatialCollisionWorld>(std::move(tree), std::move(robot), std::move(obstacles),
                                                            joint_limits, pose_arg(base_pose, "base_pose"));
           }),
           py::arg("tree"), py::arg("robot"), py::arg("obstacles"), py::arg("joint_limits"), py::arg("base_pose"),
           "robot: shapes on the tree's bodies; obstacles: shapes in the world frame; joint_limits (n_joints, 2); "
           "base_pose (4, 4).")
      .def_property_readonly("robot_shapes", &SpatialCollisionWorld::robot_shapes, "The robot's shapes.")
      .def_property_readonly("obstacles", &SpatialCollisionWorld::obstacles, "The obstacles, in the world frame.")
      .def_property_readonly("base_pose", [](const SpatialCollisionWorld& w) { return Eigen::Matrix4d(w.base_pose().matrix()); },
                             "World pose of the base, (4, 4).")
      .def_property_readonly("self_pairs", &SpatialCollisionWorld::self_pairs,
                             "Pairs of robot shapes checked against each other (indices into robot_shapes).");
}

}  // namespace zpm::bindings
