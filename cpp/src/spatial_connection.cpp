#include "zpm/spatial_connection.hpp"

#include <algorithm>
#include <stdexcept>
#include <utility>
#include <vector>

#include "zpm/se3.hpp"

namespace zpm {

namespace {

int joint_count(const std::shared_ptr<const SpatialTree>& tree) {
  if (!tree) throw std::invalid_argument("tree must not be null");
  return tree->n_joints();
}

struct TreeScratch final : PerturbationMap::Scratch {
  explicit TreeScratch(const SpatialTree& tree) : data(tree), p(6, tree.n_joints()) {}
  SpatialTreeData data;
  Eigen::Matrix<double, 6, Eigen::Dynamic> p;
};

}  // namespace

SpatialZeroMomentum::SpatialZeroMomentum(std::shared_ptr<const SpatialTree> tree, unsigned components)
    : PerturbationMap(joint_count(tree), 6, components), tree_(std::move(tree)), length_scale_(0.0) {
  std::vector<double> reach(tree_->n_bodies(), 0.0);
  for (int j = 0; j < tree_->n_joints(); ++j) {
    reach[j + 1] = reach[tree_->joint(j).parent] + tree_->joint(j).placement.translation.norm();
    length_scale_ = std::max(length_scale_, reach[j + 1]);
  }
  if (!(length_scale_ > 0.0)) length_scale_ = 1.0;  // joints all at the base's origin: metres
}

std::unique_ptr<PerturbationMap::Scratch> SpatialZeroMomentum::make_scratch() const {
  return std::make_unique<TreeScratch>(*tree_);
}

void SpatialZeroMomentum::selected_rows(const Eigen::Ref<const Eigen::VectorXd>& q, Scratch& scratch,
                                        Eigen::Ref<Eigen::MatrixXd> rows) const {
  check_query(q, rows);
  auto& tree_scratch = static_cast<TreeScratch&>(scratch);
  zero_momentum_map(*tree_, q, tree_scratch.data, tree_scratch.p);
  int r = 0;
  for (int c = 0; c < 6; ++c)
    if (components() & (1u << c)) rows.row(r++) = tree_scratch.p.row(c);
}

double SpatialZeroMomentum::base_displacement(const Eigen::Ref<const RowMatrix>& path) const {
  // 1e-3 rad substeps of the fourth-order integrator: errors near 1e-12.
  const Pose3 moved = integrate_base(*tree_, path, Pose3::identity(), 1e-3).back();
  return moved.translation.norm() / length_scale_ + log(moved).tail<3>().norm();
}

}  // namespace zpm
