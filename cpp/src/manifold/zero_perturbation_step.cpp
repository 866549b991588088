#include "zpm/manifold/zero_perturbation_step.hpp"
#include "zpm/math/checks.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace zpm {

namespace {
const double kGaussOffset = std::sqrt(3.0) / 6.0;
// A projection at rounding level of the vector projected is "perpendicular to the ZPM".
constexpr double kPerpendicular = 1e-12;
// Keeps the least-squares problem of Anderson mixing solvable when the
// residual changes are parallel (relative to their Gram matrix's trace).
constexpr double kGramRegularisation = 1e-14;
}  // namespace

ZeroPerturbationStep::ZeroPerturbationStep(std::shared_ptr<const PerturbationMap> model, int max_iterations,
                                           double residual_tolerance, double rank_tolerance)
    : model_(std::move(model)),
      max_iterations_(max_iterations),
      residual_tolerance_(residual_tolerance),
      scratch_(model_->make_scratch()),
      projector_(model_->n_joints(), rank_tolerance) {
  if (max_iterations < 0) throw std::invalid_argument("max_iterations must be >= 0");
  set_residual_tolerance(residual_tolerance);
  const int n = model_->n_joints();
  rows_.resize(model_->n_selected(), n);
  rows_second_.resize(model_->n_selected(), n);
  probe_.resize(n);
  direction_.resize(n);
  unit_.resize(n);
  image_.resize(n);
  residual_.resize(n);
  previous_image_.resize(n);
  previous_residual_.resize(n);
  residual_changes_.resize(n, kAndersonMemory);
  image_changes_.resize(n, kAndersonMemory);
}

void ZeroPerturbationStep::set_residual_tolerance(double residual_tolerance) {
  if (!(residual_tolerance > 0.0) || !std::isfinite(residual_tolerance))
    throw std::invalid_argument("residual_tolerance must be positive and finite");
  residual_tolerance_ = residual_tolerance;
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
  stored_ = slot_ = 0;
  has_previous_ = false;
  for (int it = 0;; ++it) {
    if (length > 0.0)
      image_ = (length / direction_.norm()) * direction_;
    else
      image_ = direction_;
    if (it == 0)
      d = image_;
    else
      accelerate(d, length);
    mean_rows(current, d);
    const double size = d.norm();
    if ((rows_ * d).norm() <= residual_tolerance_ * size) return size > 0.0 && d.allFinite();
    if (it == max_iterations_) return false;
    projector_.project(rows_, u, direction_);
    if (!(direction_.norm() > kPerpendicular * u.norm())) return false;
  }
}

void ZeroPerturbationStep::accelerate(Eigen::Ref<Eigen::VectorXd> d, double length) {
  // Anderson mixing of the fixed point d = G(d), image_ = G(d): the next d
  // is image_ - dG gamma, with gamma minimising |f - dF gamma| over the last
  // changes dF, dG of the residual f = G(d) - d and of the image.
  residual_ = image_ - d;
  if (has_previous_) {
    residual_changes_.col(slot_) = residual_ - previous_residual_;
    image_changes_.col(slot_) = image_ - previous_image_;
    slot_ = (slot_ + 1) % kAndersonMemory;
    stored_ = std::min(stored_ + 1, kAndersonMemory);
  }
  has_previous_ = true;
  previous_residual_ = residual_;
  previous_image_ = image_;
  d = image_;
  if (stored_ == 0) return;
  const auto changes = residual_changes_.leftCols(stored_);
  Gram gram;
  gram.noalias() = changes.transpose() * changes;
  gram.diagonal().array() += kGramRegularisation * gram.trace();
  const GramVector gamma = gram.ldlt().solve(changes.transpose() * residual_);
  if (!gamma.allFinite()) return;
  d.noalias() -= image_changes_.leftCols(stored_) * gamma;
  if (length > 0.0) d *= length / d.norm();
  if (!d.allFinite()) d = image_;
}

}  // namespace zpm
