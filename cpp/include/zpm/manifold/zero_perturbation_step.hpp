/// @file
/// The fourth-order zero-perturbation step shared by ZPM steering and the ZPM
/// connector.
///
/// A step d is a straight joint segment c -> c + d whose executed base motion
/// vanishes to fourth order: d lies in the null space of the selected rows of
/// (P(c + g1 d) + P(c + g2 d)) / 2 at the two Gauss points
/// g1,2 = 1/2 -+ sqrt(3)/6. Zero mean twist over the two Gauss points kills
/// the fourth-order Magnus step entirely (the bracket term [xi_1, -xi_1]
/// vanishes too), so the drift of a step is O(|d|^5) plus the residual
/// |S_mean d|, which must fall below residual_tolerance * |d|: a step whose
/// fixed-point iteration does not converge (the control nearly perpendicular
/// to the ZPM, where the projected direction is ill-conditioned) is refused,
/// never taken imprecisely.
#pragma once

#include <Eigen/Core>
#include <memory>

#include "zpm/manifold/perturbation_map.hpp"
#include "zpm/math/null_space.hpp"

namespace zpm {

class ZeroPerturbationStep {
 public:
  ZeroPerturbationStep(std::shared_ptr<const PerturbationMap> model, int max_iterations,
                       double residual_tolerance, double rank_tolerance);

  /// out = the projection of u onto the ZPM at shape. Returns false when it is
  /// at rounding level of u (u perpendicular to the ZPM).
  bool project(const Eigen::Ref<const Eigen::VectorXd>& shape, const Eigen::Ref<const Eigen::VectorXd>& u,
               Eigen::Ref<Eigen::VectorXd> out);

  /// At shape: the n x n orthogonal projector N onto the ZPM, and the
  /// derivative d(N u)/dshape (n x n). Where the selected rows S of P have a
  /// well-conditioned Gram matrix, exactly from dS (the map's
  /// selected_rows_derivative): column j is -N dS_j^T w - S^T G^-1 dS_j N u
  /// with G = S S^T, w = G^-1 S u. Elsewhere (near a singularity of the ZPM)
  /// N from the SVD and the derivative by forward differences of projections.
  void projection_jacobian(const Eigen::Ref<const Eigen::VectorXd>& shape, const Eigen::Ref<const Eigen::VectorXd>& u,
                           Eigen::Ref<Eigen::MatrixXd> projector, Eigen::Ref<Eigen::MatrixXd> derivative);

  /// The step d from current with S_mean(current, d) d = 0 along the control u:
  /// d is the projection of u onto the null space of S_mean, rescaled to
  /// `length` when length > 0 (steering: a fixed step towards a target) and
  /// left as projected otherwise (shooting: the control sets the speed).
  /// Found by fixed-point iteration from the projection at current, or with
  /// the rows warm (r x n) if given: the mean rows of a nearby step, which
  /// cut the iterations when a curve is integrated again after a small
  /// change. The iteration is accelerated by Anderson mixing over the last
  /// kAndersonMemory iterates; the result is accepted by the same residual
  /// test as a plain iteration's. Returns false if the ZPM offers no
  /// direction along u or the iteration does not converge within
  /// max_iterations; d is then unspecified.
  /// Throws std::invalid_argument naming current, u or d if not n_joints long.
  bool solve(const Eigen::Ref<const Eigen::VectorXd>& current, const Eigen::Ref<const Eigen::VectorXd>& u,
             double length, Eigen::Ref<Eigen::VectorXd> d,
             const Eigen::Ref<const Eigen::MatrixXd>* warm = nullptr);

  /// The mean rows (r x n) of the last step solve() accepted.
  const Eigen::MatrixXd& last_mean_rows() const { return rows_; }

  /// The residual test of the steps solved from now on (positive and finite,
  /// else std::invalid_argument naming residual_tolerance).
  void set_residual_tolerance(double residual_tolerance);
  double residual_tolerance() const { return residual_tolerance_; }

 private:
  /// Anderson mixing over this many past iterates: longer memories gain
  /// almost nothing more (docs/performance/tuning.md).
  static constexpr int kAndersonMemory = 2;
  using Gram = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kAndersonMemory, kAndersonMemory>;
  using GramVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kAndersonMemory, 1>;

  /// d = the next iterate from d, the last one, and image_ = G(d).
  void accelerate(Eigen::Ref<Eigen::VectorXd> d, double length);

  /// rows_ = the selected rows of P averaged over the Gauss points of current -> current + d.
  void mean_rows(const Eigen::Ref<const Eigen::VectorXd>& current, const Eigen::Ref<const Eigen::VectorXd>& d);

  std::shared_ptr<const PerturbationMap> model_;
  int max_iterations_;
  double residual_tolerance_;
  std::unique_ptr<PerturbationMap::Scratch> scratch_;
  NullSpaceProjector projector_;
  Eigen::MatrixXd rows_, rows_second_;  ///< selected rows of P; rows_second_ at the second Gauss point
  Eigen::VectorXd probe_, direction_, unit_;
  /// projection_jacobian: dS (r x n^2), G^-1 S (r x n), dS_j^T w by column (n x n), dS_j N u (r x n).
  Eigen::MatrixXd row_derivative_, gram_rows_, lifted_, moved_;
  NullSpaceProjector::Small inverse_gram_;
  /// Anderson mixing: the image G(d) and residual G(d) - d of the last
  /// iterate and of the one before, and the ring of their changes (n x memory).
  Eigen::VectorXd image_, residual_, previous_image_, previous_residual_;
  Eigen::MatrixXd residual_changes_, image_changes_;
  int stored_ = 0, slot_ = 0;  ///< changes in the ring, and the column the next one goes to
  bool has_previous_ = false;
};

}  // namespace zpm
