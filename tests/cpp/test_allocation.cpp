// The hot loops allocate nothing: a counting global operator new (this test
// is its own executable so that the counter sees only these loops).
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "zpm/manifold/zpm_connector.hpp"
#include "zpm/manifold/zpm_steering.hpp"
#include "zpm/math/null_space.hpp"
#include "zpm/planar/collision_world.hpp"
#include "zpm/planar/perturbation_model.hpp"
#include "zpm/planar/scenario.hpp"
#include "zpm/spatial/spatial_model.hpp"

namespace {
std::atomic<long> g_allocations{0};
}

void* operator new(std::size_t size) {
  ++g_allocations;
  if (void* p = std::malloc(size ? size : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace {

long allocations_during(const std::function<void()>& work) {
  const long before = g_allocations.load();
  work();
  return g_allocations.load() - before;
}

const zpm::Scenario& scene() {
  static const zpm::Scenario s = zpm::load_emplacement(ZPM_DATA_DIR "/emplacement.json", 3);
  return s;
}

}  // namespace

TEST(Allocation, ZpmStepWithTheProjector) {
  const auto& model = *scene().model;
  const int n = model.chain().n_joints();
  zpm::ChainData state(model.chain());
  zpm::NullSpaceProjector projector(n);
  Eigen::Matrix3Xd p(3, n);
  Eigen::MatrixXd rows(3, n);
  Eigen::VectorXd theta = scene().goal, delta(n), projected(n);
  const Eigen::VectorXd target = scene().starts.row(0).transpose();
  const long count = allocations_during([&] {
    for (int k = 0; k < 1000; ++k) {
      model.perturbation_map(theta, state, p);
      model.select_rows(p, rows);
      delta = target - theta;
      projector.project(rows, delta, projected);
      theta.noalias() += (1e-4 / projected.norm()) * projected;
    }
  });
  EXPECT_FALSE(projector.used_fallback());
  EXPECT_EQ(count, 0);
}

TEST(Allocation, PerturbationMapDerivatives) {
  const auto& planar = *scene().model;
  const int n = planar.n_joints();
  zpm::BodyInertia rod;
  rod.mass = 1.0;
  rod.inertia = Eigen::Matrix3d::Identity();
  std::vector<zpm::RevoluteJoint> joints;
  for (int j = 0; j < 5; ++j)
    joints.push_back({j / 2, {Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.3, 0.1 * j, 0.0)}, Eigen::Vector3d::UnitY()});
  const auto spatial = zpm::spatial_zero_momentum(
      std::make_shared<const zpm::SpatialTree>(rod, joints, std::vector<zpm::BodyInertia>(5, rod)));
  const auto planar_scratch = planar.make_scratch(), spatial_scratch = spatial.make_scratch();
  Eigen::MatrixXd rows(3, n), derivative(3, n * n), spatial_rows(6, 5), spatial_derivative(6, 25);
  const Eigen::VectorXd theta = scene().goal, q = Eigen::VectorXd::LinSpaced(5, -0.5, 0.8);
  const long count = allocations_during([&] {
    for (int k = 0; k < 100; ++k) {
      planar.selected_rows_derivative(theta, *planar_scratch, rows, derivative);
      spatial.selected_rows_derivative(q, *spatial_scratch, spatial_rows, spatial_derivative);
    }
  });
  EXPECT_EQ(count, 0);
}

TEST(Allocation, SteeringStep) {
  zpm::ZpmSteering steering(scene().model, zpm::SteeringSettings{});
  Eigen::VectorXd theta = scene().goal, step(theta.size());
  const Eigen::VectorXd target = scene().starts.row(2).transpose();  // steers 20-odd steps from the goal
  int steps = 0;
  const long count = allocations_during([&] {
    while (steps < 15 && steering.step(theta, target, step)) {
      theta += step;
      ++steps;
    }
  });
  EXPECT_EQ(steps, 15);
  EXPECT_EQ(count, 0);
}

TEST(Allocation, CollisionAndMotionChecks) {
  const auto& world = *scene().world;
  zpm::CollisionWorld::Scratch query(world);
  const Eigen::VectorXd a = scene().goal;
  const Eigen::VectorXd b = a + Eigen::VectorXd::Constant(a.size(), 0.01);
  bool valid = true;
  const long count = allocations_during([&] {
    for (int k = 0; k < 1000; ++k) valid &= world.is_valid(a, query) && world.is_motion_valid(a, b, query);
  });
  EXPECT_TRUE(valid);
  EXPECT_EQ(count, 0);
}

TEST(Allocation, ConnectorIntegrationAndSensitivities) {
  zpm::ZpmConnector connector(scene().model, zpm::ConnectorSettings{});
  const Eigen::VectorXd a = scene().goal;
  const int n = static_cast<int>(a.size());
  Eigen::VectorXd c = Eigen::VectorXd::Zero(4 * n);
  c.head(n).setConstant(0.05);
  c.segment(n, n).setLinSpaced(-0.2, 0.2);
  ASSERT_TRUE(connector.shoot(a, c, true));  // sizes every buffer once
  bool shot = true;
  const long count = allocations_during([&] {
    for (int k = 0; k < 3; ++k) shot &= connector.shoot(a, c, true) && connector.shoot(a, c, false, true);
  });
  EXPECT_TRUE(shot);
  EXPECT_EQ(count, 0);
}
