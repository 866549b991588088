// The k-d tree against OMPL's linear search (every element's distance
// computed), on random and degenerate point sets, with removals.
#include <gtest/gtest.h>
#include <ompl/datastructures/NearestNeighborsLinear.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "zpm/planning/kd_tree.hpp"

namespace {

struct Points {
  int dimension;
  std::vector<std::vector<double>> coordinates;  // element i's, held apart so that the elements are indices

  double distance(std::size_t a, std::size_t b) const {
    double sum = 0.0;
    for (int j = 0; j < dimension; ++j) sum += std::pow(coordinates[a][j] - coordinates[b][j], 2);
    return std::sqrt(sum);
  }
};

// Adds the points in order, removing some along the way, and after each
// batch compares every query from fresh points with the linear search's.
void expectAgreesWithLinearSearch(const Points& points, std::size_t queries, std::mt19937& rng) {
  zpm::NearestNeighborsKdTree<std::size_t> tree(points.dimension,
                                                [&](const std::size_t& i) { return points.coordinates[i].data(); });
  ompl::NearestNeighborsLinear<std::size_t> linear;
  linear.setDistanceFunction([&](const std::size_t& a, const std::size_t& b) { return points.distance(a, b); });
  const std::size_t n = points.coordinates.size() - queries;  // the last ones are queries only
  std::uniform_int_distribution<std::size_t> pick(0, queries - 1);
  std::vector<std::size_t> got, want;
  for (std::size_t i = 0; i < n; ++i) {
    tree.add(i);
    linear.add(i);
    if (i % 7 == 3) {  // remove an element added earlier
      const std::size_t victim = i / 2;
      EXPECT_EQ(tree.remove(victim), linear.remove(victim));
    }
    if (i % 97 != 0 && i + 1 != n) continue;
    ASSERT_EQ(tree.size(), linear.size());
    tree.list(got);
    linear.list(want);
    std::sort(got.begin(), got.end());
    std::sort(want.begin(), want.end());
    ASSERT_EQ(got, want);
    for (int k = 0; k < 5; ++k) {
      const std::size_t q = n + pick(rng);
      const std::size_t nearest = tree.nearest(q);
      EXPECT_DOUBLE_EQ(points.distance(nearest, q), points.distance(linear.nearest(q), q));
      tree.nearestK(q, 5, got);
      linear.nearestK(q, 5, want);
      ASSERT_EQ(got.size(), want.size());
      for (std::size_t r = 0; r < got.size(); ++r)
        EXPECT_DOUBLE_EQ(points.distance(got[r], q), points.distance(want[r], q));
      const double radius = 1.5 * points.distance(want.back(), q);
      tree.nearestR(q, radius, got);
      linear.nearestR(q, radius, want);
      ASSERT_EQ(got.size(), want.size());
      for (std::size_t r = 0; r < got.size(); ++r)
        EXPECT_DOUBLE_EQ(points.distance(got[r], q), points.distance(want[r], q));
    }
  }
}

}  // namespace

TEST(NearestNeighborsKdTree, AgreesWithLinearSearchOnRandomPoints) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> uniform(-3.0, 3.0);
  for (int dimension : {1, 2, 7, 51}) {
    Points points{dimension, {}};
    for (int i = 0; i < 2000; ++i) {
      std::vector<double> x(dimension);
      for (double& v : x) v = uniform(rng);
      points.coordinates.push_back(x);
    }
    expectAgreesWithLinearSearch(points, 100, rng);
  }
}

// As a planner adds vertices: along a curve, one coordinate increasing (an
// insertion order that unbalances a tree split as it grows), repeated points,
// and queries far from every point.
TEST(NearestNeighborsKdTree, AgreesWithLinearSearchAlongACurveWithRepeats) {
  std::mt19937 rng(5);
  std::normal_distribution<double> normal(0.0, 1.0);
  Points points{7, {}};
  for (int i = 0; i < 1500; ++i) {
    std::vector<double> x(7);
    for (int j = 0; j < 7; ++j) x[j] = std::sin(0.01 * i * (j + 1)) + 0.001 * i;
    points.coordinates.push_back(x);
    if (i % 5 == 0) points.coordinates.push_back(x);  // the same point again
  }
  for (int i = 0; i < 100; ++i) {
    std::vector<double> x(7);
    for (double& v : x) v = 10.0 * normal(rng);
    points.coordinates.push_back(x);
  }
  expectAgreesWithLinearSearch(points, 100, rng);
}

TEST(NearestNeighborsKdTree, RefusesANearestQueryWhenEmpty) {
  const std::vector<double> origin(3, 0.0);
  zpm::NearestNeighborsKdTree<int> tree(3, [&](const int&) { return origin.data(); });
  EXPECT_THROW(tree.nearest(0), ompl::Exception);
  tree.add(1);
  EXPECT_EQ(tree.nearest(0), 1);
  EXPECT_TRUE(tree.remove(1));
  EXPECT_FALSE(tree.remove(1));
  EXPECT_THROW(tree.nearest(0), ompl::Exception);
  EXPECT_THROW(zpm::NearestNeighborsKdTree<int>(0, [&](const int&) { return origin.data(); }), ompl::Exception);
}
