// The analytic dP/dq of the metric connections (planar chains, spatial trees)
// against fourth-order differences of P itself, and the zero-momentum sweep in
// summable inertias against the general 6x6 metric sweep on the same bodies.
#include <gtest/gtest.h>

#include <random>

#include "spatial_helpers.hpp"
#include "zpm/planar/perturbation_model.hpp"
#include "zpm/spatial/spatial_model.hpp"

using namespace zpm;
using zpm::testing::random_tree;

namespace {

// Largest entry of |a - b| over the largest of |b|: one relative scale for a whole derivative.
double relative_gap(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a - b).cwiseAbs().maxCoeff() / b.cwiseAbs().maxCoeff();
}

Eigen::MatrixXd differenced(const PerturbationMap& map, const Eigen::VectorXd& q) {
  const int n = map.n_joints();
  const auto scratch = map.make_scratch();
  Eigen::MatrixXd derivative(map.n_selected(), n * n);
  fourth_order_difference(
      [&](const Eigen::VectorXd& at, Eigen::Ref<Eigen::MatrixXd> out) { map.selected_rows(at, *scratch, out); }, q,
      derivative);
  return derivative;
}

Eigen::MatrixXd analytic(const PerturbationMap& map, const Eigen::VectorXd& q, Eigen::MatrixXd* rows = nullptr) {
  const int n = map.n_joints();
  const auto scratch = map.make_scratch();
  Eigen::MatrixXd value(map.n_selected(), n), derivative(map.n_selected(), n * n);
  map.selected_rows_derivative(q, *scratch, value, derivative);
  if (rows) *rows = value;
  return derivative;
}

}  // namespace

TEST(MetricConnection, PlanarDerivativeMatchesDifferencesOfP) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> angle(-1.2, 1.2);
  for (const auto& [links, base] : {std::pair{2, 0}, {5, 2}, {9, 0}, {9, 8}, {13, 6}}) {
    const Chain chain(links, base, 1.0 / links);
    const MetricModel models[] = {viscous_model(chain, 2.0, kAllComponents),
                                  mechanical_model(chain, 1.0, 5.0, 0.1, kX | kPsi)};
    for (const MetricModel& model : models) {
      Eigen::VectorXd theta(chain.n_joints());
      for (double& t : theta) t = angle(rng);
      Eigen::MatrixXd rows;
      const Eigen::MatrixXd exact = analytic(model, theta, &rows);
      EXPECT_LT(relative_gap(exact, differenced(model, theta)), 1e-9) << links << " links, base " << base;
      const auto scratch = model.make_scratch();
      Eigen::MatrixXd expected_rows(model.n_selected(), chain.n_joints());
      model.selected_rows(theta, *scratch, expected_rows);
      EXPECT_EQ(rows, expected_rows);
    }
  }
}

TEST(MetricConnection, SpatialDerivativeMatchesDifferencesOfP) {
  std::mt19937 rng(11);
  for (int n : {1, 3, 7, 12}) {
    const auto tree = std::make_shared<const SpatialTree>(random_tree(rng, n));
    std::vector<double> lengths(tree->n_bodies());
    for (double& l : lengths) l = std::uniform_real_distribution<double>(0.2, 0.8)(rng);
    const SpatialModel models[] = {spatial_zero_momentum(tree), spatial_zero_momentum(tree, kRotation),
                                   spatial_viscous_rods(tree, lengths, 2.0, 0.05)};
    for (const SpatialModel& model : models) {
      const Eigen::VectorXd q = 1.5 * Eigen::VectorXd::Random(n);
      EXPECT_LT(relative_gap(analytic(model, q), differenced(model, q)), 1e-8) << n << " joints";
    }
  }
}

TEST(MetricConnection, InertiaSweepIsTheMetricSweepOfTheInertias) {
  std::mt19937 rng(5);
  for (int n : {1, 4, 9}) {
    const SpatialTree tree = random_tree(rng, n);
    SpatialTreeData data(tree);
    Eigen::Matrix<double, 6, Eigen::Dynamic> by_inertias(6, n), by_metrics(6, n);
    for (int trial = 0; trial < 5; ++trial) {
      const Eigen::VectorXd q = 2.0 * Eigen::VectorXd::Random(n);
      zero_momentum_map(tree, q, data, by_inertias);
      metric_model_map(tree, tree.spatial_inertias(), q, data, by_metrics);
      EXPECT_LT(relative_gap(by_inertias, by_metrics), 1e-12) << n << " joints";
    }
  }
}

TEST(MetricConnection, CallbackMapsAreDifferenced) {
  const Chain chain(7, 3, 1.0 / 7);
  const auto metric = viscous_model(chain, 3.0, kY | kPsi);
  const CallbackModel callback(
      chain,
      [&](const Eigen::VectorXd& t, Eigen::Matrix3Xd& p) {
        ChainData state(chain);
        metric.perturbation_map(t, state, p);
      },
      kY | kPsi);
  const Eigen::VectorXd theta = Eigen::VectorXd::LinSpaced(6, 0.7, -0.5);
  EXPECT_LT(relative_gap(analytic(callback, theta), analytic(metric, theta)), 1e-9);
}
