#include "zpm/spatial/spatial_collision_world.hpp"

#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/convex.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "zpm/math/checks.hpp"

namespace zpm {

namespace {

std::shared_ptr<fcl::CollisionGeometryd> geometry(const CollisionShape& shape) {
  std::shared_ptr<fcl::CollisionGeometryd> out;
  switch (shape.kind) {
    case CollisionShape::Kind::kSphere: out = std::make_shared<fcl::Sphered>(shape.size.x()); break;
    case CollisionShape::Kind::kBox:
      out = std::make_shared<fcl::Boxd>(shape.size.x(), shape.size.y(), shape.size.z());
      break;
    case CollisionShape::Kind::kCylinder: out = std::make_shared<fcl::Cylinderd>(shape.size.x(), shape.size.y()); break;
    case CollisionShape::Kind::kCapsule: out = std::make_shared<fcl::Capsuled>(shape.size.x(), shape.size.y()); break;
    case CollisionShape::Kind::kMesh: {
      const TriangleMesh hull = convex_hull(*shape.mesh);
      auto faces = std::make_shared<std::vector<int>>();
      for (const auto& t : hull.triangles) faces->insert(faces->end(), {3, t.x(), t.y(), t.z()});
      out = std::make_shared<fcl::Convexd>(std::make_shared<const std::vector<Eigen::Vector3d>>(hull.vertices),
                                           static_cast<int>(hull.triangles.size()), faces);
      break;
    }
  }
  out->computeLocalAABB();
  return out;
}

fcl::Transform3d transform(const Pose3& pose) {
  fcl::Transform3d t = fcl::Transform3d::Identity();
  t.linear() = pose.rotation;
  t.translation() = pose.translation;
  return t;
}

}  // namespace

SpatialCollisionWorld::SpatialCollisionWorld(std::shared_ptr<const SpatialTree> tree, std::vector<CollisionShape> robot,
                                             std::vector<CollisionShape> obstacles,
                                             const Eigen::Ref<const RowMatrix>& joint_limits, const Pose3& base_pose)
    : tree_(std::move(tree)), robot_(std::move(robot)), obstacles_(std::move(obstacles)), limits_(joint_limits),
      base_pose_(base_pose) {
  if (!tree_) throw std::invalid_argument("tree must not be null");
  const int n = tree_->n_joints();
  require_shape("joint_limits", limits_.rows(), limits_.cols(), n, 2);
  require_finite("joint_limits", limits_);
  if ((limits_.col(0).array() > limits_.col(1).array()).any())
    throw std::invalid_argument("joint_limits: lower must not exceed upper");
  CollisionShape pose_check;
  pose_check.size.x() = 1.0;
  pose_check.placement = base_pose;
  check_shape(pose_check, "base_pose");
  const Pose3 to_base = inverse(base_pose);
  for (std::size_t s = 0; s < robot_.size(); ++s) {
    const std::string what = "robot shape " + std::to_string(s);
    check_shape(robot_[s], what);
    if (robot_[s].body < 0 || robot_[s].body >= tree_->n_bodies())
      throw std::invalid_argument(what + ": body out of range");
    robot_geometry_.push_back(geometry(robot_[s]));
    const auto& g = *robot_geometry_.back();
    robot_centres_.push_back(robot_[s].placement.rotation * g.aabb_center + robot_[s].placement.translation);
    robot_radii_.push_back(g.aabb_radius);
  }
  for (std::size_t k = 0; k < obstacles_.size(); ++k) {
    check_shape(obstacles_[k], "obstacle " + std::to_string(k));
    obstacle_geometry_.push_back(geometry(obstacles_[k]));
    const auto& g = *obstacle_geometry_.back();
    const Pose3 in_base = compose(to_base, obstacles_[k].placement);
    obstacle_transforms_.push_back(transform(in_base));
    obstacle_centres_.push_back(in_base.rotation * g.aabb_center + in_base.translation);
    obstacle_radii_.push_back(g.aabb_radius);
  }
  // offset[b]: |the offset of body b's origin in its parent's frame|.
  std::vector<double> offset(tree_->n_bodies(), 0.0);
  for (int b = 1; b < tree_->n_bodies(); ++b) offset[b] = tree_->joint(b - 1).placement.translation.norm();
  // Levers of the joints from body `body` up to, not including, body `stop`,
  // for a shape reaching `reach` from its body's origin.
  auto levers_up = [&](int body, int stop, double reach, std::vector<std::pair<int, double>>& out) {
    double below = 0.0;  // joint offsets from the current body down to `body`
    for (int b = body; b != stop && b > 0; b = tree_->parent(b)) {
      out.emplace_back(b - 1, below + reach);
      below += offset[b];
    }
  };
  auto ancestors = [&](int body) {
    std::vector<int> chain;
    for (int b = body; b >= 0; b = tree_->parent(b)) chain.push_back(b);
    return chain;
  };
  auto reach = [&](int s) { return robot_centres_[s].norm() + robot_radii_[s]; };
  for (int s = 0; s < static_cast<int>(robot_.size()); ++s) {
    const int i = robot_[s].body;
    for (int t = s + 1; t < static_cast<int>(robot_.size()); ++t) {
      const int k = robot_[t].body;
      if (i == k || tree_->parent(i) == k || tree_->parent(k) == i) continue;
      const std::vector<int> up_i = ancestors(i), up_k = ancestors(k);
      int common = 0;
      for (int b : up_i)
        if (std::find(up_k.begin(), up_k.end(), b) != up_k.end()) {
          common = b;
          break;
        }
      Pair pair{s, t, false, {}};
      levers_up(i, common, reach(s), pair.levers);
      levers_up(k, common, reach(t), pair.levers);
      pairs_.push_back(std::move(pair));
      self_pairs_.emplace_back(s, t);
    }
    for (int o = 0; o < static_cast<int>(obstacles_.size()); ++o) {
      Pair pair{s, o, true, {}};
      levers_up(i, -1, reach(s), pair.levers);
      pairs_.push_back(std::move(pair));
    }
  }
}

SpatialCollisionWorld::Scratch::Scratch(const SpatialCollisionWorld& world)
    : data(world.tree()),
      transforms(world.robot_.size(), fcl::Transform3d::Identity()),
      centres(world.robot_.size(), Eigen::Vector3d::Zero()),
      turned(world.n_joints()) {}

void SpatialCollisionWorld::place(const Eigen::Ref<const Eigen::VectorXd>& theta, Scratch& query) const {
  forward_kinematics(*tree_, theta, query.data);
  for (std::size_t s = 0; s < robot_.size(); ++s) {
    const Pose3& body = query.data.poses[robot_[s].body];
    query.transforms[s] = transform(compose(body, robot_[s].placement));
    query.centres[s] = body.rotation * robot_centres_[s] + body.translation;
  }
}

double SpatialCollisionWorld::centre_gap(const Pair& pair, const Scratch& query) const {
  const Eigen::Vector3d& c = pair.obstacle ? obstacle_centres_[pair.second] : query.centres[pair.second];
  const double r = pair.obstacle ? obstacle_radii_[pair.second] : robot_radii_[pair.second];
  return (query.centres[pair.first] - c).norm() - robot_radii_[pair.first] - r;
}

double SpatialCollisionWorld::distance(const Pair& pair, Scratch& query) const {
  // FCL's own GJK: libccd's, its default, overstated hull distances by 2e-5 m
  // against coal's on the Panda, which certification cannot afford.
  static const fcl::DistanceRequestd request(false, false, 0.0, 0.0, 1e-6, fcl::GST_INDEP);
  fcl::DistanceResultd result;
  const auto& second = pair.obstacle ? *obstacle_geometry_[pair.second] : *robot_geometry_[pair.second];
  const auto& at = pair.obstacle ? obstacle_transforms_[pair.second] : query.transforms[pair.second];
  return fcl::distance(robot_geometry_[pair.first].get(), query.transforms[pair.first], &second, at, request, result);
}

bool SpatialCollisionWorld::touches(const Pair& pair, Scratch& query) const {
  static const fcl::CollisionRequestd request;  // one contact, no contact details
  query.result.clear();
  const auto& second = pair.obstacle ? *obstacle_geometry_[pair.second] : *robot_geometry_[pair.second];
  const auto& at = pair.obstacle ? obstacle_transforms_[pair.second] : query.transforms[pair.second];
  return fcl::collide(robot_geometry_[pair.first].get(), query.transforms[pair.first], &second, at, request,
                      query.result) > 0;
}

bool SpatialCollisionWorld::is_valid(const Eigen::Ref<const Eigen::VectorXd>& theta,
                                     ShapeValidity::Scratch& scratch) const {
  auto& query = static_cast<Scratch&>(scratch);
  require_size("theta", theta.size(), n_joints());
  require_finite("theta", theta);
  if ((theta.array() < limits_.col(0).array()).any() || (theta.array() > limits_.col(1).array()).any()) return false;
  place(theta, query);
  for (const Pair& pair : pairs_)
    if (centre_gap(pair, query) <= 0.0 && touches(pair, query)) return false;
  return true;
}

double SpatialCollisionWorld::clearance(const Eigen::Ref<const Eigen::VectorXd>& theta,
                                        ShapeValidity::Scratch& scratch) const {
  auto& query = static_cast<Scratch&>(scratch);
  require_size("theta", theta.size(), n_joints());
  require_finite("theta", theta);
  place(theta, query);
  double least = std::numeric_limits<double>::infinity();
  // A pair whose bounding spheres are farther apart than the least gap so far cannot hold the minimum.
  for (const Pair& pair : pairs_) {
    if (centre_gap(pair, query) >= least) continue;
    const double d = distance(pair, query);
    if (d <= 0.0) return 0.0;
    least = std::min(least, d);
  }
  return least;
}

int SpatialCollisionWorld::certify(const Eigen::VectorXd& a, const Eigen::VectorXd& b, Scratch& query) const {
  query.turned = (b - a).cwiseAbs();
  place(a, query);
  int verdict = 1;
  for (const Pair& pair : pairs_) {
    double bound = 0.0;
    for (const auto& [joint, lever] : pair.levers) bound += query.turned[joint] * lever;
    if (centre_gap(pair, query) > bound) continue;
    const double d = distance(pair, query);
    if (d < kContactTolerance) return 0;
    if (d <= bound) verdict = -1;
  }
  return verdict;
}

bool SpatialCollisionWorld::is_motion_valid(const Eigen::Ref<const Eigen::VectorXd>& a,
                                            const Eigen::Ref<const Eigen::VectorXd>& b, ShapeValidity::Scratch& scratch,
                                            double* last_valid) const {
  auto& query = static_cast<Scratch&>(scratch);
  auto part = [&](const Eigen::VectorXd& from, const Eigen::VectorXd& to) { return certify(from, to, query); };
  return certify_motion(*this, a, b, query, part, kMaxBisections, last_valid);
}

}  // namespace zpm
