// ZPM smoothing (the paper's Smooth): shortcuts by ZPM steering between the
// ends of a segment of vertices, kept when the steering reaches the far end
// and is shorter; otherwise the segment is split at a random vertex and both
// halves are tried, until segments are two vertices.
#pragma once

#include <ompl/util/RandomNumbers.h>

#include <Eigen/Core>
#include <functional>
#include <vector>

#include "zpm/zpm_steering.hpp"

namespace zpm {

// A path on the ZPM: vertices, and between vertices k and k+1 the dense
// steering states arcs[k] (neither end included).
struct ZpmPath {
  std::vector<Eigen::VectorXd> vertices;
  std::vector<std::vector<Eigen::VectorXd>> arcs;

  // Every state in order: vertices with their arcs between them.
  std::vector<Eigen::VectorXd> dense() const;
};

// A shortcut counts as reaching its far end when its last steering state lies
// within tolerance of it; the remaining chord is straight, off the ZPM, so
// the tolerance bounds the base drift smoothing may add (about |P| times it).
// Default 1e-6 rad: drift below 1e-6 body lengths per shortcut.
constexpr double kDefaultSmoothingTolerance = 1e-6;

// passes rounds of recursive shortcutting; returns how many shortcuts were kept.
// Once stop() returns true no further shortcut is tried (and one under way is
// abandoned), so the path stays as valid as it was: a planner's time limit
// bounds smoothing too.
int smooth_zpm_path(ZpmPath& path, ZpmSteering& steering, const ZpmSteering::MotionCheck& motion_valid,
                    ompl::RNG& rng, int passes, const std::function<bool()>& stop,
                    double tolerance = kDefaultSmoothingTolerance);

}  // namespace zpm
