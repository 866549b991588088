#include "zpm/spatial/spatial_model.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "zpm/manifold/base_integration.hpp"
#include "zpm/math/checks.hpp"
#include "zpm/math/substeps.hpp"

namespace zpm {

namespace {

int joint_count(const std::shared_ptr<const SpatialTree>& tree) {
  if (!tree) throw std::invalid_argument("tree must not be null");
  return tree->n_joints();
}

struct TreeScratch final : PerturbationMap::Scratch {
  explicit TreeScratch(const SpatialTree& tree)
      : data(tree), sweep(tree.n_joints()), p(6, tree.n_joints()),
        derivative(6, static_cast<Eigen::Index>(tree.n_joints()) * tree.n_joints()) {}
  SpatialTreeData data;
  MetricSweep<6> sweep;
  Eigen::Matrix<double, 6, Eigen::Dynamic> p, derivative;
};

void check_positive(const char* name, double value) {
  if (!(value > 0.0) || !std::isfinite(value)) throw std::invalid_argument(std::string(name) + " must be positive");
}

}  // namespace

SpatialModel::SpatialModel(std::shared_ptr<const SpatialTree> tree, std::vector<Matrix6> metrics,
                                     unsigned components, std::map<std::string, double> parameters)
    : PerturbationMap(joint_count(tree), 6, components),
      tree_(std::move(tree)),
      metrics_(std::move(metrics)),
      parameters_(std::move(parameters)),
      length_scale_(0.0),
      inertial_(metrics_ == tree_->spatial_inertias()),
      relations_(joint_relations(*tree_)) {
  require_size("metrics", static_cast<Eigen::Index>(metrics_.size()), tree_->n_bodies());
  for (const Matrix6& m : metrics_) {
    require_finite("metrics", m);
    if ((m - m.transpose()).norm() > 1e-9 * (1.0 + m.norm()))
      throw std::invalid_argument("metrics must be symmetric");
    if (Eigen::SelfAdjointEigenSolver<Matrix6>(m).eigenvalues().minCoeff() < -1e-12 * (1.0 + m.norm()))
      throw std::invalid_argument("metrics must be positive semi-definite");
  }
  std::vector<double> reach(tree_->n_bodies(), 0.0);
  for (int j = 0; j < tree_->n_joints(); ++j) {
    reach[j + 1] = reach[tree_->joint(j).parent] + tree_->joint(j).placement.translation.norm();
    length_scale_ = std::max(length_scale_, reach[j + 1]);
  }
  if (!(length_scale_ > 0.0)) length_scale_ = 1.0;  // joints all at the base's origin: metres
}

void SpatialModel::perturbation_map(const Eigen::Ref<const Eigen::VectorXd>& q, SpatialTreeData& data,
                                         Eigen::Ref<Eigen::Matrix<double, 6, Eigen::Dynamic>> p) const {
  sweep(q, data, p, nullptr);
}

void SpatialModel::sweep(const Eigen::Ref<const Eigen::VectorXd>& q, SpatialTreeData& data,
                         Eigen::Ref<Eigen::Matrix<double, 6, Eigen::Dynamic>> p, MetricSweep<6>* record) const {
  if (inertial_) zero_momentum_map(*tree_, q, data, p, record);
  else metric_model_map(*tree_, metrics_, q, data, p, record);
}

void SpatialModel::perturbation_map_derivative(const Eigen::Ref<const Eigen::VectorXd>& q, Scratch& scratch,
                                               Eigen::Ref<Eigen::Matrix<double, 6, Eigen::Dynamic>> p,
                                               Eigen::Ref<Eigen::Matrix<double, 6, Eigen::Dynamic>> derivative) const {
  auto& tree_scratch = static_cast<TreeScratch&>(scratch);
  sweep(q, tree_scratch.data, p, &tree_scratch.sweep);
  metric_map_derivative<6>(tree_scratch.sweep, relations_, p, derivative);
}

std::unique_ptr<PerturbationMap::Scratch> SpatialModel::make_scratch() const {
  return std::make_unique<TreeScratch>(*tree_);
}

void SpatialModel::selected_rows(const Eigen::Ref<const Eigen::VectorXd>& q, Scratch& scratch,
                                      Eigen::Ref<Eigen::MatrixXd> rows) const {
  check_query(q, rows);
  auto& tree_scratch = static_cast<TreeScratch&>(scratch);
  perturbation_map(q, tree_scratch.data, tree_scratch.p);
  select_rows(tree_scratch.p, rows);
}

void SpatialModel::selected_rows_derivative(const Eigen::Ref<const Eigen::VectorXd>& q, Scratch& scratch,
                                            Eigen::Ref<Eigen::MatrixXd> rows,
                                            Eigen::Ref<Eigen::MatrixXd> derivative) const {
  check_derivative_query(q, rows, derivative);
  auto& tree_scratch = static_cast<TreeScratch&>(scratch);
  perturbation_map_derivative(q, scratch, tree_scratch.p, tree_scratch.derivative);
  select_rows(tree_scratch.p, rows);
  select_rows(tree_scratch.derivative, derivative);
}

double SpatialModel::base_displacement(const Eigen::Ref<const RowMatrix>& path) const {
  // 1e-3 rad substeps of the fourth-order integrator: errors near 1e-12.
  const Pose3 moved = integrate_base(*this, path, Pose3::identity(), 1e-3).back();
  return moved.translation.norm() / length_scale_ + log(moved).tail<3>().norm();
}

SpatialModel spatial_zero_momentum(std::shared_ptr<const SpatialTree> tree, unsigned components) {
  joint_count(tree);  // refuses a null tree before it is read
  std::vector<Matrix6> inertias = tree->spatial_inertias();
  return SpatialModel(std::move(tree), std::move(inertias), components);
}

SpatialModel spatial_viscous_rods(std::shared_ptr<const SpatialTree> tree, const std::vector<double>& lengths,
                                       double drag_ratio, double radius, unsigned components) {
  const int bodies = joint_count(tree) + 1;
  require_size("lengths", static_cast<Eigen::Index>(lengths.size()), bodies);
  check_positive("drag_ratio", drag_ratio);
  check_positive("radius", radius);
  std::vector<Matrix6> metrics;
  metrics.reserve(lengths.size());
  for (const double l : lengths) {
    check_positive("lengths", l);
    Twist3 diagonal;
    diagonal << l, drag_ratio * l, drag_ratio * l, drag_ratio * radius * radius * l, drag_ratio * l * l * l / 12.0,
        drag_ratio * l * l * l / 12.0;
    // About the body origin: the centre's twist is Ad(c^-1) xi for c the centre's pose.
    const Matrix6 to_centre = adjoint(inverse(Pose3{Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.5 * l, 0.0, 0.0)}));
    metrics.push_back(to_centre.transpose() * diagonal.asDiagonal() * to_centre);
  }
  return SpatialModel(std::move(tree), std::move(metrics), components,
                           {{"drag_ratio", drag_ratio}, {"radius", radius}});
}

}  // namespace zpm
