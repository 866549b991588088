// Base reconstruction: reversibility and convergence order.
#include <gtest/gtest.h>

#include <cmath>

#include "zpm/base_integration.hpp"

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
  const auto model = viscous_connection(Chain(13, 6, 1.0 / 13), 10.0, kAllComponents);
  const RowMatrix path = three_shape_path();
  RowMatrix there_and_back(5, 12);
  there_and_back << path, path.row(1), path.row(0);
  const RowMatrix poses = integrate_base(model, there_and_back, Pose2::Zero(), 0.05);
  EXPECT_GT(poses.row(2).norm(), 1e-2);
  EXPECT_LT(poses.row(4).norm(), 1e-12);
}

TEST(BaseIntegration, FourthOrder) {
  const auto model = viscous_connection(Chain(13, 6, 1.0 / 13), 10.0, kAllComponents);
  const RowMatrix path = three_shape_path();
  const Eigen::Vector3d reference = integrate_base(model, path, Pose2::Zero(), 1e-3).row(2);
  double previous = 0.0;
  for (double h : {0.8, 0.4, 0.2}) {
    const double error = (Eigen::Vector3d(integrate_base(model, path, Pose2::Zero(), h).row(2)) - reference).norm();
    if (previous > 0.0) EXPECT_GT(std::log2(previous / error), 3.5) << h;
    previous = error;
  }
}
