// Scenarios as data: the emplacement scenes of the paper's Section VI, read
// from the JSON file the Python package ships (python/zpm/data/emplacement.json,
// whose notes say how the numbers were chosen).
#pragma once

#include <memory>
#include <string>

#include "zpm/collision_world.hpp"
#include "zpm/connection.hpp"
#include "zpm/types.hpp"

namespace zpm {

// The generalized U-shapes: theta[i] = theta[j] = +pi/2 for i < base_link <= j,
// all other joints 0 (both arms folded towards +y), rows ordered by i then j.
RowMatrix u_shapes(const Chain& chain);

struct Scenario {
  std::string name;
  double drag_ratio;  // of the viscous model
  std::shared_ptr<const PerturbationModel> model;
  std::shared_ptr<const CollisionWorld> world;
  Eigen::VectorXd goal;
  RowMatrix starts;     // the U-shapes free of collision
  RowMatrix obstacles;  // (x, y, r), world frame = base frame at the start
  double link_radius;
  RowMatrix joint_limits;
};

// Layout n_obstacles (0 for none, 1, 2 or 3) of the emplacement data file at path.
Scenario load_emplacement(const std::string& path, int n_obstacles);

}  // namespace zpm
