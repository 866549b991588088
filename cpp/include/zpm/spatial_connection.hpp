// The zero-momentum perturbation map of a spatial tree (spatial_tree.hpp) as
// a PerturbationMap, so that ZPM steering, connections, smoothing and ZPMRRT
// plan for 3D floating-base robots as they do for planar chains.
#pragma once

#include <memory>

#include "zpm/perturbation_map.hpp"
#include "zpm/spatial_tree.hpp"

namespace zpm {

// Bit mask over the six rows (v_x, v_y, v_z, omega_x, omega_y, omega_z) of
// the base's body twist.
enum SpatialComponent : unsigned {
  kVx = 1u, kVy = 2u, kVz = 4u, kOmegaX = 8u, kOmegaY = 16u, kOmegaZ = 32u,
  kTranslation = 7u, kRotation = 56u, kAllSpatialComponents = 63u
};

class SpatialZeroMomentum final : public PerturbationMap {
 public:
  // Throws std::invalid_argument for a null tree or a mask naming no row or
  // one past the six.
  explicit SpatialZeroMomentum(std::shared_ptr<const SpatialTree> tree,
                               unsigned components = kAllSpatialComponents);

  const SpatialTree& tree() const { return *tree_; }
  const std::shared_ptr<const SpatialTree>& tree_pointer() const { return tree_; }
  // The robot's size: the sum of the joint offsets along each body's chain
  // to the root, at its longest (the reach of a serial arm).
  double length_scale() const { return length_scale_; }

  std::unique_ptr<Scratch> make_scratch() const override;
  void selected_rows(const Eigen::Ref<const Eigen::VectorXd>& q, Scratch& scratch,
                     Eigen::Ref<Eigen::MatrixXd> rows) const override;
  // Translation in length_scale() units plus the rotation angle (rad).
  double base_displacement(const Eigen::Ref<const RowMatrix>& path) const override;

 private:
  std::shared_ptr<const SpatialTree> tree_;
  double length_scale_;
};

}  // namespace zpm
