// The 3D collision world against closed forms (sphere distances on a chain
// whose tip is known in closed form), dense sampling (certified motions),
// and the STL reader and convex hull against shapes built by hand.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <random>

#include "zpm/spatial/collision_shape.hpp"
#include "zpm/spatial/spatial_collision_world.hpp"

using namespace zpm;

namespace {

constexpr double kLength = 0.4, kRadius = 0.03;

// Three links of kLength along x; joints about z (planar) or alternating z, y.
std::shared_ptr<const SpatialTree> chain(bool planar) {
  std::vector<RevoluteJoint> joints;
  std::vector<BodyInertia> bodies;
  BodyInertia rod;
  rod.mass = 1.0;
  rod.com = Eigen::Vector3d(0.5 * kLength, 0.0, 0.0);
  rod.inertia = Eigen::Vector3d(1e-4, 0.01, 0.01).asDiagonal();
  for (int j = 0; j < 3; ++j) {
    const Eigen::Vector3d offset(j == 0 ? 0.0 : kLength, 0.0, 0.0);
    joints.push_back({j, {Eigen::Matrix3d::Identity(), offset},
                      planar || j % 2 == 0 ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitY()});
    bodies.push_back(rod);
  }
  return std::make_shared<SpatialTree>(rod, joints, bodies);
}

CollisionShape at(CollisionShape::Kind kind, int body, const Eigen::Vector3d& where, const Eigen::Vector3d& size,
                  const Eigen::Matrix3d& rotation = Eigen::Matrix3d::Identity()) {
  CollisionShape s;
  s.kind = kind;
  s.body = body;
  s.placement = {rotation, where};
  s.size = size;
  return s;
}

// A capsule along each link (its axis, the local z, turned onto x).
std::vector<CollisionShape> link_capsules() {
  Eigen::Matrix3d z_to_x;
  z_to_x << 0, 0, 1, 0, 1, 0, -1, 0, 0;
  std::vector<CollisionShape> shapes;
  for (int body = 1; body <= 3; ++body)
    shapes.push_back(at(CollisionShape::Kind::kCapsule, body, {0.5 * kLength, 0, 0}, {kRadius, kLength, 0}, z_to_x));
  return shapes;
}

RowMatrix limits(double bound) {
  RowMatrix out(3, 2);
  out.col(0).setConstant(-bound);
  out.col(1).setConstant(bound);
  return out;
}

}  // namespace

TEST(SpatialCollisionWorld, SphereGapsMatchTheClosedForm) {
  // A sphere at the tip of the planar chain, another fixed in the world: the
  // tip is sum_k l (cos, sin)(theta_1 + ... + theta_k), base at (0.1, 0.2, 0).
  const CollisionShape tip = at(CollisionShape::Kind::kSphere, 3, {kLength, 0, 0}, {0.05, 0, 0});
  const CollisionShape ball = at(CollisionShape::Kind::kSphere, 0, {0.6, 0.9, 0.1}, {0.1, 0, 0});
  Pose3 base;
  base.translation = Eigen::Vector3d(0.1, 0.2, 0.0);
  const SpatialCollisionWorld world(chain(true), {tip}, {ball}, limits(3.0), base);
  auto query = world.make_scratch();
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> angle(-2.0, 2.0);
  int touching = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::Vector3d q(angle(rng), angle(rng), angle(rng));
    Eigen::Vector3d p = base.translation;
    double sum = 0.0;
    for (int k = 0; k < 3; ++k) {
      sum += q[k];
      p += kLength * Eigen::Vector3d(std::cos(sum), std::sin(sum), 0.0);
    }
    const double gap = (p - ball.placement.translation).norm() - 0.15;
    EXPECT_EQ(world.is_valid(q, *query), gap > 0.0) << gap;
    if (gap > 1e-6) EXPECT_NEAR(world.clearance(q, *query), gap, 1e-9);
    touching += gap <= 0.0;
  }
  EXPECT_GT(touching, 0);
}

TEST(SpatialCollisionWorld, AdjacentLinksMayOverlapOthersMayNot) {
  const SpatialCollisionWorld world(chain(true), link_capsules(), {}, limits(3.1), Pose3::identity());
  auto query = world.make_scratch();
  EXPECT_EQ(world.self_pairs().size(), 1u);  // links 1 and 3 only
  // Straight: links touch at their joints (adjacent), nothing else.
  EXPECT_TRUE(world.is_valid(Eigen::Vector3d::Zero(), *query));
  // Folded back twice: link 3 lies on link 1.
  EXPECT_FALSE(world.is_valid(Eigen::Vector3d(0.0, 3.0, 3.0), *query));
  // Folded at the first elbow: link 2 over link 1 (adjacent, overlapping at
  // the elbow), link 3's start 0.21 from link 1, then 0.056 (radii 0.06).
  EXPECT_TRUE(world.is_valid(Eigen::Vector3d(0.0, 2.6, 0.0), *query));
  EXPECT_FALSE(world.is_valid(Eigen::Vector3d(0.0, 3.0, 0.0), *query));
  EXPECT_FALSE(world.is_valid(Eigen::Vector3d(0.0, 2.6, 3.2), *query));  // beyond the limits
}

TEST(SpatialCollisionWorld, CertifiedMotionsAgreeWithDenseSampling) {
  auto shapes = link_capsules();
  shapes.push_back(at(CollisionShape::Kind::kBox, 0, {-0.05, 0, 0}, {0.1, 0.2, 0.2}));
  std::vector<CollisionShape> obstacles{at(CollisionShape::Kind::kSphere, 0, {0.5, 0.5, 0.1}, {0.12, 0, 0}),
                                        at(CollisionShape::Kind::kBox, 0, {0.3, -0.6, 0.0}, {0.2, 0.1, 0.6}),
                                        at(CollisionShape::Kind::kCylinder, 0, {0.9, 0.0, 0.0}, {0.05, 0.8, 0})};
  const SpatialCollisionWorld world(chain(false), shapes, obstacles, limits(2.8), Pose3::identity());
  auto query = world.make_scratch();
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> angle(-2.8, 2.8);
  int certified = 0, refused_between_valid_ends = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const Eigen::Vector3d a(angle(rng), angle(rng), angle(rng)), b(angle(rng), angle(rng), angle(rng));
    if (!world.is_valid(a, *query) || !world.is_valid(b, *query)) continue;
    bool sampled_valid = true;
    for (int s = 0; s <= 400 && sampled_valid; ++s) sampled_valid = world.is_valid(a + (s / 400.0) * (b - a), *query);
    const bool valid = world.is_motion_valid(a, b, *query);
    if (valid) {
      ++certified;
      EXPECT_TRUE(sampled_valid) << "certified a motion that collides";
    }
    refused_between_valid_ends += !sampled_valid && !valid;
  }
  EXPECT_GT(certified, 10);
  EXPECT_GT(refused_between_valid_ends, 10);
}

TEST(SpatialCollisionWorld, ArgumentsAreChecked) {
  const auto tree = chain(true);
  auto shapes = link_capsules();
  shapes[0].body = 4;
  EXPECT_THROW(SpatialCollisionWorld(tree, shapes, {}, limits(1.0), Pose3::identity()), std::invalid_argument);
  shapes = link_capsules();
  shapes[1].size.x() = -1.0;
  EXPECT_THROW(SpatialCollisionWorld(tree, shapes, {}, limits(1.0), Pose3::identity()), std::invalid_argument);
  EXPECT_THROW(SpatialCollisionWorld(tree, link_capsules(), {}, RowMatrix(2, 2), Pose3::identity()),
               std::invalid_argument);
  Pose3 skewed;
  skewed.rotation(0, 1) = 0.5;
  EXPECT_THROW(SpatialCollisionWorld(tree, link_capsules(), {}, limits(1.0), skewed), std::invalid_argument);
  const SpatialCollisionWorld world(tree, link_capsules(), {}, limits(1.0), Pose3::identity());
  auto query = world.make_scratch();
  EXPECT_THROW(world.is_valid(Eigen::Vector2d::Zero(), *query), std::invalid_argument);
}

TEST(CollisionShape, StlFilesReadAsciiOrBinaryAlike) {
  // A tetrahedron, written both ways by hand.
  const Eigen::Vector3d v[4] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  const int faces[4][3] = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  const std::string ascii_path = ::testing::TempDir() + "tetra_ascii.stl", binary_path = ::testing::TempDir() + "tetra.stl";
  {
    std::ofstream out(ascii_path);
    out << "solid tetra\n";
    for (const auto& f : faces) {
      out << "facet normal 0 0 0\nouter loop\n";
      for (int k : f) out << "vertex " << v[k].x() << " " << v[k].y() << " " << v[k].z() << "\n";
      out << "endloop\nendfacet\n";
    }
    out << "endsolid tetra\n";
  }
  {
    std::ofstream out(binary_path, std::ios::binary);
    const std::string header(80, ' ');
    out.write(header.data(), 80);
    const std::uint32_t count = 4;
    out.write(reinterpret_cast<const char*>(&count), 4);
    for (const auto& f : faces) {
      float values[12] = {0, 0, 0};
      for (int c = 0; c < 3; ++c)
        for (int d = 0; d < 3; ++d) values[3 + 3 * c + d] = static_cast<float>(v[f[c]][d]);
      out.write(reinterpret_cast<const char*>(values), sizeof(values));
      const std::uint16_t attribute = 0;
      out.write(reinterpret_cast<const char*>(&attribute), 2);
    }
  }
  const TriangleMesh ascii = load_stl(ascii_path, Eigen::Vector3d(2, 2, 2)), binary = load_stl(binary_path, Eigen::Vector3d(2, 2, 2));
  for (const TriangleMesh* mesh : {&ascii, &binary}) {
    ASSERT_EQ(mesh->vertices.size(), 4u);  // shared corners merged
    ASSERT_EQ(mesh->triangles.size(), 4u);
    // The first facet visits corners 0, 2, 1: in order of first appearance, scaled by 2.
    EXPECT_EQ(mesh->vertices[1], Eigen::Vector3d(0, 2, 0));
    EXPECT_EQ(mesh->vertices[2], Eigen::Vector3d(2, 0, 0));
  }
  EXPECT_THROW(load_stl(::testing::TempDir() + "no_such.stl"), std::invalid_argument);
  std::remove(ascii_path.c_str());
  std::remove(binary_path.c_str());
}

TEST(CollisionShape, ConvexHullDropsInteriorPointsAndFacesOutwards) {
  TriangleMesh cloud;
  for (int corner = 0; corner < 8; ++corner)
    cloud.vertices.emplace_back(corner & 1 ? 1.0 : -1.0, corner & 2 ? 1.0 : -1.0, corner & 4 ? 1.0 : -1.0);
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> inside(-0.9, 0.9);
  for (int k = 0; k < 50; ++k) cloud.vertices.emplace_back(inside(rng), inside(rng), inside(rng));
  const TriangleMesh hull = convex_hull(cloud);
  EXPECT_EQ(hull.vertices.size(), 8u);
  EXPECT_EQ(hull.triangles.size(), 12u);  // two per face of the cube
  double area = 0.0;
  for (const auto& t : hull.triangles) {
    const Eigen::Vector3d &a = hull.vertices[t[0]], &b = hull.vertices[t[1]], &c = hull.vertices[t[2]];
    const Eigen::Vector3d normal = (b - a).cross(c - a);
    EXPECT_GT(normal.dot((a + b + c) / 3.0), 0.0);  // outwards: the centre is the origin
    area += 0.5 * normal.norm();
  }
  EXPECT_NEAR(area, 24.0, 1e-12);
  TriangleMesh flat;
  for (int k = 0; k < 5; ++k) flat.vertices.emplace_back(k, k * k, 0.0);
  EXPECT_THROW(convex_hull(flat), std::invalid_argument);
}
