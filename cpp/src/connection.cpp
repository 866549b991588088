#include "zpm/connection.hpp"

#include <Eigen/Cholesky>
#include <bitset>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "zpm/se2.hpp"

namespace zpm {

PerturbationModel::PerturbationModel(const Chain& chain, unsigned components)
    : chain_(chain), components_(components), n_selected_(static_cast<int>(std::bitset<3>(components).count())) {
  if (components == 0 || components > kAllComponents)
    throw std::invalid_argument("components must name at least one of x, y, psi");
}

void PerturbationModel::select_rows(const Eigen::Ref<const Eigen::Matrix3Xd>& p,
                                    Eigen::Ref<Eigen::MatrixXd> rows) const {
  int r = 0;
  for (int c = 0; c < 3; ++c)
    if (components_ & (1u << c)) rows.row(r++) = p.row(c);
}

MetricConnection::MetricConnection(const Chain& chain, std::vector<Eigen::Matrix3d> metrics,
                                   unsigned components)
    : PerturbationModel(chain, components), metrics_(std::move(metrics)) {
  if (static_cast<int>(metrics_.size()) != chain.n_links)
    throw std::invalid_argument("metrics must hold one 3x3 matrix per link");
}

void MetricConnection::perturbation_map(const Eigen::Ref<const Eigen::VectorXd>& theta, ChainState& state,
                                        Eigen::Ref<Eigen::Matrix3Xd> p) const {
  const Chain& c = chain();
  forward_kinematics(c, theta, state);
  auto base_frame_metric = [&](int i) {
    const Eigen::Matrix3d a = adjoint(inverse(state.link_poses.col(i)));
    return Eigen::Matrix3d(a.transpose() * metrics_[i] * a);
  };
  auto joint_twist = [&](int j) {
    return Twist2(c.joint_sign(j) * rotation_twist(state.joint_points(0, j), state.joint_points(1, j)));
  };
  const int b = c.base_link;
  Eigen::Matrix3d total = metrics_[b];  // the base link's A is the identity
  Eigen::Matrix3d distal = Eigen::Matrix3d::Zero();
  for (int i = c.n_links - 1; i > b; --i) {  // joint i-1 moves links i..end
    distal += base_frame_metric(i);
    p.col(i - 1).noalias() = distal * joint_twist(i - 1);
  }
  total += distal;
  distal.setZero();
  for (int i = 0; i < b; ++i) {  // joint i moves links 0..i
    distal += base_frame_metric(i);
    p.col(i).noalias() = distal * joint_twist(i);
  }
  total += distal;
  const Eigen::LLT<Eigen::Matrix3d> llt(total);
  llt.solveInPlace(p);
  p = -p;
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

MetricConnection viscous_connection(const Chain& chain, double drag_ratio, unsigned components) {
  require_positive(drag_ratio, "drag_ratio");
  const double l = chain.link_length;
  return MetricConnection(chain, uniform_metrics(chain, {l, drag_ratio * l, drag_ratio * l * l * l / 12.0}),
                          components);
}

MetricConnection mechanical_connection(const Chain& chain, double link_mass, double base_mass,
                                       double base_inertia, unsigned components) {
  require_positive(link_mass, "link_mass");
  require_positive(base_mass, "base_mass");
  require_positive(base_inertia, "base_inertia");
  const double l = chain.link_length;
  auto metrics = uniform_metrics(chain, {link_mass, link_mass, link_mass * l * l / 12.0});
  metrics[chain.base_link] = Eigen::Vector3d(base_mass, base_mass, base_inertia).asDiagonal();
  return MetricConnection(chain, std::move(metrics), components);
}

CallbackConnection::CallbackConnection(const Chain& chain, Function function, unsigned components)
    : PerturbationModel(chain, components), function_(std::move(function)) {
  if (!function_) throw std::invalid_argument("perturbation_map must be callable");
}

void CallbackConnection::perturbation_map(const Eigen::Ref<const Eigen::VectorXd>& theta, ChainState&,
                                          Eigen::Ref<Eigen::Matrix3Xd> p) const {
  Eigen::Matrix3Xd out(3, chain().n_joints());
  function_(theta, out);
  if (out.cols() != chain().n_joints() || !out.allFinite())
    throw std::invalid_argument("perturbation_map must return a finite (3, n_joints) array");
  p = out;
}

void perturbation_map_derivative(const PerturbationModel& model, const Eigen::Ref<const Eigen::VectorXd>& theta,
                                 Eigen::Ref<Eigen::MatrixXd> derivative) {
  const int n = model.chain().n_joints();
  constexpr double h = 1e-3;
  static constexpr double offsets[4] = {-2.0, -1.0, 1.0, 2.0};
  static constexpr double weights[4] = {1.0 / 12.0, -8.0 / 12.0, 8.0 / 12.0, -1.0 / 12.0};
  ChainState state(model.chain());
  Eigen::VectorXd shifted = theta;
  Eigen::Matrix3Xd p(3, n);
  for (int j = 0; j < n; ++j) {
    auto block = derivative.middleCols(j * n, n);
    block.setZero();
    for (int k = 0; k < 4; ++k) {
      shifted[j] = theta[j] + offsets[k] * h;
      model.perturbation_map(shifted, state, p);
      block += (weights[k] / h) * p;
    }
    shifted[j] = theta[j];
  }
}

}  // namespace zpm
