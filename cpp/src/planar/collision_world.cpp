#include "zpm/planar/collision_world.hpp"
#include "zpm/math/checks.hpp"

#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>

#include <algorithm>
#include <cmath>
#include <utility>
#include <limits>
#include <stdexcept>

namespace zpm {

namespace {

// std::hypot guards against overflow at a cost we do not need for lengths of order 1.
inline double planar_norm(double dx, double dy) { return std::sqrt(dx * dx + dy * dy); }

// A capsule's axis is its local z; the link runs along its local x.
fcl::Transform3d link_transform(double x, double y, double angle) {
  fcl::Transform3d t = fcl::Transform3d::Identity();
  t.translation() << x, y, 0.0;
  t.linear() = (Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(0.5 * M_PI, Eigen::Vector3d::UnitY()))
                   .toRotationMatrix();
  return t;
}

}  // namespace

CollisionWorld::CollisionWorld(const Chain& chain, const Eigen::Ref<const RowMatrix>& obstacles,
                               double link_radius, const Eigen::Ref<const RowMatrix>& joint_limits,
                               const Pose2& base_pose)
    : chain_(chain),
      obstacles_in_world_(obstacles),
      obstacles_(obstacles.rows(), 3),
      base_pose_(base_pose),
      limits_(joint_limits),
      link_radius_(link_radius) {
  if (obstacles.cols() != 3) throw std::invalid_argument("obstacles must have 3 columns (x, y, r)");
  if (!obstacles.allFinite() || (obstacles.rows() > 0 && obstacles.col(2).minCoeff() < 0.0))
    throw std::invalid_argument("obstacles must be finite with radius >= 0");
  if (!(link_radius >= 0.0) || !std::isfinite(link_radius))
    throw std::invalid_argument("link_radius must be finite and >= 0");
  if (joint_limits.rows() != chain.n_joints() || joint_limits.cols() != 2)
    throw std::invalid_argument("joint_limits must be (n_joints, 2)");
  if (joint_limits.hasNaN() || (joint_limits.col(0).array() > joint_limits.col(1).array()).any())
    throw std::invalid_argument("joint_limits must have lower <= upper");
  if (!base_pose.allFinite()) throw std::invalid_argument("base_pose must be finite");

  const Pose2 to_base = inverse(base_pose);
  link_shape_ = std::make_shared<fcl::Capsuled>(link_radius, chain.link_length);
  for (Eigen::Index k = 0; k < obstacles.rows(); ++k) {
    const Pose2 centre = compose(to_base, Pose2(obstacles(k, 0), obstacles(k, 1), 0.0));
    obstacles_.row(k) << centre.x(), centre.y(), obstacles(k, 2);
    obstacle_shapes_.push_back(std::make_shared<fcl::Sphered>(obstacles(k, 2)));
    fcl::Transform3d t = fcl::Transform3d::Identity();
    t.translation() << centre.x(), centre.y(), 0.0;
    obstacle_transforms_.push_back(t);
  }
}

CollisionWorld::Scratch::Scratch(const CollisionWorld& world)
    : state(world.chain_),
      shape(world.chain_.n_joints()),
      turned(world.chain_.n_joints() + 1),
      link_transforms(world.chain_.n_links, fcl::Transform3d::Identity()) {}

bool CollisionWorld::within_limits(const Eigen::Ref<const Eigen::VectorXd>& theta) const {
  return (theta.array() >= limits_.col(0).array()).all() && (theta.array() <= limits_.col(1).array()).all();
}

void CollisionWorld::place_links(const Eigen::Ref<const Eigen::VectorXd>& theta, Scratch& query) const {
  forward_kinematics(chain_, theta, query.state);
  const auto& p = query.state.link_poses;
  for (int i = 0; i < chain_.n_links; ++i) query.link_transforms[i] = link_transform(p(0, i), p(1, i), p(2, i));
}

bool CollisionWorld::touches(const fcl::CollisionGeometryd& a, const fcl::Transform3d& ta,
                             const fcl::CollisionGeometryd& b, const fcl::Transform3d& tb, Scratch& query) const {
  static const fcl::CollisionRequestd request;  // one contact, no contact details
  query.result.clear();
  return fcl::collide(&a, ta, &b, tb, request, query.result) > 0;
}

bool CollisionWorld::is_valid(const Eigen::Ref<const Eigen::VectorXd>& theta, ShapeValidity::Scratch& scratch) const {
  auto& query = static_cast<Scratch&>(scratch);
  require_size("theta", theta.size(), chain_.n_joints());
  require_finite("theta", theta);
  if (!within_limits(theta)) return false;
  place_links(theta, query);
  const auto& p = query.state.link_poses;
  // Broad phase: a link lies inside the circle of radius l/2 + link_radius
  // about its centre, so pairs whose circles are apart cannot touch.
  const double reach = 0.5 * chain_.link_length + link_radius_;
  for (int i = 0; i < chain_.n_links; ++i) {
    for (Eigen::Index k = 0; k < obstacles_.rows(); ++k) {
      const double gap = planar_norm(p(0, i) - obstacles_(k, 0), p(1, i) - obstacles_(k, 1));
      if (gap > reach + obstacles_(k, 2)) continue;
      if (touches(*link_shape_, query.link_transforms[i], *obstacle_shapes_[k], obstacle_transforms_[k], query))
        return false;
    }
    for (int j = i + 2; j < chain_.n_links; ++j) {
      if (planar_norm(p(0, i) - p(0, j), p(1, i) - p(1, j)) > 2.0 * reach) continue;
      if (touches(*link_shape_, query.link_transforms[i], *link_shape_, query.link_transforms[j], query))
        return false;
    }
  }
  return true;
}

namespace {

// Distance from point p to the segment [a, b] in the plane.
double point_segment_distance(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double length2 = ab.squaredNorm();
  const double t = length2 > 0.0 ? std::clamp((p - a).dot(ab) / length2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

double cross(const Eigen::Vector2d& u, const Eigen::Vector2d& v) { return u.x() * v.y() - u.y() * v.x(); }

// Distance between the segments [a, b] and [c, d] in the plane (0 if they cross).
double segment_distance(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c,
                        const Eigen::Vector2d& d) {
  const double s1 = cross(b - a, c - a), s2 = cross(b - a, d - a), s3 = cross(d - c, a - c), s4 = cross(d - c, b - c);
  if (((s1 > 0.0 && s2 < 0.0) || (s1 < 0.0 && s2 > 0.0)) && ((s3 > 0.0 && s4 < 0.0) || (s3 < 0.0 && s4 > 0.0)))
    return 0.0;
  return std::min({point_segment_distance(a, c, d), point_segment_distance(b, c, d), point_segment_distance(c, a, b),
                   point_segment_distance(d, a, b)});
}

// FCL's unsigned query takes its closed forms for sphere-capsule and
// capsule-capsule (exact, fast). Its signed query goes through GJK/EPA, which
// is slow and inexact on crossing capsules, so pairs
// that overlap (unsigned < 0) get the planar closed form instead: distance
// between the axes less the radii. That is the exact penetration depth unless
// two link axes cross, where it gives -(r_a + r_b), a bound.
double unsigned_distance(const fcl::CollisionGeometryd& a, const fcl::Transform3d& ta,
                         const fcl::CollisionGeometryd& b, const fcl::Transform3d& tb) {
  static const fcl::DistanceRequestd request;
  fcl::DistanceResultd result;
  return fcl::distance(&a, ta, &b, tb, request, result);
}

}  // namespace

std::pair<Eigen::Vector2d, Eigen::Vector2d> CollisionWorld::link_axis(int i, const Scratch& query) const {
  const auto& p = query.state.link_poses;
  const Eigen::Vector2d centre(p(0, i), p(1, i));
  const Eigen::Vector2d half = 0.5 * chain_.link_length * Eigen::Vector2d(std::cos(p(2, i)), std::sin(p(2, i)));
  return {centre - half, centre + half};
}

double CollisionWorld::pair_distance(int i, int k, Scratch& query) const {
  const double d = unsigned_distance(*link_shape_, query.link_transforms[i], *link_shape_, query.link_transforms[k]);
  if (d >= 0.0) return d;
  const auto [a, b] = link_axis(i, query);
  const auto [c, e] = link_axis(k, query);
  return segment_distance(a, b, c, e) - 2.0 * link_radius_;
}

double CollisionWorld::obstacle_distance(int i, Eigen::Index k, Scratch& query) const {
  const double d = unsigned_distance(*link_shape_, query.link_transforms[i], *obstacle_shapes_[k], obstacle_transforms_[k]);
  if (d >= 0.0) return d;
  const auto [a, b] = link_axis(i, query);
  return point_segment_distance(Eigen::Vector2d(obstacles_(k, 0), obstacles_(k, 1)), a, b) - link_radius_ -
         obstacles_(k, 2);
}

double CollisionWorld::clearance(const Eigen::Ref<const Eigen::VectorXd>& theta, ShapeValidity::Scratch& scratch) const {
  auto& query = static_cast<Scratch&>(scratch);
  require_size("theta", theta.size(), chain_.n_joints());
  require_finite("theta", theta);
  place_links(theta, query);
  double least = std::numeric_limits<double>::infinity();
  // Pairs whose bounding circles are farther apart than the least gap so far
  // cannot hold the minimum; skipping them keeps the result exact.
  const auto& p = query.state.link_poses;
  const double reach = 0.5 * chain_.link_length + link_radius_;
  for (int i = 0; i < chain_.n_links; ++i) {
    for (Eigen::Index k = 0; k < obstacles_.rows(); ++k) {
      const double bound = planar_norm(p(0, i) - obstacles_(k, 0), p(1, i) - obstacles_(k, 1)) - reach - obstacles_(k, 2);
      if (bound < least) least = std::min(least, obstacle_distance(i, k, query));
    }
    for (int j = i + 2; j < chain_.n_links; ++j) {
      if (planar_norm(p(0, i) - p(0, j), p(1, i) - p(1, j)) - 2.0 * reach < least)
        least = std::min(least, pair_distance(i, j, query));
    }
  }
  return least;
}

int CollisionWorld::certify(const Eigen::VectorXd& a, const Eigen::VectorXd& b, Scratch& query) const {
  const int n = chain_.n_joints(), base = chain_.base_link;
  const double l = chain_.link_length;
  auto& turned = query.turned;  // turned[j] = sum of |delta theta| over joints < j
  turned[0] = 0.0;
  for (int j = 0; j < n; ++j) turned[j + 1] = turned[j] + std::abs(b[j] - a[j]);
  place_links(a, query);
  const auto& p = query.state.link_poses;
  const double reach = 0.5 * l + link_radius_;
  int verdict = 1;
  auto check = [&](double bounding_gap, double bound, auto&& exact) {
    if (bounding_gap > bound) return true;
    const double d = exact();
    if (d < kContactTolerance) return false;
    if (d <= bound) verdict = -1;
    return true;
  };
  for (int i = 0; i < chain_.n_links; ++i) {
    // Joints between the base and link i, levers up to the chain length |i - base| l.
    const double turn = i > base ? turned[i] - turned[base] : turned[base] - turned[i];
    const double link_bound = std::abs(i - base) * l * turn;
    for (Eigen::Index k = 0; k < obstacles_.rows(); ++k) {
      const double gap = planar_norm(p(0, i) - obstacles_(k, 0), p(1, i) - obstacles_(k, 1)) - reach - obstacles_(k, 2);
      if (!check(gap, link_bound, [&] { return obstacle_distance(i, k, query); })) return 0;
    }
    for (int j = i + 2; j < chain_.n_links; ++j) {
      // Joints i..j-1, levers up to (j - i) l.
      const double pair_bound = (j - i) * l * (turned[j] - turned[i]);
      const double gap = planar_norm(p(0, i) - p(0, j), p(1, i) - p(1, j)) - 2.0 * reach;
      if (!check(gap, pair_bound, [&] { return pair_distance(i, j, query); })) return 0;
    }
  }
  return verdict;
}

bool CollisionWorld::is_motion_valid(const Eigen::Ref<const Eigen::VectorXd>& a,
                                     const Eigen::Ref<const Eigen::VectorXd>& b, ShapeValidity::Scratch& scratch,
                                     double* last_valid) const {
  auto& query = static_cast<Scratch&>(scratch);
  auto part = [&](const Eigen::VectorXd& from, const Eigen::VectorXd& to) { return certify(from, to, query); };
  return certify_motion(*this, a, b, query, part, kMaxBisections, last_valid);
}

}  // namespace zpm
