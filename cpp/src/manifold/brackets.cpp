#include "zpm/manifold/brackets.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "zpm/math/checks.hpp"

namespace zpm {

namespace {
// Singular values of F below this fraction of the largest count as zero: far
// above rounding, far below the brackets' spread on the scenes.
constexpr double kBracketRankTolerance = 1e-6;
// A gap counts as reached when the least-squares area leaves less than this
// fraction of it unexplained.
constexpr double kReachedTolerance = 1e-6;
// A vertical part this small (rad) is rounding, or below what the connector
// resolves (it lands within 1e-10 rad): no loop is needed for it.
constexpr double kNegligibleGap = 1e-10;

// The length of the shortest closed loop whose area matrix has this nuclear
// norm: L^2 = 2 pi ||A||_*.
double loop_length(double nuclear_norm) { return std::sqrt(2.0 * M_PI * nuclear_norm); }

// The sum of a matrix's singular values, as the square roots of its Gram
// matrix's eigenvalues: a symmetric eigensolve, several times cheaper than
// an SVD, and exact to ~1e-8 of the largest value (a square root of rounding).
double nuclear_norm(const Eigen::MatrixXd& a) {
  const Eigen::MatrixXd gram = a.transpose() * a;
  return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(gram, Eigen::EigenvaluesOnly)
      .eigenvalues()
      .cwiseMax(0.0)
      .cwiseSqrt()
      .sum();
}

struct Brackets {
  BracketCurvature geometry;
  Eigen::MatrixXd s_pinv;  // S+, n x r
};

Brackets brackets_at(const PerturbationMap& map, const Eigen::VectorXd& q, double rank_tolerance,
                     PerturbationMap::Scratch& scratch) {
  const int n = map.n_joints(), r = map.n_selected();
  Eigen::MatrixXd s(r, n), ds(r, n * n);
  map.selected_rows_derivative(q, scratch, s, ds);
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(s, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::VectorXd& sigma = svd.singularValues();
  Brackets out;
  BracketCurvature& g = out.geometry;
  g.missing = sigma(0) > 0.0 ? static_cast<int>((sigma.array() > rank_tolerance * sigma(0)).count()) : 0;
  out.s_pinv = svd.matrixV().leftCols(g.missing) * sigma.head(g.missing).cwiseInverse().asDiagonal() *
               svd.matrixU().leftCols(g.missing).transpose();
  g.basis = svd.matrixV().rightCols(n - g.missing);
  const int k = static_cast<int>(g.basis.cols());
  // dS along each basis vector, then the vertical part of each pair's bracket.
  std::vector<Eigen::MatrixXd> along(k, Eigen::MatrixXd::Zero(r, n));
  for (int i = 0; i < k; ++i)
    for (int j = 0; j < n; ++j) along[i] += g.basis(j, i) * ds.middleCols(static_cast<Eigen::Index>(j) * n, n);
  g.vertical.resize(n, k * (k - 1) / 2);
  for (int i = 0, column = 0; i < k; ++i)
    for (int j = i + 1; j < k; ++j, ++column)
      g.vertical.col(column) = out.s_pinv * (along[j] * g.basis.col(i) - along[i] * g.basis.col(j));
  return out;
}

}  // namespace

BracketCurvature bracket_curvature(const PerturbationMap& map, const Eigen::Ref<const Eigen::VectorXd>& q,
                                 double rank_tolerance) {
  require_size("q", q.size(), map.n_joints());
  require_finite("q", q);
  BracketCurvature g = brackets_at(map, q, rank_tolerance, *map.make_scratch()).geometry;
  if (g.vertical.cols() > 0) {  // not in brackets_at: zpm_distance needs no rank
    g.singular_values = Eigen::JacobiSVD<Eigen::MatrixXd>(g.vertical).singularValues();
    g.rank = g.singular_values(0) > 0.0
                 ? static_cast<int>((g.singular_values.array() > kBracketRankTolerance * g.singular_values(0)).count())
                 : 0;
  }
  return g;
}

ZpmDistance zpm_distance(const PerturbationMap& map, const Eigen::Ref<const Eigen::VectorXd>& a,
                         const Eigen::Ref<const Eigen::VectorXd>& b, double rank_tolerance) {
  require_size("a", a.size(), map.n_joints());
  require_finite("a", a);
  require_size("b", b.size(), map.n_joints());
  require_finite("b", b);
  ZpmDistanceEstimate estimate(map, rank_tolerance);
  estimate.at(0.5 * (a + b));
  return estimate.of(b - a);
}

ZpmDistanceEstimate::ZpmDistanceEstimate(const PerturbationMap& map, double rank_tolerance)
    : map_(&map), rank_tolerance_(rank_tolerance), scratch_(map.make_scratch()) {}

void ZpmDistanceEstimate::at(const Eigen::Ref<const Eigen::VectorXd>& q) {
  // ZPM-RRT* asks at a new vertex when it rewires and again when it joins.
  if (shape_.size() == q.size() && shape_ == q) return;
  Brackets at = brackets_at(*map_, q, rank_tolerance_, *scratch_);
  basis_ = std::move(at.geometry.basis);
  brackets_ = std::move(at.geometry.vertical);
  largest_bracket_ = 0.0;
  if (brackets_.cols() > 0) {  // a ZPM of one dimension has no brackets
    vertical_.compute(brackets_);
    // F F^T is n x n where F has up to k (k - 1) / 2 columns.
    largest_bracket_ = std::sqrt(std::max(
        0.0, Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(brackets_ * brackets_.transpose(), Eigen::EigenvaluesOnly)
                 .eigenvalues()
                 .maxCoeff()));
  }
  shape_ = q;
}

Eigen::VectorXd ZpmDistanceEstimate::across(const Eigen::Ref<const Eigen::VectorXd>& gap,
                                            Eigen::VectorXd& along) const {
  along.noalias() = basis_.transpose() * gap;
  return gap - basis_ * along;
}

bool ZpmDistanceEstimate::loop_areas(const Eigen::Ref<const Eigen::VectorXd>& gap, Eigen::MatrixXd& areas) const {
  Eigen::VectorXd along;
  const Eigen::VectorXd vertical = across(gap, along);
  return vertical.norm() > kNegligibleGap && areas_for(vertical, areas);
}

bool ZpmDistanceEstimate::areas_for(const Eigen::VectorXd& vertical, Eigen::MatrixXd& areas) const {
  const int k = static_cast<int>(basis_.cols());
  if (k < 2) return false;
  const Eigen::VectorXd area = vertical_.solve(vertical);
  if ((brackets_ * area - vertical).norm() > kReachedTolerance * vertical.norm()) return false;
  areas = Eigen::MatrixXd::Zero(k, k);
  for (int i = 0, column = 0; i < k; ++i)
    for (int j = i + 1; j < k; ++j, ++column) areas(i, j) = area(column), areas(j, i) = -area(column);
  return true;
}

ZpmDistance ZpmDistanceEstimate::of(const Eigen::Ref<const Eigen::VectorXd>& gap) const {
  ZpmDistance out;
  Eigen::VectorXd along;
  const Eigen::VectorXd vertical = across(gap, along);
  out.horizontal = along.norm();
  out.vertical = vertical.norm();
  if (out.vertical <= kNegligibleGap) return out;
  Eigen::MatrixXd areas;
  out.loop = areas_for(vertical, areas) ? loop_length(nuclear_norm(areas)) : std::numeric_limits<double>::infinity();
  return out;
}

double ZpmDistanceEstimate::lower_bound(const Eigen::Ref<const Eigen::VectorXd>& gap) const {
  Eigen::VectorXd along;
  const double vertical = across(gap, along).norm();
  if (vertical <= kNegligibleGap || largest_bracket_ <= 0.0) return along.norm();
  // A skew matrix's singular values come in pairs, so ||A||_* >= sqrt(2) ||A||_F
  // = 2 |area|; and |area| >= |F area| / sigma_max(F), F area within
  // kReachedTolerance of the vertical part where that part is reached.
  const double least_area = 2.0 * (1.0 - kReachedTolerance) * vertical / largest_bracket_;
  return along.norm() + loop_length(least_area);
}

}  // namespace zpm
