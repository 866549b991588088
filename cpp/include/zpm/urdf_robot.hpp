// A floating-base SpatialTree read from a URDF file (urdfdom's parser).
//
// The URDF root link is the base, on a free joint. The planned joints (all
// revolute and continuous joints by default) become the tree's joints; every
// other joint (fixed, prismatic, or a revolute joint not planned) is locked at
// its neutral value 0, and the link it carries is merged rigidly into its
// parent body, inertia included.
#pragma once

#include <string>
#include <vector>

#include "zpm/spatial_tree.hpp"

namespace zpm {

struct UrdfRobot {
  SpatialTree tree;
  std::vector<std::string> joint_names;  // joint j of the tree
  std::vector<std::string> body_names;   // body 0 the root link, body j + 1 the link joint j carries
};

// Throws std::invalid_argument for a file urdfdom cannot parse, a base_link
// that is not the URDF root (re-rooting a tree is not supported), a name in
// joints that is not a revolute or continuous joint of the file, a floating or
// planar joint below the root, or a robot of no mass. An empty base_link means
// the root; an empty joints list means every revolute and continuous joint.
UrdfRobot load_urdf(const std::string& path, const std::string& base_link, const std::vector<std::string>& joints);

}  // namespace zpm
