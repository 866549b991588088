// Perturbation maps: invariances and agreement between code paths.
#include <gtest/gtest.h>

#include <Eigen/Dense>

#include "helpers.hpp"
#include "zpm/connection.hpp"
#include "zpm/se2.hpp"

using namespace zpm;

using zpm::testing::evaluate;

TEST(Connection, DragCoefficientAndMassScaleCancel) {
  const Chain chain(11, 4, 0.1);
  const Eigen::VectorXd theta = Eigen::VectorXd::LinSpaced(10, -1.0, 1.3);
  const MetricConnection viscous = viscous_connection(chain, 10.0, kAllComponents);
  std::vector<Eigen::Matrix3d> scaled = viscous.metrics();
  for (auto& m : scaled) m *= 37.5;  // a drag coefficient c
  const MetricConnection viscous_c(chain, scaled, kAllComponents);
  EXPECT_LT((evaluate(viscous, theta) - evaluate(viscous_c, theta)).cwiseAbs().maxCoeff(), 1e-14);

  const auto light = mechanical_connection(chain, 1.0, 2.0, 0.1, kAllComponents);
  const auto heavy = mechanical_connection(chain, 5.0, 10.0, 0.5, kAllComponents);
  EXPECT_LT((evaluate(light, theta) - evaluate(heavy, theta)).cwiseAbs().maxCoeff(), 1e-14);
}

TEST(Connection, ReflectionFlipsTheSignPattern) {
  const Chain chain(13, 6, 1.0 / 13);
  const auto model = viscous_connection(chain, 10.0, kAllComponents);
  const Eigen::VectorXd theta = Eigen::VectorXd::LinSpaced(12, -0.8, 1.7);
  const Eigen::Matrix3Xd mirrored = Eigen::Vector3d(-1, 1, 1).asDiagonal() * evaluate(model, theta);
  EXPECT_LT((evaluate(model, -theta) - mirrored).cwiseAbs().maxCoeff(), 1e-14);
}

TEST(Connection, CallbackAndDerivative) {
  const Chain chain(6, 2, 0.2);
  const auto metric = viscous_connection(chain, 2.0, kAllComponents);
  const CallbackConnection callback(
      chain, [&](const Eigen::VectorXd& t, Eigen::Matrix3Xd& p) { p = evaluate(metric, t); }, kAllComponents);
  const Eigen::VectorXd theta = Eigen::VectorXd::LinSpaced(5, 0.4, -0.9);
  EXPECT_EQ(evaluate(callback, theta), evaluate(metric, theta));

  // The fourth-order difference against a much finer second-order one.
  Eigen::MatrixXd derivative(3, 25);
  perturbation_map_derivative(metric, theta, derivative);
  const double h = 1e-5;
  for (int j = 0; j < 5; ++j) {
    Eigen::VectorXd plus = theta, minus = theta;
    plus[j] += h;
    minus[j] -= h;
    const Eigen::Matrix3Xd numeric = (evaluate(metric, plus) - evaluate(metric, minus)) / (2 * h);
    EXPECT_LT((derivative.middleCols(5 * j, 5) - numeric).cwiseAbs().maxCoeff(), 1e-8);
  }
}

TEST(Connection, RejectsBadParameters) {
  const Chain chain(5, 2, 0.2);
  EXPECT_THROW(viscous_connection(chain, 0.0, kAllComponents), std::invalid_argument);
  EXPECT_THROW(mechanical_connection(chain, 1.0, -1.0, 1.0, kAllComponents), std::invalid_argument);
  EXPECT_THROW(viscous_connection(chain, 2.0, 0u), std::invalid_argument);
  const CallbackConnection wrong(chain, [](const Eigen::VectorXd&, Eigen::Matrix3Xd& p) { p.resize(3, 2); }, 7u);
  EXPECT_THROW(evaluate(wrong, Eigen::VectorXd::Zero(4)), std::invalid_argument);
}

TEST(Connection, LinkAdjointFromCachedDirectionsIsAdOfTheInverse) {
  // The connection builds Ad(g_i^-1) from the cached (cos, sin); the metric it
  // produces must equal the one from the SE(2) functions.
  const Chain chain(5, 1, 0.2);
  const auto model = mechanical_connection(chain, 1.0, 3.0, 0.05, kAllComponents);
  const Eigen::VectorXd theta = Eigen::VectorXd::LinSpaced(4, 0.7, -1.2);
  ChainState state(chain);
  Eigen::Matrix3Xd p(3, 4);
  model.perturbation_map(theta, state, p);
  Eigen::Matrix3d total = Eigen::Matrix3d::Zero();
  Eigen::Matrix3Xd coupling = Eigen::Matrix3Xd::Zero(3, 4);
  for (int i = 0; i < chain.n_links; ++i) {
    const Eigen::Matrix3d a = zpm::adjoint(zpm::inverse(state.link_poses.col(i)));
    const Eigen::Matrix3d w = a.transpose() * model.metrics()[i] * a;
    total += w;
    for (int j = 0; j < 4; ++j)
      if (chain.moves_with(j, i))
        coupling.col(j) += w * (chain.joint_sign(j) * zpm::rotation_twist(state.joint_points(0, j), state.joint_points(1, j)));
  }
  const Eigen::Matrix3Xd expected = -total.inverse() * coupling;
  EXPECT_LT((p - expected).cwiseAbs().maxCoeff(), 1e-13);
}
