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
  row_derivative_.resize(model_->n_selected(), n * n);
  gram_rows_.resize(model_->n_selected(), n);
  lifted_.resize(n, n);
  moved_.resize(model_->n_selected(), n);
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

void ZeroPerturbationStep::projection_jacobian(const Eigen::Ref<const Eigen::VectorXd>& shape,
                                               const Eigen::Ref<const Eigen::VectorXd>& u,
                                               Eigen::Ref<Eigen::MatrixXd> projector,
                                               Eigen::Ref<Eigen::MatrixXd> derivative) {
  const Eigen::Index n = model_->n_joints();
  require_size("shape", shape.size(), n);
  require_size("u", u.size(), n);
  require_shape("projector", projector.rows(), projector.cols(), n, n);
  require_shape("derivative", derivative.rows(), derivative.cols(), n, n);
  model_->selected_rows_derivative(shape, *scratch_, rows_, row_derivative_);
  if (NullSpaceProjector::inverse_gram(rows_, inverse_gram_)) {
    gram_rows_.noalias() = inverse_gram_ * rows_;
    projector.noalias() = -rows_.transpose() * gram_rows_;
    projector.diagonal().array() += 1.0;
    image_.noalias() = projector * u;
    const NullSpaceProjector::SmallVector w = gram_rows_ * u;
    for (Eigen::Index j = 0; j < n; ++j) {
      const auto block = row_derivative_.middleCols(j * n, n);
      lifted_.col(j).noalias() = block.transpose() * w;
      moved_.col(j).noalias() = block * image_;
    }
    // -N lifted - S^T G^-1 moved = -lifted + S^T G^-1 (S lifted - moved): r n^2, not n^3.
    moved_.noalias() -= rows_ * lifted_;
    derivative = -lifted_;
    derivative.noalias() -= gram_rows_.transpose() * moved_;
    return;
  }
  // Forward differences near sqrt(machine epsilon): truncation and rounding both near 1e-8 relative.
  constexpr double kDifferenceStep = 1e-7;
  for (Eigen::Index j = 0; j < n; ++j) {
    unit_.setZero();
    unit_(j) = 1.0;
    projector_.project(rows_, unit_, projector.col(j));
  }
  image_.noalias() = projector * u;
  for (Eigen::Index j = 0; j < n; ++j) {
    probe_ = shape;
    probe_(j) += kDifferenceStep;
    project(probe_, u, direction_);
    derivative.col(j) = (direction_ - image_) / kDifferenceStep;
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
