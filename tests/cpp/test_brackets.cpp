// The planner's ranking estimate: brackets taken once at a vertex order its
// neighbours as the midpoint estimate of each pair does.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <vector>

#include "zpm/manifold/brackets.hpp"
#include "zpm/planar/perturbation_model.hpp"

using namespace zpm;

namespace {

std::vector<double> ranks(const std::vector<double>& values) {
  std::vector<int> order(values.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return values[a] < values[b]; });
  std::vector<double> rank(values.size());
  for (std::size_t r = 0; r < order.size(); ++r) rank[order[r]] = static_cast<double>(r);
  return rank;
}

double spearman(const std::vector<double>& x, const std::vector<double>& y) {
  const std::vector<double> a = ranks(x), b = ranks(y);
  const double mean = 0.5 * static_cast<double>(a.size() - 1);
  double ab = 0.0, aa = 0.0, bb = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    ab += (a[i] - mean) * (b[i] - mean);
    aa += (a[i] - mean) * (a[i] - mean);
    bb += (b[i] - mean) * (b[i] - mean);
  }
  return ab / std::sqrt(aa * bb);
}

}  // namespace

TEST(ZpmDistanceEstimate, BracketsAtTheVertexRankNeighboursAsTheMidpointEstimateDoes) {
  const auto model = viscous_model(Chain(13, 6, 1.0 / 13), 10.0, kAllComponents);
  const int n = model.n_joints();
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> shape(-1.2, 1.2), direction(-1.0, 1.0), radius(0.05, 0.4);
  ZpmDistanceEstimate estimate(model);
  for (int vertex = 0; vertex < 4; ++vertex) {
    Eigen::VectorXd a(n);
    for (int j = 0; j < n; ++j) a(j) = shape(rng);
    estimate.at(a);
    std::vector<double> from_vertex, from_midpoint, euclidean;
    for (int k = 0; k < 40; ++k) {  // neighbours as a planner's radius query returns them
      Eigen::VectorXd d(n);
      for (int j = 0; j < n; ++j) d(j) = direction(rng);
      const Eigen::VectorXd b = a + radius(rng) * d.normalized();
      from_vertex.push_back(estimate.of(b - a).total());
      from_midpoint.push_back(zpm_distance(model, a, b).total());
      euclidean.push_back((b - a).norm());
    }
    EXPECT_GT(spearman(from_vertex, from_midpoint), 0.9) << "vertex " << vertex;
    // The ranking is not the Euclidean one it replaces.
    EXPECT_LT(spearman(euclidean, from_midpoint), 0.9) << "vertex " << vertex;
  }
}

TEST(ZpmDistanceEstimate, AtANewShapeTakesItsBracketsAndAtTheSameShapeKeepsThem) {
  const auto model = viscous_model(Chain(13, 6, 1.0 / 13), 10.0, kAllComponents);
  const int n = model.n_joints();
  const Eigen::VectorXd a = Eigen::VectorXd::LinSpaced(n, -0.8, 0.9), b = 0.7 * a.reverse();
  const Eigen::VectorXd gap = 0.05 * Eigen::VectorXd::LinSpaced(n, 1.0, -0.5).normalized();
  ZpmDistanceEstimate estimate(model), fresh_a(model), fresh_b(model);
  fresh_a.at(a);
  fresh_b.at(b);
  estimate.at(a);
  estimate.at(a);
  EXPECT_EQ(estimate.of(gap).total(), fresh_a.of(gap).total());
  estimate.at(b);
  EXPECT_EQ(estimate.of(gap).total(), fresh_b.of(gap).total());
  EXPECT_NE(fresh_a.of(gap).total(), fresh_b.of(gap).total());
  estimate.at(a);
  EXPECT_EQ(estimate.of(gap).total(), fresh_a.of(gap).total());
}

TEST(ZpmDistanceEstimate, LowerBoundStaysBelowTheEstimateAndIsTheEstimateForHorizontalGaps) {
  const auto model = viscous_model(Chain(13, 6, 1.0 / 13), 10.0, kAllComponents);
  const int n = model.n_joints();
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> shape(-1.2, 1.2), direction(-1.0, 1.0), radius(0.01, 0.4);
  ZpmDistanceEstimate estimate(model);
  double least_vertical_share = 1.0;  // of the bound in the estimate, for gaps across the ZPM
  for (int vertex = 0; vertex < 4; ++vertex) {
    Eigen::VectorXd a(n);
    for (int j = 0; j < n; ++j) a(j) = shape(rng);
    estimate.at(a);
    const Eigen::MatrixXd& basis = estimate.basis();
    for (int k = 0; k < 30; ++k) {
      Eigen::VectorXd d(n);
      for (int j = 0; j < n; ++j) d(j) = direction(rng);
      const Eigen::VectorXd gap = radius(rng) * d.normalized();
      const Eigen::VectorXd horizontal = basis * (basis.transpose() * gap), vertical = gap - horizontal;
      for (const Eigen::VectorXd& g : {gap, vertical}) {
        const double bound = estimate.lower_bound(g), total = estimate.of(g).total();
        EXPECT_LE(bound, total * (1.0 + 1e-12)) << "vertex " << vertex << ", gap " << k;
        EXPECT_GE(bound, estimate.of(g).horizontal * (1.0 - 1e-12));
      }
      least_vertical_share =
          std::min(least_vertical_share, estimate.lower_bound(vertical) / estimate.of(vertical).total());
      EXPECT_NEAR(estimate.lower_bound(horizontal), estimate.of(horizontal).total(), 1e-12);
    }
  }
  // Across the ZPM the bound is no mere zero: it prices part of every loop.
  EXPECT_GT(least_vertical_share, 0.0);
}
