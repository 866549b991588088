#include "zpm/zero_perturbation_step.hpp"
#include "zpm/checks.hpp"

#include <cmath>
#include <stdexcept>
#include <utility>

namespace zpm {

namespace {
const double kGaussOffset = std::sqrt(3.0) / 6.0;
// A projection at rounding level of the vector projected is "perpendicular to the ZPM".
constexpr double kPerpendicular = 1e-12;
}  // namespace

ZeroPerturbationStep::ZeroPerturbationStep(std::shared_ptr<const PerturbationMap> model, int max_iterations,
                                           double residual_tolerance, double rank_tolerance)
    : model_(std::move(model)),
      max_iterations_(max_iterations),
      residual_tolerance_(residual_tolerance),
      scratch_(model_->make_scratch()),
      projector_(model_->n_joints(), rank_tolerance) {
  if (max_iterations < 0) throw std::invalid_argument("max_iterations must be >= 0");
  if (!(residual_tolerance > 0.0)) throw std::invalid_argument("residual_tolerance must be positive");
  const int n = model_->n_joints();
  rows_.resize(model_->n_selected(), n);
  rows_second_.resize(model_->n_selected(), n);
  probe_.resize(n);
  direction_.resize(n);
  unit_.resize(n);
}

bool ZeroPerturbationStep::project(const Eigen::Ref<const Eigen::VectorXd>& shape,
                                   const Eigen::Ref<const Eigen::VectorXd>& u, Eigen::Ref<Eigen::VectorXd> out) {
  model_->selected_rows(shape, *scratch_, rows_);
  projector_.project(rows_, u, out);
  return out.norm() > kPerpendicular * u.norm();
}

void ZeroPerturbationStep::projector_matrix(const Eigen::Ref<const Eigen::VectorXd>& shape,
                                            Eigen::Ref<Eigen::MatrixXd> out) {
  require_shape("out", out.rows(), out.cols(), model_->n_joints(), model_->n_joints());
  model_->selected_rows(shape, *scratch_, rows_);
  for (Eigen::Index j = 0; j < out.cols(); ++j) {
    unit_.setZero();
    unit_(j) = 1.0;
    projector_.project(rows_, unit_, out.col(j));
  }
}

void ZeroPerturbationStep::mean_rows(const Eigen::Ref<const Eigen::VectorXd>& current,
                                     const Eigen::Ref<const Eigen::VectorXd>& d) {
  probe_ = current + (0.5 - kGaussOffset) * d;
  model_->selected_rows(probe_, *scratch_, rows_);
  probe_ = current + (0.5 + kGaussOffset) * d;
  model_->selected_rows(probe_, *scratch_, rows_second_);
  rows_ = 0.5 * (rows_ + rows_second_);
}

bool ZeroPerturbationStep::solve(const Eigen::Ref<const Eigen::VectorXd>& current,
                                 const Eigen::Ref<const Eigen::VectorXd>& u, double length,
                                 Eigen::Ref<Eigen::VectorXd> d, const Eigen::Ref<const Eigen::MatrixXd>* warm) {
  const Eigen::Index n = model_->n_joints();
  require_size("current", current.size(), n);
  require_size("u", u.size(), n);
  require_size("d", d.size(), n);
  if (warm) {
    projector_.project(*warm, u, direction_);
    if (!(direction_.norm() > kPerpendicular * u.norm())) return false;
  } else if (!project(current, u, direction_)) {
    return false;
  }
  for (int it = 0;; ++it) {
    if (length > 0.0)
      d = (length / direction_.norm()) * direction_;
    else
      d = direction_;
    mean_rows(current, d);
    const double size = d.norm();
    if ((rows_ * d).norm() <= residual_tolerance_ * size) return size > 0.0 && d.allFinite();
    if (it == max_iterations_) return false;
    projector_.project(rows_, u, direction_);
    if (!(direction_.norm() > kPerpendicular * u.norm())) return false;
  }
}

}  // namespace zpm
