/// @file
/// Steering along the zero-perturbation manifold (the paper's ExtendAlongZPM,
/// without the tree bookkeeping).
///
/// Each step (|d| = dt) is a ZeroPerturbationStep towards the target: a
/// straight joint segment whose executed base motion is zero to fourth order,
/// drift O(dt^5) per step. The plain midpoint step (second order) is the
/// one-point version of its rule.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <memory>

#include "zpm/manifold/perturbation_map.hpp"
#include "zpm/manifold/zero_perturbation_step.hpp"
#include "zpm/math/null_space.hpp"
#include "zpm/math/range.hpp"
#include "zpm/math/types.hpp"

namespace zpm {

class ShapeValidity;

/// Allowed steps and arcs, for steering and for ZPM-RRT's dt and max_extension.
/// The drift per radian of arc grows as dt^4: 600 times from 0.1 to 0.5 rad.
inline constexpr ParameterRange kStepSizeRange{0.005, 0.005, 0.5};
inline constexpr ParameterRange kMaxArcRange{0.1, 0.1, 100.0};

struct SteeringSettings {
  double dt = 0.1;                   ///< step length in joint space (rad), within kStepSizeRange
  double max_arc = 10.0;             ///< cap on one extension's arc length (rad), within kMaxArcRange
  int max_iterations = 12;           ///< fixed-point iterations allowed per step
  double residual_tolerance = 1e-10; ///< |S_mean d| / |d| at which a step is accepted
  double rank_tolerance = kDefaultRankTolerance;

  /// The ranges of the settings without one above, declared once: check() and the bindings read them.
  static constexpr ParameterRange kMaxIterations{1, 1, 1000}, kResidualTolerance{1e-16, 1e-13, 1e-6};
  /// Throws std::invalid_argument naming the first setting outside its range.
  void check() const;
};

/// Why an extension stopped.
enum class SteeringStop {
  kReached,      ///< within the target tolerance of the target
  kNoProgress,   ///< a step no longer approaches the target (delta is perpendicular to the ZPM)
  kInvalid,      ///< the next step would collide or leave the joint limits
  kArcLimit,     ///< max_arc travelled
  kInterrupted,  ///< the caller asked to stop
};

struct SteeringResult {
  SteeringStop stop;
  double arc_length;
  int steps;
};

class ZpmSteering {
 public:
  /// Called after each accepted step with the new shape; return false to stop.
  using StepCallback = std::function<bool(const Eigen::VectorXd& shape)>;

  /// Throws std::invalid_argument naming dt or max_arc if out of range.
  ZpmSteering(std::shared_ptr<const PerturbationMap> model, const SteeringSettings& settings);

  const SteeringSettings& settings() const { return settings_; }
  const PerturbationMap& model() const { return *model_; }

  /// One zero-perturbation step from current towards target, written to step
  /// (length dt, or |target - current| if shorter). Returns false if the ZPM
  /// offers no direction towards the target or the step does not converge.
  bool step(const Eigen::VectorXd& current, const Eigen::VectorXd& target, Eigen::VectorXd& step_out);

  /// step and extend throw std::invalid_argument naming current or target if
  /// they are not n_joints long.
  /// Steers current towards target until one of SteeringStop happens; current
  /// is updated in place. The last step ends within target_tolerance of target
  /// when the projection of the remaining gap onto the ZPM is the whole gap.
  SteeringResult extend(Eigen::VectorXd& current, const Eigen::VectorXd& target, double target_tolerance,
                        const MotionCheck& motion_valid, const StepCallback& on_step);

 private:
  std::shared_ptr<const PerturbationMap> model_;
  SteeringSettings settings_;
  ZeroPerturbationStep zero_step_;
  Eigen::VectorXd delta_, next_, gap_, from_;
};

const char* to_string(SteeringStop stop);

struct SteeredPath {
  RowMatrix states;  ///< from the start shape (row 0) to where steering stopped
  SteeringResult result;
};

/// One extension from `from` towards `target`, every state recorded; motions
/// are checked against world unless it is null.
SteeredPath steer(std::shared_ptr<const PerturbationMap> model, const ShapeValidity* world,
                  const Eigen::VectorXd& from, const Eigen::VectorXd& target, const SteeringSettings& settings,
                  double target_tolerance);

}  // namespace zpm
