#include "zpm/planar/perturbation_model.hpp"
#include "zpm/math/checks.hpp"

#include <Eigen/Cholesky>
#include <bitset>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "zpm/math/se2.hpp"
#include "zpm/manifold/base_integration.hpp"

namespace zpm {

PerturbationModel::PerturbationModel(const Chain& chain, unsigned components)
    : PerturbationMap(chain.n_joints(), 3, components), chain_(chain) {}

namespace {

struct ChainScratch final : PerturbationMap::Scratch {
  explicit ChainScratch(const Chain& chain)
      : state(chain), sweep(chain.n_joints()), p(3, chain.n_joints()),
        derivative(3, static_cast<Eigen::Index>(chain.n_joints()) * chain.n_joints()) {}
  ChainData state;
  MetricSweep<3> sweep;
  Eigen::Matrix3Xd p, derivative;
};

}  // namespace

std::unique_ptr<PerturbationMap::Scratch> PerturbationModel::make_scratch() const {
  return std::make_unique<ChainScratch>(chain_);
}

void PerturbationModel::selected_rows(const Eigen::Ref<const Eigen::VectorXd>& q, Scratch& scratch,
                                      Eigen::Ref<Eigen::MatrixXd> rows) const {
  auto& chain_scratch = static_cast<ChainScratch&>(scratch);
  perturbation_map(q, chain_scratch.state, chain_scratch.p);
  select_rows(chain_scratch.p, rows);
}

void PerturbationModel::selected_rows_derivative(const Eigen::Ref<const Eigen::VectorXd>& q, Scratch& scratch,
                                                 Eigen::Ref<Eigen::MatrixXd> rows,
                                                 Eigen::Ref<Eigen::MatrixXd> derivative) const {
  check_derivative_query(q, rows, derivative);
  auto& chain_scratch = static_cast<ChainScratch&>(scratch);
  perturbation_map_derivative(q, scratch, chain_scratch.p, chain_scratch.derivative);
  select_rows(chain_scratch.p, rows);
  select_rows(chain_scratch.derivative, derivative);
}

void PerturbationModel::perturbation_map_derivative(const Eigen::Ref<const Eigen::VectorXd>& theta, Scratch& scratch,
                                                    Eigen::Ref<Eigen::Matrix3Xd> p,
                                                    Eigen::Ref<Eigen::Matrix3Xd> derivative) const {
  auto& state = static_cast<ChainScratch&>(scratch).state;
  perturbation_map(theta, state, p);
  fourth_order_difference(
      [&](const Eigen::VectorXd& at, Eigen::Ref<Eigen::MatrixXd> out) {
        Eigen::Matrix3Xd value(3, chain_.n_joints());
        perturbation_map(at, state, value);
        out = value;
      },
      theta, derivative);
}

double PerturbationModel::base_displacement(const Eigen::Ref<const RowMatrix>& path) const {
  // 1e-3 rad substeps of the fourth-order integrator: errors near 1e-12.
  const Pose2 moved = integrate_base(*this, path, Pose2::Zero(), 1e-3).back();
  return moved.head<2>().norm() / (chain_.n_links * chain_.link_length) + std::abs(moved.z());
}

MetricModel::MetricModel(const Chain& chain, std::vector<Eigen::Matrix3d> metrics,
                                   unsigned components, std::map<std::string, double> parameters)
    : PerturbationModel(chain, components),
      metrics_(std::move(metrics)),
      parameters_(std::move(parameters)),
      relations_(chain.n_joints(), [&](int k, int j) { return k >= chain.base_link ? j >= k : j <= k; }) {
  if (static_cast<int>(metrics_.size()) != chain.n_links)
    throw std::invalid_argument("metrics must hold one 3x3 matrix per link");
}

void MetricModel::perturbation_map(const Eigen::Ref<const Eigen::VectorXd>& theta, ChainData& state,
                                   Eigen::Ref<Eigen::Matrix3Xd> p) const {
  sweep(theta, state, p, nullptr);
}

void MetricModel::perturbation_map_derivative(const Eigen::Ref<const Eigen::VectorXd>& theta, Scratch& scratch,
                                              Eigen::Ref<Eigen::Matrix3Xd> p,
                                              Eigen::Ref<Eigen::Matrix3Xd> derivative) const {
  auto& chain_scratch = static_cast<ChainScratch&>(scratch);
  sweep(theta, chain_scratch.state, p, &chain_scratch.sweep);
  metric_map_derivative<3>(chain_scratch.sweep, relations_, p, derivative);
}

void MetricModel::sweep(const Eigen::Ref<const Eigen::VectorXd>& theta, ChainData& state,
                        Eigen::Ref<Eigen::Matrix3Xd> p, MetricSweep<3>* record) const {
  const Chain& c = chain();
  require_size("p columns", p.cols(), c.n_joints());
  forward_kinematics(c, theta, state);
  auto base_frame_metric = [&](int i) {
    // W = A^T M A with A = Ad(g^-1) = [[Q, u], [0, 1]], Q = R^T, built from
    // the cached (cos, sin); with M = [[M11, m], [m^T, mz]] the blocks are
    // Q^T M11 Q, Q^T (M11 u + m) and u^T (M11 u + 2 m) + mz: no trigonometry,
    // a third of the flops of two dense 3x3 products.
    const double c = state.directions(0, i), s = state.directions(1, i);
    const double x = state.link_poses(0, i), y = state.link_poses(1, i);
    const Eigen::Matrix2d q = (Eigen::Matrix2d() << c, s, -s, c).finished();
    const Eigen::Vector2d u(s * x - c * y, c * x + s * y);
    const Eigen::Matrix3d& m = metrics_[i];
    const Eigen::Matrix2d m11 = m.topLeftCorner<2, 2>();
    const Eigen::Vector2d mu = m11 * u + m.topRightCorner<2, 1>();
    Eigen::Matrix3d w;
    w.topLeftCorner<2, 2>().noalias() = q.transpose() * m11 * q;
    w.topRightCorner<2, 1>().noalias() = q.transpose() * mu;
    w.bottomLeftCorner<1, 2>() = w.topRightCorner<2, 1>().transpose();
    w(2, 2) = u.dot(mu) + m.topRightCorner<2, 1>().dot(u) + m(2, 2);
    return w;
  };
  auto joint_twist = [&](int j) {
    return Twist2(c.joint_sign(j) * rotation_twist(state.joint_points(0, j), state.joint_points(1, j)));
  };
  const int b = c.base_link;
  Eigen::Matrix3d total = metrics_[b];  // the base link's A is the identity
  Eigen::Matrix3d distal = Eigen::Matrix3d::Zero();
  auto couple = [&](int j) {
    const Twist2 twist = joint_twist(j);
    p.col(j).noalias() = distal * twist;
    if (!record) return;
    record->moved[j] = distal;
    record->twists.col(j) = twist;
  };
  for (int i = c.n_links - 1; i > b; --i) {  // joint i-1 moves links i..end
    distal += base_frame_metric(i);
    couple(i - 1);
  }
  total += distal;
  distal.setZero();
  for (int i = 0; i < b; ++i) {  // joint i moves links 0..i
    distal += base_frame_metric(i);
    couple(i);
  }
  total += distal;
  // total is symmetric positive definite (a sum of metrics); one 3x3 inverse
  // by Cholesky, then a single product, is cheaper than n triangular solves.
  const Eigen::Matrix3d inverse_total = Eigen::LLT<Eigen::Matrix3d>(total).solve(Eigen::Matrix3d::Identity());
  if (record) {
    record->locked_inverse = inverse_total;
    record->coupling = p;
  }
  for (Eigen::Index j = 0; j < p.cols(); ++j) p.col(j) = -inverse_total * Eigen::Vector3d(p.col(j));
}

namespace {

std::vector<Eigen::Matrix3d> uniform_metrics(const Chain& chain, const Eigen::Vector3d& diagonal) {
  return std::vector<Eigen::Matrix3d>(chain.n_links, diagonal.asDiagonal().toDenseMatrix());
}

void require_positive(double value, const char* name) {
  if (!(value > 0.0) || !std::isfinite(value))
    throw std::invalid_argument(std::string(name) + " must be positive and finite");
}

}  // namespace

MetricModel viscous_model(const Chain& chain, double drag_ratio, unsigned components) {
  require_positive(drag_ratio, "drag_ratio");
  const double l = chain.link_length;
  return MetricModel(chain, uniform_metrics(chain, {l, drag_ratio * l, drag_ratio * l * l * l / 12.0}),
                          components, {{"drag_ratio", drag_ratio}});
}

MetricModel mechanical_model(const Chain& chain, double link_mass, double base_mass,
                                       double base_inertia, unsigned components) {
  require_positive(link_mass, "link_mass");
  require_positive(base_mass, "base_mass");
  require_positive(base_inertia, "base_inertia");
  const double l = chain.link_length;
  auto metrics = uniform_metrics(chain, {link_mass, link_mass, link_mass * l * l / 12.0});
  metrics[chain.base_link] = Eigen::Vector3d(base_mass, base_mass, base_inertia).asDiagonal();
  return MetricModel(chain, std::move(metrics), components,
                          {{"link_mass", link_mass}, {"base_mass", base_mass}, {"base_inertia", base_inertia}});
}

CallbackModel::CallbackModel(const Chain& chain, Function function, unsigned components)
    : PerturbationModel(chain, components), function_(std::move(function)) {
  if (!function_) throw std::invalid_argument("perturbation_map must be callable");
}

void CallbackModel::perturbation_map(const Eigen::Ref<const Eigen::VectorXd>& theta, ChainData&,
                                          Eigen::Ref<Eigen::Matrix3Xd> p) const {
  require_size("theta", theta.size(), chain().n_joints());
  require_size("p columns", p.cols(), chain().n_joints());
  Eigen::Matrix3Xd out(3, chain().n_joints());
  function_(theta, out);
  if (out.cols() != chain().n_joints() || !out.allFinite())
    throw std::invalid_argument("perturbation_map must return a finite (3, n_joints) array");
  p = out;
}

void perturbation_map_derivative(const PerturbationModel& model, const Eigen::Ref<const Eigen::VectorXd>& theta,
                                 Eigen::Ref<Eigen::MatrixXd> derivative) {
  const int n = model.chain().n_joints();
  require_size("theta", theta.size(), n);
  require_shape("derivative", derivative.rows(), derivative.cols(), 3, static_cast<Eigen::Index>(n) * n);
  const auto scratch = model.make_scratch();
  Eigen::Matrix3Xd p(3, n), blocks(3, static_cast<Eigen::Index>(n) * n);
  model.perturbation_map_derivative(theta, *scratch, p, blocks);
  derivative = blocks;
}

}  // namespace zpm
