// Base reconstruction: reversibility, and fourth-order convergence to an independent RK4 reference.
#include <gtest/gtest.h>

#include <cmath>

#include "zpm/manifold/base_integration.hpp"
#include "zpm/planar/perturbation_model.hpp"

using namespace zpm;

namespace {

RowMatrix three_shape_path() {
  RowMatrix path(3, 12);
  for (int j = 0; j < 12; ++j) {
    path(0, j) = (j == 3 || j == 9) ? M_PI / 2 : 0.0;
    path(1, j) = 0.5 * std::sin(j);
    path(2, j) = -0.4 * std::cos(2.0 * j);
  }
  return path;
}

}  // namespace

TEST(BaseIntegration, ReversedPathUndoesTheMotion) {
  const auto model = viscous_model(Chain(13, 6, 1.0 / 13), 10.0, kAllComponents);
  const RowMatrix path = three_shape_path();
  RowMatrix there_and_back(5, 12);
  there_and_back << path, path.row(1), path.row(0);
  const std::vector<Pose2> poses = integrate_base(model, there_and_back, Pose2::Zero(), 0.05);
  EXPECT_GT(poses[2].norm(), 1e-2);
  EXPECT_LT(poses[4].norm(), 1e-12);
}

namespace {

// The world-frame ODE x' = R(psi) xi_xy, psi' = xi_psi by classical RK4 at
// 20000 steps per segment: a reference that shares nothing with the Magnus
// steps and SE(2) exponentials under test but P itself.
Eigen::Vector3d world_frame_rk4(const PerturbationModel& model, const RowMatrix& path) {
  ChainData state(model.chain());
  Eigen::Matrix3Xd p(3, path.cols());
  Eigen::Vector3d g = Eigen::Vector3d::Zero();
  const int steps = 20000;
  for (Eigen::Index r = 0; r + 1 < path.rows(); ++r) {
    const Eigen::VectorXd a = path.row(r).transpose(), delta = (path.row(r + 1) - path.row(r)).transpose();
    const auto rate = [&](double t, const Eigen::Vector3d& at) {
      model.perturbation_map(a + t * delta, state, p);
      const Eigen::Vector3d xi = p * delta;
      return Eigen::Vector3d(std::cos(at.z()) * xi.x() - std::sin(at.z()) * xi.y(),
                             std::sin(at.z()) * xi.x() + std::cos(at.z()) * xi.y(), xi.z());
    };
    const double h = 1.0 / steps;
    for (int k = 0; k < steps; ++k) {
      const double t = k * h;
      const Eigen::Vector3d k1 = rate(t, g), k2 = rate(t + h / 2, g + h / 2 * k1), k3 = rate(t + h / 2, g + h / 2 * k2),
                            k4 = rate(t + h, g + h * k3);
      g += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    }
  }
  return g;
}

}  // namespace

// Fourth-order convergence to the independent reference: a self-convergence
// test would also pass for an integrator converging to a wrong pose.
TEST(BaseIntegration, FourthOrder) {
  const auto model = viscous_model(Chain(13, 6, 1.0 / 13), 10.0, kAllComponents);
  const RowMatrix path = three_shape_path();
  const Eigen::Vector3d reference = world_frame_rk4(model, path);
  EXPECT_LT((integrate_base(model, path, Pose2::Zero(), 1e-3)[2] - reference).norm(), 1e-11);
  double previous = 0.0;
  for (double h : {0.8, 0.4, 0.2}) {
    const double error = (integrate_base(model, path, Pose2::Zero(), h)[2] - reference).norm();
    if (previous > 0.0) EXPECT_GT(std::log2(previous / error), 3.5) << h;
    previous = error;
  }
}
