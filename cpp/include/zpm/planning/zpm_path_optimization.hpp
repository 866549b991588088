/// @file
/// Shortening a path on the ZPM as a whole, where shortcuts no longer help:
/// between distant states of a planner's path the connector's curves are
/// longer than the path itself (tuning notes), yet shorter horizontal curves
/// lie near it. Sequential quadratic programming moves the path's dense
/// states x_0 .. x_K (ends fixed) to minimise the energy sum |x_k+1 - x_k|^2
/// (at a fixed number of states its minimisers are shortest curves at
/// constant speed) plus a penalty on clearance below a margin, subject to the
/// midpoint rule's horizontality P((x_k + x_k+1) / 2) (x_k+1 - x_k) = 0 on
/// every segment; a step is kept only if the l1 merit falls and every segment
/// stays valid. The midpoint rule holds the base to first order only, so the
/// optimised states are then made exact again: ZPM steering towards every
/// few of them, and one exact connection to the end.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <memory>

#include "zpm/manifold/perturbation_map.hpp"
#include "zpm/manifold/zpm_connector.hpp"
#include "zpm/math/range.hpp"
#include "zpm/planning/zpm_smoothing.hpp"

namespace zpm {

struct PathOptimizationSettings {
  int iterations = 40;             ///< SQP iterations at most
  double clearance_margin = 0.02;  ///< clearance (the world's units) below which a state is pushed away
  double clearance_weight = 1e3;   ///< weight of the squared shortfall below the margin
  double rebuild_step = 0.05;      ///< ZPM steering step (rad) of the exact rebuild
  int rebuild_stride = 1;          ///< the rebuild steers towards every rebuild_stride-th optimised state

  static constexpr ParameterRange kIterations{1, 1, 10000}, kClearanceMargin{0.0, 0.01, 1.0},
      kClearanceWeight{0.0, 100.0, 1e9}, kRebuildStride{1, 1, 100};
  /// Throws std::invalid_argument naming the first setting outside its range.
  void check() const;
};

/// What optimize_zpm_path did.
struct PathOptimization {
  bool replaced = false;      ///< whether the path was replaced (the rebuilt path valid and shorter)
  int iterations = 0;         ///< SQP steps kept
  double optimised_arc = 0.0; ///< arc (rad) of the optimised states, before they were made exact
  double arc = 0.0;           ///< arc (rad) of the path as it is now
};

/// A shape's clearance from collision (ShapeValidity::clearance or OMPL's StateValidityChecker::clearance).
using ClearanceFunction = std::function<double(const Eigen::VectorXd& shape)>;

/// Shortens path (on the ZPM of model, valid under motion_valid) as a whole;
/// it is replaced only by a valid exact path shorter by at least a
/// nanoradian, its ends unchanged. Once stop() returns true the optimisation
/// ends and the path is left as it was.
PathOptimization optimize_zpm_path(ZpmPath& path, std::shared_ptr<const PerturbationMap> model,
                                   ZpmConnector& connector, const MotionCheck& motion_valid,
                                   const ClearanceFunction& clearance, const PathOptimizationSettings& settings,
                                   const std::function<bool()>& stop);

}  // namespace zpm
