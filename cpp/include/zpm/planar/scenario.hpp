/// @file
/// Scenarios as data: the emplacement scenes of the paper's Section VI, read
/// from the JSON file the Python package ships (python/zpm/data/emplacement.json,
/// whose notes say how the numbers were chosen).
#pragma once

#include <memory>
#include <string>

#include "zpm/math/types.hpp"
#include "zpm/planar/collision_world.hpp"
#include "zpm/planar/perturbation_model.hpp"

namespace zpm {

/// The generalized U-shapes: theta[i] = theta[j] = +pi/2 for i < base_link <= j,
/// all other joints 0 (both arms folded towards +y), rows ordered by i then j.
RowMatrix u_shapes(const Chain& chain);

/// A planning problem: a robot, its scene, the shape to reach and the shapes
/// it may come from. The obstacles, link radius, joint limits and base pose
/// are the world's.
struct Scenario {
  std::string name;
  std::shared_ptr<const PerturbationModel> model;
  std::shared_ptr<const CollisionWorld> world;
  Eigen::VectorXd goal;   ///< the shape to reach precisely
  RowMatrix starts;       ///< acceptable start shapes, one per row
  Eigen::Matrix2d targets;  ///< rows: world positions the hands must reach (left hand first)
};

/// Checks the parts fit together: model and world of the same chain, goal of
/// n_joints finite entries, starts (m >= 1, n_joints) finite, targets finite;
/// throws std::invalid_argument naming the part otherwise.
Scenario make_scenario(std::string name, std::shared_ptr<const PerturbationModel> model,
                       std::shared_ptr<const CollisionWorld> world, Eigen::VectorXd goal, RowMatrix starts,
                       const Eigen::Matrix2d& targets);

/// Layout n_obstacles (0 for none, 1, 2 or 3) of the emplacement data file at
/// path; the starts are the U-shapes free of collision, the targets the goal's
/// hands with the base at the origin.
Scenario load_emplacement(const std::string& path, int n_obstacles);

}  // namespace zpm
