// The zero-perturbation step is the fixed point d = scale(Proj_null(S_mean(d)) u)
// that ZeroPerturbationStep finds by accelerated iteration. Checked here
// against the definition: the rows of P at the two Gauss points evaluated
// afresh, the projection by the SVD null-space basis (the paper's method, not
// the step's Gram-matrix projector), and a plain fixed-point iteration.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <memory>
#include <random>

#include "helpers.hpp"
#include "zpm/manifold/zero_perturbation_step.hpp"
#include "zpm/manifold/zpm_connector.hpp"
#include "zpm/math/null_space.hpp"
#include "zpm/planar/perturbation_model.hpp"

namespace zpm {
namespace {

std::shared_ptr<MetricModel> swimmer() {
  return std::make_shared<MetricModel>(viscous_model(Chain(13, 6, 1.0 / 13), 10.0, kAllComponents));
}

Eigen::VectorXd svd_projection(const Eigen::MatrixXd& rows, const Eigen::VectorXd& u) {
  Eigen::MatrixXd basis;
  null_space_basis(rows, kDefaultRankTolerance, basis);
  return basis * (basis.transpose() * u);
}

// d -> scale(Proj_null(S_mean(d)) u), iterated plainly until it stops moving.
Eigen::VectorXd plain_fixed_point(const PerturbationModel& model, const Eigen::VectorXd& c, const Eigen::VectorXd& u,
                                  double length) {
  const auto scaled = [&](Eigen::VectorXd v) { return length > 0.0 ? Eigen::VectorXd(length / v.norm() * v) : v; };
  Eigen::VectorXd d = scaled(svd_projection(testing::selected_rows(model, c), u));
  for (int it = 0; it < 200; ++it) {
    const Eigen::VectorXd next = scaled(svd_projection(testing::mean_rows(model, c, d), u));
    const double change = (next - d).norm();
    d = next;
    if (change < 1e-15) break;
  }
  return d;
}

class ZeroPerturbationStepTest : public ::testing::TestWithParam<double> {};

// length > 0: a steering step of that length; 0: a shooting step, u sets its size.
TEST_P(ZeroPerturbationStepTest, IsTheFixedPointOfTheMeanRowsProjection) {
  const double length = GetParam();
  const auto model = swimmer();
  const ConnectorSettings settings;  // the stricter residual of the two users of the step
  ZeroPerturbationStep step(model, settings.step_iterations, settings.step_residual, settings.rank_tolerance);
  std::mt19937 generator(5);
  std::uniform_real_distribution<double> shape(-1.5, 1.5);
  std::normal_distribution<double> normal;
  const int n = model->n_joints();
  int solved = 0;
  for (int trial = 0; trial < 40; ++trial) {
    Eigen::VectorXd c(n), u(n), d(n);
    for (int j = 0; j < n; ++j) c(j) = shape(generator), u(j) = normal(generator);
    u *= 0.3 / u.norm();
    if (!step.solve(c, u, length, d)) continue;
    ++solved;
    const Eigen::MatrixXd rows = testing::mean_rows(*model, c, d);
    EXPECT_LE((rows * d).norm(), settings.step_residual * d.norm()) << "trial " << trial;
    const Eigen::VectorXd projection = svd_projection(rows, u);
    if (length > 0.0) {
      EXPECT_NEAR(d.norm(), length, 1e-12 * length) << "trial " << trial;
      EXPECT_LT((d / length - projection.normalized()).norm(), 1e-9) << "trial " << trial;
    } else {
      EXPECT_LT((d - projection).norm(), 1e-9 * u.norm()) << "trial " << trial;
    }
    EXPECT_LT((d - plain_fixed_point(*model, c, u, length)).norm(), 1e-10 * d.norm()) << "trial " << trial;
  }
  EXPECT_GE(solved, 36);
}

TEST(ZeroPerturbationStep, SolvesToTheResidualTestLastSetAndRefusesAnotherThanPositive) {
  const auto model = swimmer();
  ZeroPerturbationStep step(model, 30, 1e-6, kDefaultRankTolerance);
  const Eigen::VectorXd c = Eigen::VectorXd::LinSpaced(model->n_joints(), -1.0, 1.2);
  const Eigen::VectorXd u = 0.3 * Eigen::VectorXd::LinSpaced(model->n_joints(), 1.0, -0.4).normalized();
  Eigen::VectorXd d(model->n_joints());
  for (const double tolerance : {1e-6, 1e-12}) {
    step.set_residual_tolerance(tolerance);
    EXPECT_EQ(step.residual_tolerance(), tolerance);
    ASSERT_TRUE(step.solve(c, u, 0.0, d));
    EXPECT_LE((testing::mean_rows(*model, c, d) * d).norm(), tolerance * d.norm());
  }
  for (const double bad : {0.0, -1e-12, std::nan(""), std::numeric_limits<double>::infinity()})
    EXPECT_THROW(step.set_residual_tolerance(bad), std::invalid_argument) << bad;
  EXPECT_EQ(step.residual_tolerance(), 1e-12);
}

INSTANTIATE_TEST_SUITE_P(SteeringAndShooting, ZeroPerturbationStepTest, ::testing::Values(0.1, 0.0));

}  // namespace
TEST(ZeroPerturbationStep, ProjectionJacobianMatchesDifferencesOfProjections) {
  // The exact d(N u)/dq from dP against central differences of projections;
  // the projector against projecting unit vectors one at a time.
  const auto model = std::make_shared<MetricModel>(viscous_model(Chain(9, 3, 1.0 / 9), 4.0, kAllComponents));
  ZeroPerturbationStep step(model, 50, 1e-12, kDefaultRankTolerance);
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int trial = 0; trial < 4; ++trial) {
    Eigen::VectorXd q(8), u(8), ahead(8), behind(8), e(8), column(8);
    for (int j = 0; j < 8; ++j) q[j] = unit(rng), u[j] = unit(rng);
    Eigen::MatrixXd projector(8, 8), derivative(8, 8);
    step.projection_jacobian(q, u, projector, derivative);
    const double h = 1e-6;
    for (int j = 0; j < 8; ++j) {
      Eigen::VectorXd plus = q, minus = q;
      plus[j] += h;
      minus[j] -= h;
      step.project(plus, u, ahead);
      step.project(minus, u, behind);
      EXPECT_LT(((ahead - behind) / (2 * h) - derivative.col(j)).norm(), 1e-7 * (1.0 + derivative.norm()));
      e.setZero();
      e[j] = 1.0;
      step.project(q, e, column);
      EXPECT_LT((projector.col(j) - column).norm(), 1e-12);
    }
  }
}

}  // namespace zpm
