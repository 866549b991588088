#include "zpm/manifold/shape_validity.hpp"
#include "zpm/math/checks.hpp"

#include <algorithm>
#include <stdexcept>

namespace zpm {

namespace {

void check_shape(const char* name, const Eigen::Ref<const Eigen::VectorXd>& theta, Eigen::Index n) {
  require_size(name, theta.size(), n);
  require_finite(name, theta);
}

}  // namespace

JointLimits::JointLimits(const Eigen::Ref<const RowMatrix>& limits) : limits_(limits) {
  if (limits.rows() < 1 || limits.cols() != 2) throw std::invalid_argument("limits must be n x 2 with n >= 1");
  require_finite("limits", limits);
  if ((limits.col(0).array() > limits.col(1).array()).any())
    throw std::invalid_argument("limits must have lower <= upper in every row");
}

bool JointLimits::is_valid(const Eigen::Ref<const Eigen::VectorXd>& theta, Scratch&) const {
  check_shape("theta", theta, limits_.rows());
  return (theta.array() >= limits_.col(0).array()).all() && (theta.array() <= limits_.col(1).array()).all();
}

double JointLimits::clearance(const Eigen::Ref<const Eigen::VectorXd>& theta, Scratch&) const {
  check_shape("theta", theta, limits_.rows());
  return std::min((theta - limits_.col(0)).minCoeff(), (limits_.col(1) - theta).minCoeff());
}

bool JointLimits::is_motion_valid(const Eigen::Ref<const Eigen::VectorXd>& a, const Eigen::Ref<const Eigen::VectorXd>& b,
                                  Scratch& query, double* last_valid) const {
  check_shape("a", a, limits_.rows());
  check_shape("b", b, limits_.rows());
  if (!is_valid(a, query)) {
    if (last_valid) *last_valid = 0.0;
    return false;
  }
  if (is_valid(b, query)) return true;
  if (last_valid) {  // the segment leaves the box where the first limit is crossed
    double fraction = 1.0;
    for (Eigen::Index j = 0; j < a.size(); ++j) {
      const double delta = b[j] - a[j];
      if (b[j] > limits_(j, 1)) fraction = std::min(fraction, (limits_(j, 1) - a[j]) / delta);
      if (b[j] < limits_(j, 0)) fraction = std::min(fraction, (limits_(j, 0) - a[j]) / delta);
    }
    *last_valid = fraction;
  }
  return false;
}

MotionCheck motion_check(const ShapeValidity* world) {
  if (world == nullptr) return [](const Eigen::VectorXd&, const Eigen::VectorXd&) { return true; };
  std::shared_ptr<ShapeValidity::Scratch> query = world->make_scratch();
  return [world, query](const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
    return world->is_motion_valid(a, b, *query);
  };
}

}  // namespace zpm
