/// @file
/// Perturbation maps xi_b = P(theta) theta_dot of a floating-base chain.
///
/// P is 3 x n_joints and maps joint rates to the base body velocity
/// (v_x, v_y, omega) in the base frame. A model also says which base
/// components count as perturbation; the zero-perturbation manifold is the
/// null space of those rows.
///
/// Sizes are checked: a theta, matrix or scratch state of the wrong size throws
/// std::invalid_argument naming the argument (zpm/math/checks.hpp).
#pragma once

#include <Eigen/Core>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "zpm/manifold/metric_connection.hpp"
#include "zpm/manifold/perturbation_map.hpp"
#include "zpm/math/se2.hpp"
#include "zpm/planar/chain.hpp"

namespace zpm {

/// Bit mask of the base components that count as perturbation.
enum Component : unsigned { kX = 1u, kY = 2u, kPsi = 4u, kAllComponents = 7u };

class PerturbationModel : public PerturbationMap {
 public:
  PerturbationModel(const Chain& chain, unsigned components);

  const Chain& chain() const { return chain_; }

  /// The base's group and the kinematic workspace, for integrate_base (manifold/base_integration.hpp).
  using Pose = Pose2;
  using Data = ChainData;
  static constexpr int kTwistSize = 3;
  Data make_data() const { return Data(chain_); }

  /// Writes P(theta) (3 x n_joints) into p. state is scratch of this chain.
  virtual void perturbation_map(const Eigen::Ref<const Eigen::VectorXd>& theta, ChainData& state,
                                Eigen::Ref<Eigen::Matrix3Xd> p) const = 0;

  /// P(theta) and dP/dtheta (3 x n^2, block j dP/dtheta_j). The metric
  /// models give it exact to rounding in O(n^2) (metric_connection.hpp); this
  /// default differences perturbation_map to fourth order. scratch must come
  /// from make_scratch().
  virtual void perturbation_map_derivative(const Eigen::Ref<const Eigen::VectorXd>& theta, Scratch& scratch,
                                           Eigen::Ref<Eigen::Matrix3Xd> p,
                                           Eigen::Ref<Eigen::Matrix3Xd> derivative) const;

  std::unique_ptr<Scratch> make_scratch() const override;
  void selected_rows(const Eigen::Ref<const Eigen::VectorXd>& q, Scratch& scratch,
                     Eigen::Ref<Eigen::MatrixXd> rows) const override;
  void selected_rows_derivative(const Eigen::Ref<const Eigen::VectorXd>& q, Scratch& scratch,
                                Eigen::Ref<Eigen::MatrixXd> rows, Eigen::Ref<Eigen::MatrixXd> derivative) const override;
  /// Distance in body lengths (n_links * link_length) plus |psi|.
  double base_displacement(const Eigen::Ref<const RowMatrix>& path) const override;

 private:
  Chain chain_;
};

/// The perturbation model of a chain whose links carry 3x3 metrics M_i in their body
/// frames at their centres: sum_i A_i^T M_i xi_i = 0 (force balance for drag,
/// zero momentum for inertia) gives
///   P = -(sum_i A_i^T M_i A_i)^-1 (sum_i A_i^T M_i J_i).
/// With W_i = A_i^T M_i A_i (link i's metric moved to the base frame) and
/// J_i = A_i Xi_i (Xi_i holding the base-frame twists of the joints that move
/// link i), column j of the second sum is (sum of W_i over the links that joint
/// j moves) times joint j's twist: one pass over the links, linear in n.
class MetricModel final : public PerturbationModel {
 public:
  /// parameters: the physical constants the metrics were built from, by name
  /// (e.g. drag_ratio), kept so that the model describes itself.
  MetricModel(const Chain& chain, std::vector<Eigen::Matrix3d> metrics, unsigned components,
                   std::map<std::string, double> parameters = {});

  void perturbation_map(const Eigen::Ref<const Eigen::VectorXd>& theta, ChainData& state,
                        Eigen::Ref<Eigen::Matrix3Xd> p) const override;
  void perturbation_map_derivative(const Eigen::Ref<const Eigen::VectorXd>& theta, Scratch& scratch,
                                   Eigen::Ref<Eigen::Matrix3Xd> p, Eigen::Ref<Eigen::Matrix3Xd> derivative) const override;

  const std::vector<Eigen::Matrix3d>& metrics() const { return metrics_; }
  const std::map<std::string, double>& parameters() const { return parameters_; }

 private:
  // P, and with a record what its derivative needs.
  void sweep(const Eigen::Ref<const Eigen::VectorXd>& theta, ChainData& state, Eigen::Ref<Eigen::Matrix3Xd> p,
             MetricSweep<3>* record) const;

  std::vector<Eigen::Matrix3d> metrics_;
  std::map<std::string, double> parameters_;
  JointRelations relations_;
};

/// Resistive-force theory for slender links: M = diag(l, k l, k l^3 / 12),
/// k the ratio of across-body to along-body drag (the drag coefficient cancels).
MetricModel viscous_model(const Chain& chain, double drag_ratio, unsigned components);

/// Zero total momentum of uniform rods, M = diag(m, m, m l^2 / 12) about each
/// centre; the base link's mass and rotational inertia may be set on their own.
MetricModel mechanical_model(const Chain& chain, double link_mass, double base_mass,
                                       double base_inertia, unsigned components);

/// A map supplied by the user as a function theta -> P (3 x n), for systems
/// zpm does not model. It is called once per evaluation, so it is as fast (and
/// as thread-safe) as the function given.
class CallbackModel final : public PerturbationModel {
 public:
  using Function = std::function<void(const Eigen::VectorXd&, Eigen::Matrix3Xd&)>;
  CallbackModel(const Chain& chain, Function function, unsigned components);

  void perturbation_map(const Eigen::Ref<const Eigen::VectorXd>& theta, ChainData& state,
                        Eigen::Ref<Eigen::Matrix3Xd> p) const override;

 private:
  Function function_;
};

/// dP/dtheta: block j (columns j*n..j*n+n-1) of the 3 x n^2 result is
/// dP/dtheta_j (the model's perturbation_map_derivative, with scratch of its own).
void perturbation_map_derivative(const PerturbationModel& model,
                                 const Eigen::Ref<const Eigen::VectorXd>& theta,
                                 Eigen::Ref<Eigen::MatrixXd> derivative);

}  // namespace zpm
