/// @file
/// Perturbation maps of spatial trees (spatial_tree.hpp) as PerturbationMaps,
/// so that ZPM steering, connections, smoothing and ZPMRRT plan for 3D
/// floating-base robots as they do for planar chains: zero momentum (URDF
/// robots, free-flying arms) and resistive-force theory (3D swimmers).
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "zpm/manifold/perturbation_map.hpp"
#include "zpm/math/se3.hpp"
#include "zpm/spatial/spatial_tree.hpp"

namespace zpm {

/// Bit mask over the six rows (v_x, v_y, v_z, omega_x, omega_y, omega_z) of
/// the base's body twist.
enum SpatialComponent : unsigned {
  kVx = 1u, kVy = 2u, kVz = 4u, kOmegaX = 8u, kOmegaY = 16u, kOmegaZ = 32u,
  kTranslation = 7u, kRotation = 56u, kAllSpatialComponents = 63u
};

class SpatialModel final : public PerturbationMap {
 public:
  /// metrics: one symmetric positive semi-definite 6x6 per body, in its frame
  /// about its origin (see metric_model_map); parameters: the physical
  /// constants they were built from, by name. Throws std::invalid_argument for
  /// a null tree, metrics not one per body or not symmetric positive
  /// semi-definite, or a mask naming no row or one past the six.
  SpatialModel(std::shared_ptr<const SpatialTree> tree, std::vector<Matrix6> metrics, unsigned components,
                    std::map<std::string, double> parameters = {});

  const SpatialTree& tree() const { return *tree_; }
  const std::vector<Matrix6>& metrics() const { return metrics_; }
  const std::map<std::string, double>& parameters() const { return parameters_; }
  /// The robot's size: the sum of the joint offsets along each body's chain
  /// to the root, at its longest (the reach of a serial arm).
  double length_scale() const { return length_scale_; }

  /// The base's group and the kinematic workspace, for integrate_base (manifold/base_integration.hpp).
  using Pose = Pose3;
  using Data = SpatialTreeData;
  static constexpr int kTwistSize = 6;
  Data make_data() const { return Data(*tree_); }

  /// The whole P(q), 6 x n_joints (every row, selected or not).
  void perturbation_map(const Eigen::Ref<const Eigen::VectorXd>& q, SpatialTreeData& data,
                        Eigen::Ref<Eigen::Matrix<double, 6, Eigen::Dynamic>> p) const;

  /// P(q) and dP/dq (6 x n^2, block j dP/dq_j), exact to rounding, O(n^2)
  /// (metric_connection.hpp). scratch must come from make_scratch().
  void perturbation_map_derivative(const Eigen::Ref<const Eigen::VectorXd>& q, Scratch& scratch,
                                   Eigen::Ref<Eigen::Matrix<double, 6, Eigen::Dynamic>> p,
                                   Eigen::Ref<Eigen::Matrix<double, 6, Eigen::Dynamic>> derivative) const;

  std::unique_ptr<Scratch> make_scratch() const override;
  void selected_rows(const Eigen::Ref<const Eigen::VectorXd>& q, Scratch& scratch,
                     Eigen::Ref<Eigen::MatrixXd> rows) const override;
  void selected_rows_derivative(const Eigen::Ref<const Eigen::VectorXd>& q, Scratch& scratch,
                                Eigen::Ref<Eigen::MatrixXd> rows, Eigen::Ref<Eigen::MatrixXd> derivative) const override;
  /// Translation in length_scale() units plus the rotation angle (rad).
  double base_displacement(const Eigen::Ref<const RowMatrix>& path) const override;

 private:
  // P by the inertia sweep or the general metric sweep, and with a record what its derivative needs.
  void sweep(const Eigen::Ref<const Eigen::VectorXd>& q, SpatialTreeData& data,
             Eigen::Ref<Eigen::Matrix<double, 6, Eigen::Dynamic>> p, MetricSweep<6>* record) const;

  std::shared_ptr<const SpatialTree> tree_;
  std::vector<Matrix6> metrics_;
  std::map<std::string, double> parameters_;
  double length_scale_;
  bool inertial_;  ///< the metrics are the bodies' inertias: zero_momentum_map's sweep
  JointRelations relations_;
};

/// Zero total momentum: the metrics are the bodies' spatial inertias.
SpatialModel spatial_zero_momentum(std::shared_ptr<const SpatialTree> tree,
                                        unsigned components = kAllSpatialComponents);

/// Resistive-force theory for slender rods, the 3D form of viscous_model:
/// body i is a straight rod of length lengths[i] along its x axis from its
/// origin, drag per unit length 1 along the rod and drag_ratio across it (the
/// drag coefficient cancels), so about the rod's centre the metric is
/// diag(l, k l, k l, s, k l^3 / 12, k l^3 / 12). Spin about the rod's own axis,
/// which resistive-force theory leaves free, is resisted as for a cylinder of
/// the given radius, s = k radius^2 l: without it a straight chain could spin
/// about its line at no cost (a singular drag matrix). Throws
/// std::invalid_argument for lengths not one per body or not positive, or
/// drag_ratio or radius not positive.
SpatialModel spatial_viscous_rods(std::shared_ptr<const SpatialTree> tree, const std::vector<double>& lengths,
                                       double drag_ratio, double radius,
                                       unsigned components = kAllSpatialComponents);


}  // namespace zpm
