#include "zpm/manifold/task_landing.hpp"

#include <stdexcept>

#include "zpm/manifold/shape_validity.hpp"
#include "zpm/math/checks.hpp"
#include "zpm/math/null_space.hpp"

namespace zpm {

namespace {

std::shared_ptr<const PerturbationMap> matched(std::shared_ptr<const PerturbationMap> model,
                                               const std::shared_ptr<const TaskMap>& task) {
  if (!model) throw std::invalid_argument("model must not be null");
  if (!task) throw std::invalid_argument("task must not be null");
  if (task->n_joints() != model->n_joints())
    throw std::invalid_argument("the task has " + std::to_string(task->n_joints()) + " joints, the model " +
                                std::to_string(model->n_joints()));
  return model;
}

}  // namespace

TaskLanding::TaskLanding(std::shared_ptr<const PerturbationMap> model, std::shared_ptr<const TaskMap> task,
                         const SteeringSettings& settings)
    : model_(matched(std::move(model), task)),
      task_(std::move(task)),
      settings_(checked(settings)),
      zero_step_(model_, settings.max_iterations, settings.residual_tolerance, settings.rank_tolerance),
      map_scratch_(model_->make_scratch()),
      task_scratch_(task_->make_scratch()) {
  const int n = model_->n_joints();
  rows_.resize(model_->n_selected(), n);
  jacobian_.resize(task_->n_rows(), n);
  residual_.resize(task_->n_rows());
  u_.resize(n);
  d_.resize(n);
  from_.resize(n);
}

void TaskLanding::evaluate(const Eigen::Ref<const Eigen::VectorXd>& q) {
  task_->evaluate(q, *task_scratch_, residual_, jacobian_);
}

double TaskLanding::error(const Eigen::Ref<const Eigen::VectorXd>& q) {
  require_size("q", q.size(), model_->n_joints());
  evaluate(q);
  return task_->error(residual_);
}

Eigen::VectorXd TaskLanding::reach(const Eigen::Ref<const Eigen::VectorXd>& q) {
  require_size("q", q.size(), model_->n_joints());
  evaluate(q);
  model_->selected_rows(q, *map_scratch_, rows_);
  null_space_basis(rows_, settings_.rank_tolerance, basis_);
  if (basis_.cols() == 0) return Eigen::VectorXd();
  reduced_.noalias() = jacobian_ * basis_;
  return reduced_.jacobiSvd().singularValues();
}

bool TaskLanding::gauss_newton(const Eigen::VectorXd& q, Eigen::VectorXd& u) {
  model_->selected_rows(q, *map_scratch_, rows_);
  null_space_basis(rows_, settings_.rank_tolerance, basis_);
  if (basis_.cols() == 0) return false;
  // Each group of rows weighs by its tolerance: a position in metres and an angle in radians count alike
  // once both are in units of what reaching them means.
  task_->scale(jacobian_);
  task_->scale(residual_);
  reduced_.noalias() = jacobian_ * basis_;
  svd_.compute(reduced_, Eigen::ComputeThinU | Eigen::ComputeThinV);
  svd_.setThreshold(settings_.rank_tolerance);  // directions J N does not reach are left out, not amplified
  u.noalias() = basis_ * svd_.solve(residual_);
  return u.allFinite() && u.norm() > 0.0;
}

SteeringResult TaskLanding::land(Eigen::VectorXd& current, const MotionCheck& motion_valid,
                                 const ZpmSteering::StepCallback& on_step) {
  require_size("current", current.size(), model_->n_joints());
  SteeringResult result{SteeringStop::kReached, 0.0, 0};
  double least = std::numeric_limits<double>::infinity();
  int stalled = 0;
  while (true) {
    evaluate(current);
    const double error = task_->error(residual_);
    if (error <= 1.0) return result.stop = SteeringStop::kReached, result;
    if (error < least)
      least = error, stalled = 0;
    else if (++stalled >= kLandingPatience)
      return result.stop = SteeringStop::kNoProgress, result;
    if (result.arc_length >= settings_.max_arc) return result.stop = SteeringStop::kArcLimit, result;
    if (!gauss_newton(current, u_)) return result.stop = SteeringStop::kNoProgress, result;
    if (!zero_step_.solve(current, u_, std::min(settings_.dt, u_.norm()), d_))
      return result.stop = SteeringStop::kNoProgress, result;
    from_ = current;
    current += d_;
    if (!motion_valid(from_, current)) {
      current = from_;
      return result.stop = SteeringStop::kInvalid, result;
    }
    result.arc_length += d_.norm();
    ++result.steps;
    if (on_step && !on_step(current)) return result.stop = SteeringStop::kInterrupted, result;
  }
}

TaskLandingPath land_on_task(std::shared_ptr<const PerturbationMap> model, std::shared_ptr<const TaskMap> task,
                             const ShapeValidity* world, const Eigen::VectorXd& from, const SteeringSettings& settings) {
  TaskLanding landing(std::move(model), std::move(task), settings);
  require_size("from", from.size(), landing.task().n_joints());
  std::vector<Eigen::VectorXd> states{from};
  Eigen::VectorXd current = from;
  TaskLandingPath out;
  out.result = landing.land(current, motion_check(world), [&](const Eigen::VectorXd& shape) {
    states.push_back(shape);
    return true;
  });
  out.error = landing.error(current);
  out.states = stack_rows(states);
  return out;
}

}  // namespace zpm
