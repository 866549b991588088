/// @file
/// Landing on a task's goal region along the zero-perturbation manifold:
/// horizontal steering that reduces the task's residual, theta' = N (J N)^+ r
/// (N an orthonormal ZPM basis, J the task's Jacobian: the reaction null
/// space of Nenchev's reactionless manipulation), each step a
/// ZeroPerturbationStep of length dt at most.
///
/// Where J N has full row rank the hand reaches its target with no loop, the
/// Gauss-Newton steps converging quadratically at the end; where it does not
/// (more task rows than ZPM directions, or a singular shape), the residual
/// stalls in what J N cannot reach and landing stops without progress: the
/// planner then joins a goal shape by an exact connection instead.
#pragma once

#include <Eigen/Core>
#include <Eigen/SVD>
#include <memory>

#include "zpm/manifold/perturbation_map.hpp"
#include "zpm/manifold/task_map.hpp"
#include "zpm/manifold/zero_perturbation_step.hpp"
#include "zpm/manifold/zpm_steering.hpp"
#include "zpm/math/types.hpp"

namespace zpm {

class ShapeValidity;

/// A landing stops without progress once this many steps in a row have not
/// lowered the task error below its least so far.
inline constexpr int kLandingPatience = 20;

class TaskLanding {
 public:
  /// Throws std::invalid_argument for a null model or task, joint counts that
  /// differ, or settings out of range (SteeringSettings::check).
  TaskLanding(std::shared_ptr<const PerturbationMap> model, std::shared_ptr<const TaskMap> task,
              const SteeringSettings& settings);

  const TaskMap& task() const { return *task_; }

  /// Steers current onto the goal region until one of SteeringStop happens
  /// (kReached: task error at most 1); current is updated in place, on_step
  /// called after each step as ZpmSteering::extend does.
  SteeringResult land(Eigen::VectorXd& current, const MotionCheck& motion_valid,
                      const ZpmSteering::StepCallback& on_step);

  /// The task error (TaskMap::error) at q.
  double error(const Eigen::Ref<const Eigen::VectorXd>& q);

  /// Singular values, descending, of J N at q (J unscaled, N an orthonormal
  /// basis of the ZPM there): the task's reach on the ZPM.
  Eigen::VectorXd reach(const Eigen::Ref<const Eigen::VectorXd>& q);

 private:
  /// The Gauss-Newton step u = N (J N)^+ r on the rows scaled by their tolerances; false where it vanishes.
  bool gauss_newton(const Eigen::VectorXd& q, Eigen::VectorXd& u);
  void evaluate(const Eigen::Ref<const Eigen::VectorXd>& q);

  std::shared_ptr<const PerturbationMap> model_;
  std::shared_ptr<const TaskMap> task_;
  SteeringSettings settings_;
  ZeroPerturbationStep zero_step_;
  std::unique_ptr<PerturbationMap::Scratch> map_scratch_;
  std::unique_ptr<TaskMap::Scratch> task_scratch_;
  Eigen::MatrixXd rows_, basis_, jacobian_, reduced_;
  Eigen::VectorXd residual_, u_, d_, from_;
  Eigen::JacobiSVD<Eigen::MatrixXd> svd_;
};

struct TaskLandingPath {
  RowMatrix states;  ///< from the start shape (row 0) to where landing stopped
  SteeringResult result;
  double error;      ///< the task error (TaskMap::error) at the last state
};

/// One landing from `from`, every state recorded; motions are checked against world unless it is null.
TaskLandingPath land_on_task(std::shared_ptr<const PerturbationMap> model, std::shared_ptr<const TaskMap> task,
                             const ShapeValidity* world, const Eigen::VectorXd& from, const SteeringSettings& settings);

}  // namespace zpm
