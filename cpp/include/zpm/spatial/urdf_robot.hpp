/// @file
/// A floating-base SpatialTree read from a URDF file (urdfdom's parser).
///
/// The base link (the URDF root by default) floats on a free joint. Below
/// another link than the root the tree is re-rooted: a joint crossed from its
/// child to its parent turns the parent about the same axis by -q (q keeps the
/// URDF's sign and limits), and the parent's frame is the joint frame. The
/// planned joints (all revolute and continuous joints by default) become the
/// tree's joints; every other joint (fixed, prismatic, or a revolute joint not
/// planned) is locked at its neutral value 0, and the link it joins is merged
/// rigidly into the body on the base's side, inertia and geometry included.
#pragma once

#include <string>
#include <vector>

#include "zpm/math/types.hpp"
#include "zpm/spatial/collision_shape.hpp"
#include "zpm/spatial/spatial_tree.hpp"

namespace zpm {

struct UrdfRobot {
  SpatialTree tree;
  std::vector<std::string> joint_names;  ///< joint j of the tree
  std::vector<std::string> body_names;   ///< body 0 the root link, body j + 1 the link joint j carries
  RowMatrix joint_limits;                ///< n_joints x 2 (lower, upper); [-pi, pi] for a continuous joint
  Eigen::VectorXd velocity_limits;       ///< per planned joint (rad/s); +inf where the URDF gives none
  Eigen::VectorXd effort_limits;         ///< per planned joint (N m); +inf where the URDF gives none
  /// The collision geometry of every link, in its body's frame: boxes,
  /// spheres and cylinders as such, meshes read from STL files.
  std::vector<CollisionShape> collision;
};

/// Throws std::invalid_argument for a file urdfdom cannot parse, a base_link
/// that is not a link of the file, a name in joints that is not a revolute or
/// continuous joint of the file, a floating or planar joint, or a robot of no
/// mass. An empty base_link means the root; an empty joints list means every
/// revolute and continuous joint.
/// Mesh files are found from "package://name/rest" in each of package_dirs
/// (folders holding the package folder `name`, as ROS_PACKAGE_PATH, or the
/// package folder itself), then in the folders above the URDF's; relative names
/// from the URDF's folder. A mesh that is not an STL file, or cannot be found,
/// throws std::invalid_argument naming it, unless with_collision is false (the
/// geometry is then left empty).
UrdfRobot load_urdf(const std::string& path, const std::string& base_link, const std::vector<std::string>& joints,
                    bool with_collision = false, const std::vector<std::string>& package_dirs = {});

}  // namespace zpm
