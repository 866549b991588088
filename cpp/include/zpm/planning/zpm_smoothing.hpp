/// @file
/// ZPM smoothing (the paper's Smooth): shortcuts by exact ZPM connections
/// between the ends of a segment of vertices, kept when the connection is
/// valid and shorter than the stretch it replaces; otherwise the segment is
/// split at a random vertex and both halves are tried, until segments are two
/// vertices. A connection longer than the stretch is refused before the
/// connector refines it, and a pair of vertices refused once is not tried
/// again in a later pass, where it would be refused again.
///
/// The paper shortcuts by ZPM steering, which on a non-integrable ZPM
/// practically never lands on the far vertex (its eq. 3); the ZpmConnector
/// lands on it to within its tolerance (1e-10 rad), so a shortcut adds no
/// off-ZPM chord worth counting.
#pragma once

#include <ompl/util/RandomNumbers.h>

#include <Eigen/Core>
#include <functional>
#include <vector>

#include "zpm/manifold/zpm_connector.hpp"

namespace zpm {

/// A path on the ZPM: vertices, and between vertices k and k+1 the dense
/// states arcs[k] (neither end included).
struct ZpmPath {
  std::vector<Eigen::VectorXd> vertices;
  std::vector<std::vector<Eigen::VectorXd>> arcs;

  /// Every state in order: vertices with their arcs between them.
  std::vector<Eigen::VectorXd> dense() const;
  /// Joint-space length of the dense polyline (rad).
  double arc_length() const;
};

/// Joint-space length (rad) of the polyline from, arc..., to.
double polyline_length(const Eigen::VectorXd& from, const std::vector<Eigen::VectorXd>& arc,
                       const Eigen::VectorXd& to);
/// Joint-space length (rad) of the polyline through states[first], ..., states[last].
double polyline_length(const std::vector<Eigen::VectorXd>& states, std::size_t first, std::size_t last);

/// passes rounds of recursive shortcutting; returns how many shortcuts were kept.
/// Once stop() returns true no further shortcut is tried (and one under way is
/// abandoned), so the path stays as valid as it was: a planner's time limit
/// bounds smoothing too.
int smooth_zpm_path(ZpmPath& path, ZpmConnector& connector, const MotionCheck& motion_valid,
                    ompl::RNG& rng, int passes, const std::function<bool()>& stop);

/// One shortcut between two states of the dense path drawn at random, as OMPL's
/// PathSimplifier::shortcutPath draws its ends anywhere along the path, not
/// only at vertices: kept, its ends becoming vertices, when the exact
/// connection is valid and shorter than the stretch it replaces. Returns
/// whether it was kept; an anytime planner calls it while time remains.
bool shortcut_zpm_path(ZpmPath& path, ZpmConnector& connector, const MotionCheck& motion_valid, ompl::RNG& rng,
                       const std::function<bool()>& stop);

}  // namespace zpm
