/// @file
/// What ZPM planning needs of a floating-base system, whatever its base's
/// dimension: the rows of the perturbation map P(q) (xi_b = P(q) q_dot) that
/// count as perturbation, and a size of the base's displacement along a path.
///
/// Planar chains (SE(2), P 3 x n, perturbation_model.hpp) and spatial trees (SE(3),
/// P 6 x n, spatial_model.hpp) implement it; the zero-perturbation step,
/// steering, the connector, smoothing and ZPMRRT see nothing else, so none of
/// them knows a row count.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <memory>

#include "zpm/math/types.hpp"

namespace zpm {

class PerturbationMap {
 public:
  /// Per-query scratch of one map's evaluations; one per thread.
  class Scratch {
   public:
    virtual ~Scratch() = default;
  };

  /// n_rows: the base's dimension (3 or 6); selected: bit mask over those
  /// rows of the ones that count as perturbation (at least one).
  PerturbationMap(int n_joints, int n_rows, unsigned selected);
  virtual ~PerturbationMap() = default;

  int n_joints() const { return n_joints_; }
  int n_rows() const { return n_rows_; }
  unsigned components() const { return components_; }
  int n_selected() const { return n_selected_; }

  virtual std::unique_ptr<Scratch> make_scratch() const = 0;

  /// Copies the selected rows of full (n_rows x m: P, or dP/dq's blocks) into
  /// rows (n_selected x m), in row order.
  void select_rows(const Eigen::Ref<const Eigen::MatrixXd>& full, Eigen::Ref<Eigen::MatrixXd> rows) const;

  /// Writes the selected rows of P(q) (n_selected x n_joints) into rows, in
  /// row order. scratch must come from this map's make_scratch().
  virtual void selected_rows(const Eigen::Ref<const Eigen::VectorXd>& q, Scratch& scratch,
                             Eigen::Ref<Eigen::MatrixXd> rows) const = 0;

  /// The selected rows of P(q) into rows, and of dP/dq_j into block j
  /// (columns j n .. j n + n - 1) of derivative (n_selected x n^2). The
  /// metric models give it exact to rounding in O(n^2); this default, for maps
  /// given as functions, differences selected_rows (fourth_order_difference).
  virtual void selected_rows_derivative(const Eigen::Ref<const Eigen::VectorXd>& q, Scratch& scratch,
                                        Eigen::Ref<Eigen::MatrixXd> rows, Eigen::Ref<Eigen::MatrixXd> derivative) const;

  /// How far the base moves along the piecewise-linear joint path (k x n)
  /// from rest at the identity, integrated to well below 1e-6: its final
  /// translation in the model's length scale plus its rotation angle in rad.
  /// Ranks candidate motions (ZPMRRT's hop), so only its order matters.
  virtual double base_displacement(const Eigen::Ref<const RowMatrix>& path) const = 0;

 protected:
  /// Throws std::invalid_argument naming q or rows if not of this map's sizes.
  void check_query(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::MatrixXd>& rows) const;
  /// check_query, and derivative must be n_selected x n^2.
  void check_derivative_query(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::MatrixXd>& rows,
                              const Eigen::Ref<const Eigen::MatrixXd>& derivative) const;

 private:
  int n_joints_, n_rows_;
  unsigned components_;
  int n_selected_;
};

/// d value(q)/dq_j into block j (columns j m .. j m + m - 1) of derivative
/// for value(q, out) writing an r x m matrix, by fourth-order central
/// differences of step 1e-3 rad: truncation (~h^4) and rounding (~eps/h) near
/// 1e-13 relative for maps as smooth as the metric models.
void fourth_order_difference(const std::function<void(const Eigen::VectorXd&, Eigen::Ref<Eigen::MatrixXd>)>& value,
                             const Eigen::Ref<const Eigen::VectorXd>& q, Eigen::Ref<Eigen::MatrixXd> derivative);

/// Median seconds per selected_rows() evaluation at q over `batches` batches of
/// `calls`: how fast this machine evaluates P, recorded beside every result
/// (P at 13 links compares machines, whose speeds differ by up to 2x).
double time_selected_rows(const PerturbationMap& map, const Eigen::Ref<const Eigen::VectorXd>& q, int calls,
                          int batches);

}  // namespace zpm
