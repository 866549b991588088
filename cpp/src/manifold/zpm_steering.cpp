#include "zpm/manifold/zpm_steering.hpp"
#include "zpm/math/checks.hpp"

#include "zpm/manifold/shape_validity.hpp"

#include <cmath>
#include <stdexcept>
#include <utility>

namespace zpm {

void SteeringSettings::check() const {
  kStepSizeRange.check("dt", dt);
  kMaxArcRange.check("max_arc", max_arc);
  kMaxIterations.check("max_iterations", max_iterations);
  kResidualTolerance.check("residual_tolerance", residual_tolerance);
  kRankToleranceRange.check("rank_tolerance", rank_tolerance);
}

ZpmSteering::ZpmSteering(std::shared_ptr<const PerturbationMap> model, const SteeringSettings& settings)
    : model_(std::move(model)),
      settings_(checked(settings)),
      zero_step_(model_, settings.max_iterations, settings.residual_tolerance, settings.rank_tolerance) {
  const int n = model_->n_joints();
  delta_.resize(n);
  next_.resize(n);
  gap_.resize(n);
  from_.resize(n);
}

bool ZpmSteering::step(const Eigen::VectorXd& current, const Eigen::VectorXd& target, Eigen::VectorXd& step_out) {
  require_size("target", target.size(), current.size());
  delta_ = target - current;
  step_out.resize(delta_.size());
  const double length = std::min(settings_.dt, delta_.norm());
  return length > 0.0 && zero_step_.solve(current, delta_, length, step_out);
}

SteeringResult ZpmSteering::extend(Eigen::VectorXd& current, const Eigen::VectorXd& target, double target_tolerance,
                                   const MotionCheck& motion_valid, const StepCallback& on_step) {
  require_size("current", current.size(), model_->n_joints());
  require_size("target", target.size(), model_->n_joints());
  SteeringResult result{SteeringStop::kReached, 0.0, 0};
  Eigen::VectorXd& d = next_;
  Eigen::VectorXd& gap = gap_;
  while (true) {
    gap = target - current;
    if (gap.norm() <= target_tolerance) return result.stop = SteeringStop::kReached, result;
    if (result.arc_length >= settings_.max_arc) return result.stop = SteeringStop::kArcLimit, result;
    // A step that does not shorten the gap (|gap - d| >= |gap|) is no progress:
    // the literal "delta perpendicular to the ZPM" test almost never fires.
    if (!step(current, target, d) || d.dot(gap) <= 0.5 * d.squaredNorm())
      return result.stop = SteeringStop::kNoProgress, result;
    from_ = current;
    current += d;
    if (!motion_valid(from_, current)) {
      current = from_;
      return result.stop = SteeringStop::kInvalid, result;
    }
    result.arc_length += d.norm();
    ++result.steps;
    if (on_step && !on_step(current)) return result.stop = SteeringStop::kInterrupted, result;
  }
}

const char* to_string(SteeringStop stop) {
  switch (stop) {
    case SteeringStop::kReached: return "reached";
    case SteeringStop::kNoProgress: return "no progress";
    case SteeringStop::kInvalid: return "invalid";
    case SteeringStop::kArcLimit: return "arc limit";
    case SteeringStop::kInterrupted: return "interrupted";
  }
  return "unknown";
}

SteeredPath steer(std::shared_ptr<const PerturbationMap> model, const ShapeValidity* world,
                  const Eigen::VectorXd& from, const Eigen::VectorXd& target, const SteeringSettings& settings,
                  double target_tolerance) {
  const int n = model->n_joints();
  if (from.size() != n) throw std::invalid_argument("from must have n_joints entries");
  if (target.size() != n) throw std::invalid_argument("target must have n_joints entries");
  ZpmSteering steering(std::move(model), settings);
  std::vector<Eigen::VectorXd> states{from};
  Eigen::VectorXd current = from;
  SteeredPath out;
  out.result = steering.extend(current, target, target_tolerance, motion_check(world), [&](const Eigen::VectorXd& shape) {
    states.push_back(shape);
    return true;
  });
  out.states = stack_rows(states);
  return out;
}

}  // namespace zpm
