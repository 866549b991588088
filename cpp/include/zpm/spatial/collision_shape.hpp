/// @file
/// Collision geometry of 3D robots and scenes: primitives and triangle meshes,
/// each placed in a body's frame (or in the world frame, for obstacles).
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "zpm/math/se3.hpp"

namespace zpm {

struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Eigen::Vector3i> triangles;  ///< vertex indices
};

struct CollisionShape {
  enum class Kind { kSphere, kBox, kCylinder, kCapsule, kMesh };
  Kind kind = Kind::kSphere;
  int body = 0;              ///< the body carrying it (ignored for obstacles)
  Pose3 placement;           ///< in the body's frame (the world frame for obstacles)
  /// kSphere (radius), kBox (x, y, z lengths), kCylinder and kCapsule (radius,
  /// length of the axis along the local z, centred); unused for kMesh.
  Eigen::Vector3d size = Eigen::Vector3d::Zero();
  /// kMesh only. Collision checks treat a mesh as its convex hull: a superset,
  /// so no contact is missed, and FCL's GJK on it is some 10 times faster than
  /// its bounding-volume trees on the triangles.
  std::shared_ptr<const TriangleMesh> mesh;
};

/// Reads a binary or ASCII STL file, each vertex scaled component-wise.
/// Throws std::invalid_argument naming the path for a file that cannot be read
/// or is not STL.
TriangleMesh load_stl(const std::string& path, const Eigen::Vector3d& scale = Eigen::Vector3d::Ones());

/// The convex hull of the mesh's vertices (qhull), its triangles wound
/// counter-clockwise seen from outside. Throws std::invalid_argument for a mesh
/// of fewer than four vertices or with no volume.
TriangleMesh convex_hull(const TriangleMesh& mesh);

/// Throws std::invalid_argument unless shape's sizes are positive and finite,
/// its placement a rigid transform and, for a mesh, it has triangles whose
/// indices are in range; what names the shape in the message.
void check_shape(const CollisionShape& shape, const std::string& what);

}  // namespace zpm
