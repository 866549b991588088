#include "zpm/planar/perturbation_model.hpp"
#include "zpm/math/checks.hpp"

#include <Eigen/LU>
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

namespace {

// A symmetric 3x3 metric by its six entries: sums of them stay in registers,
// where Eigen's 3x3 on the stack made each link's sum wait on the last.
struct Symmetric3 {
  double xx = 0, xy = 0, yy = 0, xo = 0, yo = 0, oo = 0;

  explicit Symmetric3(const Eigen::Matrix3d& m = Eigen::Matrix3d::Zero())
      : xx(m(0, 0)), xy(m(0, 1)), yy(m(1, 1)), xo(m(0, 2)), yo(m(1, 2)), oo(m(2, 2)) {}
  Symmetric3& operator+=(const Symmetric3& o) {
    xx += o.xx, xy += o.xy, yy += o.yy, xo += o.xo, yo += o.yo, oo += o.oo;
    return *this;
  }
  // This metric times the unit twist of a turn about (qx, qy), (qy, -qx, 1), scaled by sign.
  Eigen::Vector3d turning(double qx, double qy, double sign) const {
    return sign * Eigen::Vector3d(xx * qy - xy * qx + xo, xy * qy - yy * qx + yo, xo * qy - yo * qx + oo);
  }
  Eigen::Matrix3d matrix() const { return (Eigen::Matrix3d() << xx, xy, xo, xy, yy, yo, xo, yo, oo).finished(); }
};

// W = A^T M A with A = Ad(g^-1) = [[Q, u], [0, 1]], Q = R^T, for the link at
// (x, y) with direction (c, s): with M = [[M11, m], [m^T, mz]] the blocks are
// Q^T M11 Q, Q^T (M11 u + m) and u^T (M11 u + 2 m) + mz, no trigonometry.
Symmetric3 base_frame_metric(const Symmetric3& m, double c, double s, double x, double y) {
  const double cc = c * c, ss = s * s, cs = c * s;
  const double u0 = s * x - c * y, u1 = c * x + s * y;
  const double mu0 = m.xx * u0 + m.xy * u1 + m.xo, mu1 = m.xy * u0 + m.yy * u1 + m.yo;
  Symmetric3 w;
  w.xx = m.xx * cc - 2.0 * m.xy * cs + m.yy * ss;
  w.xy = (m.xx - m.yy) * cs + m.xy * (cc - ss);
  w.yy = m.xx * ss + 2.0 * m.xy * cs + m.yy * cc;
  w.xo = c * mu0 - s * mu1;
  w.yo = s * mu0 + c * mu1;
  w.oo = u0 * (mu0 + m.xo) + u1 * (mu1 + m.yo) + m.oo;
  return w;
}

}  // namespace

void MetricModel::sweep(const Eigen::Ref<const Eigen::VectorXd>& theta, ChainData& state,
                        Eigen::Ref<Eigen::Matrix3Xd> p, MetricSweep<3>* record) const {
  const Chain& c = chain();
  require_size("p columns", p.cols(), c.n_joints());
  forward_kinematics(c, theta, state);
  const int b = c.base_link;
  Symmetric3 total(metrics_[b]);  // the base link's A is the identity
  Symmetric3 distal;
  auto couple = [&](int i, int j) {
    distal += base_frame_metric(Symmetric3(metrics_[i]), state.directions(0, i), state.directions(1, i),
                                state.link_poses(0, i), state.link_poses(1, i));
    const double qx = state.joint_points(0, j), qy = state.joint_points(1, j), sign = c.joint_sign(j);
    p.col(j) = distal.turning(qx, qy, sign);
    if (!record) return;
    record->moved[j] = distal.matrix();
    record->twists.col(j) = sign * rotation_twist(qx, qy);
  };
  for (int i = c.n_links - 1; i > b; --i) couple(i, i - 1);  // joint i-1 moves links i..end
  total += distal;
  distal = Symmetric3();
  for (int i = 0; i < b; ++i) couple(i, i);  // joint i moves links 0..i
  total += distal;
  // total is symmetric positive definite (a sum of metrics): one 3x3 inverse
  // by cofactors, then a product per column.
  const Eigen::Matrix3d inverse_total = total.matrix().inverse();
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
