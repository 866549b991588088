// Perturbation maps: invariances, agreement between code paths, and against
// momentum and drag balances derived in the test from the links' motion.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>

#include "helpers.hpp"
#include "zpm/planar/perturbation_model.hpp"

using namespace zpm;

using zpm::testing::evaluate;

TEST(ZpmConnection, DragCoefficientAndMassScaleCancel) {
  const Chain chain(11, 4, 0.1);
  const Eigen::VectorXd theta = Eigen::VectorXd::LinSpaced(10, -1.0, 1.3);
  const MetricModel viscous = viscous_model(chain, 10.0, kAllComponents);
  std::vector<Eigen::Matrix3d> scaled = viscous.metrics();
  for (auto& m : scaled) m *= 37.5;  // a drag coefficient c
  const MetricModel viscous_c(chain, scaled, kAllComponents);
  EXPECT_LT((evaluate(viscous, theta) - evaluate(viscous_c, theta)).cwiseAbs().maxCoeff(), 1e-14);

  const auto light = mechanical_model(chain, 1.0, 2.0, 0.1, kAllComponents);
  const auto heavy = mechanical_model(chain, 5.0, 10.0, 0.5, kAllComponents);
  EXPECT_LT((evaluate(light, theta) - evaluate(heavy, theta)).cwiseAbs().maxCoeff(), 1e-14);
}

TEST(ZpmConnection, ReflectionFlipsTheSignPattern) {
  const Chain chain(13, 6, 1.0 / 13);
  const auto model = viscous_model(chain, 10.0, kAllComponents);
  const Eigen::VectorXd theta = Eigen::VectorXd::LinSpaced(12, -0.8, 1.7);
  const Eigen::Matrix3Xd mirrored = Eigen::Vector3d(-1, 1, 1).asDiagonal() * evaluate(model, theta);
  EXPECT_LT((evaluate(model, -theta) - mirrored).cwiseAbs().maxCoeff(), 1e-14);
}

TEST(ZpmConnection, CallbackAndDerivative) {
  const Chain chain(6, 2, 0.2);
  const auto metric = viscous_model(chain, 2.0, kAllComponents);
  const CallbackModel callback(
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

TEST(ZpmConnection, RejectsBadParameters) {
  const Chain chain(5, 2, 0.2);
  EXPECT_THROW(viscous_model(chain, 0.0, kAllComponents), std::invalid_argument);
  EXPECT_THROW(mechanical_model(chain, 1.0, -1.0, 1.0, kAllComponents), std::invalid_argument);
  EXPECT_THROW(viscous_model(chain, 2.0, 0u), std::invalid_argument);
  const CallbackModel wrong(chain, [](const Eigen::VectorXd&, Eigen::Matrix3Xd& p) { p.resize(3, 2); }, 7u);
  EXPECT_THROW(evaluate(wrong, Eigen::VectorXd::Zero(4)), std::invalid_argument);
}

namespace {

// Points along every link at Gauss nodes, base frame, from the joint angles by
// planar forward kinematics written here (angles accumulate away from the
// base link, which sits at the origin along x): rows (link, node), 2 columns.
Eigen::MatrixX2d link_points(const Eigen::VectorXd& theta, int n_links, int base, double l,
                             Eigen::VectorXd* angles_out = nullptr) {
  Eigen::VectorXd angle(n_links);
  Eigen::MatrixX2d centre(n_links, 2);
  angle[base] = 0.0;
  centre.row(base).setZero();
  auto along = [&](int i) { return Eigen::RowVector2d(std::cos(angle[i]), std::sin(angle[i])); };
  for (int i = base + 1; i < n_links; ++i) {
    angle[i] = angle[i - 1] + theta[i - 1];
    centre.row(i) = centre.row(i - 1) + 0.5 * l * (along(i - 1) + along(i));
  }
  for (int i = base - 1; i >= 0; --i) {
    angle[i] = angle[i + 1] - theta[i];
    centre.row(i) = centre.row(i + 1) - 0.5 * l * (along(i + 1) + along(i));
  }
  const double node = 0.5 * l * std::sqrt(3.0 / 5.0);
  Eigen::MatrixX2d points(3 * n_links, 2);
  for (int i = 0; i < n_links; ++i)
    for (int k = 0; k < 3; ++k) points.row(3 * i + k) = centre.row(i) + (k - 1) * node * along(i);
  if (angles_out) *angles_out = angle;
  return points;
}

// P by balancing the totals (zero momentum, or zero drag force and torque) of
// point velocities from finite differences of link_points: v = v_b + w z x p
// + (dp/dtheta) theta_dot. density(i, t) maps a velocity on link i, tangent t,
// to its momentum or force per unit length.
template <class Density>
Eigen::Matrix3Xd balanced_map(const Eigen::VectorXd& theta, int n_links, int base, double l, Density density) {
  const int n = n_links - 1;
  Eigen::VectorXd angle;
  const Eigen::MatrixX2d points = link_points(theta, n_links, base, l, &angle);
  const double weights[3] = {5.0 / 18.0 * l, 8.0 / 18.0 * l, 5.0 / 18.0 * l};
  const auto totals = [&](const Eigen::MatrixX2d& velocities) {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (int i = 0; i < n_links; ++i)
      for (int k = 0; k < 3; ++k) {
        const Eigen::Vector2d t(std::cos(angle[i]), std::sin(angle[i]));
        const Eigen::Vector2d f = weights[k] * density(i, t) * velocities.row(3 * i + k).transpose();
        const Eigen::Vector2d p = points.row(3 * i + k).transpose();
        sum += Eigen::Vector3d(f.x(), f.y(), p.x() * f.y() - p.y() * f.x());
      }
    return sum;
  };
  Eigen::Matrix3d of_base;
  for (int c = 0; c < 3; ++c) {
    Eigen::MatrixX2d v(points.rows(), 2);
    for (Eigen::Index r = 0; r < points.rows(); ++r)
      v.row(r) = c == 0 ? Eigen::RowVector2d(1, 0) : c == 1 ? Eigen::RowVector2d(0, 1)
                                                             : Eigen::RowVector2d(-points(r, 1), points(r, 0));
    of_base.col(c) = totals(v);
  }
  Eigen::Matrix3Xd of_joints(3, n);
  const double h = 1e-6;
  for (int j = 0; j < n; ++j) {
    Eigen::VectorXd plus = theta, minus = theta;
    plus[j] += h;
    minus[j] -= h;
    of_joints.col(j) = totals((link_points(plus, n_links, base, l) - link_points(minus, n_links, base, l)) / (2 * h));
  }
  return -of_base.inverse() * of_joints;
}

}  // namespace

// P against momentum and drag balance derived here from the links' motion
// (forward kinematics and finite differences), sharing no formula with the
// connection's metrics and adjoints.
TEST(ZpmConnection, MatchesBalancesOfPointMomentaAndDrags) {
  const int n_links = 7, base = 2;
  const double l = 0.2, k = 3.0;
  const Chain chain(n_links, base, l);
  const Eigen::VectorXd theta = Eigen::VectorXd::LinSpaced(n_links - 1, 0.7, -1.2);
  const auto viscous = viscous_model(chain, k, kAllComponents);
  const Eigen::Matrix3Xd drag = balanced_map(theta, n_links, base, l, [&](int, const Eigen::Vector2d& t) {
    return Eigen::Matrix2d(t * t.transpose() + k * (Eigen::Matrix2d::Identity() - t * t.transpose()));
  });
  EXPECT_LT((evaluate(viscous, theta) - drag).cwiseAbs().maxCoeff(), 1e-8);
  // A base rod three times as heavy as the others (its inertia a rod's: point masses carry no other).
  const auto mechanical = mechanical_model(chain, 1.0, 3.0, 3.0 * l * l / 12.0, kAllComponents);
  const Eigen::Matrix3Xd momentum = balanced_map(theta, n_links, base, l, [&](int i, const Eigen::Vector2d&) {
    return Eigen::Matrix2d((i == base ? 3.0 : 1.0) / l * Eigen::Matrix2d::Identity());
  });
  EXPECT_LT((evaluate(mechanical, theta) - momentum).cwiseAbs().maxCoeff(), 1e-8);
}
