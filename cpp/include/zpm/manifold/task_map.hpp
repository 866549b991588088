/// @file
/// A task on the robot's shape, the planner's third interface: where the
/// user wants a body (a hand at a point, a gripper at a pose), as residual
/// rows r(q) that vanish on the goal region, and their Jacobian.
///
/// The residual is measured in the world frame with the base where a plan on
/// the ZPM holds it (planar chains and swimmers: at its pose; zero-momentum
/// robots that hold their attitude: translated by the shift of the centre of
/// mass, the virtual manipulator). Its Jacobian J is that of the task's
/// kinematics, J = -dr/dq, so that J d = r is the Gauss-Newton step onto the
/// region. The rows come in groups (a position, an orientation), each with
/// its own tolerance on its Euclidean norm.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <vector>

namespace zpm {

/// Rows first .. first + size - 1 of a task, reached when their norm is at most tolerance.
struct TaskRows {
  int first = 0;
  int size = 0;
  double tolerance = 1e-9;
};

class TaskMap {
 public:
  /// Per-query workspace of a task, made by make_scratch() and sized once.
  class Scratch {
   public:
    virtual ~Scratch() = default;
  };

  /// Throws std::invalid_argument unless n_joints >= 1 and groups cover rows
  /// 0 .. n_rows - 1 in order, each of at least one row, with tolerances in (0, 1).
  TaskMap(int n_joints, std::vector<TaskRows> groups);
  virtual ~TaskMap() = default;

  int n_joints() const { return n_joints_; }
  int n_rows() const { return n_rows_; }
  const std::vector<TaskRows>& groups() const { return groups_; }

  virtual std::unique_ptr<Scratch> make_scratch() const = 0;

  /// residual (n_rows): the target less the task's kinematics at q, in the
  /// world frame; jacobian (n_rows x n_joints): the kinematics' derivative.
  virtual void evaluate(const Eigen::Ref<const Eigen::VectorXd>& q, Scratch& scratch,
                        Eigen::Ref<Eigen::VectorXd> residual, Eigen::Ref<Eigen::MatrixXd> jacobian) const = 0;

  /// max over the groups of |residual rows| / tolerance: at most 1 on the goal region.
  double error(const Eigen::Ref<const Eigen::VectorXd>& residual) const;
  /// Every group of rows divided by its tolerance (rows of equal weight for least squares): a residual, or
  /// the rows of a Jacobian.
  void scale(Eigen::Ref<Eigen::MatrixXd> rows) const;

 private:
  int n_joints_, n_rows_;
  std::vector<TaskRows> groups_;
};

}  // namespace zpm
