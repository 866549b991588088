// Every core entry point refuses arguments of the wrong size with
// std::invalid_argument naming the argument, instead of reading past a buffer.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "zpm/manifold/zpm_connector.hpp"
#include "zpm/manifold/zpm_steering.hpp"
#include "zpm/math/null_space.hpp"
#include "zpm/manifold/base_integration.hpp"
#include "zpm/planar/chain.hpp"
#include "zpm/planar/collision_world.hpp"
#include "zpm/planar/perturbation_model.hpp"
#include "zpm/planar/scenario.hpp"

namespace {

template <typename F>
std::string refusal(F&& call) {
  try {
    call();
  } catch (const std::invalid_argument& error) {
    return error.what();
  }
  return "";
}

bool names(const std::string& message, const std::string& argument) {
  return message.find(argument) != std::string::npos;
}

}  // namespace

TEST(ArgumentChecks, EveryEntryPointNamesTheWrongSizedArgument) {
  const zpm::Scenario scene = zpm::load_emplacement(ZPM_DATA_DIR "/emplacement.json", 3);
  const zpm::PerturbationModel& model = *scene.model;
  const zpm::Chain& chain = model.chain();
  const int n = chain.n_joints();
  const Eigen::VectorXd short_theta = Eigen::VectorXd::Zero(n - 1), theta = Eigen::VectorXd::Zero(n);
  zpm::ChainData state(chain);
  Eigen::Matrix3Xd p(3, n);

  EXPECT_TRUE(names(refusal([&] { zpm::forward_kinematics(chain, short_theta, state); }), "theta"));
  zpm::ChainData other(zpm::Chain(5, 2, 0.2));
  EXPECT_TRUE(names(refusal([&] { zpm::forward_kinematics(chain, theta, other); }), "state"));
  EXPECT_TRUE(names(refusal([&] { model.perturbation_map(short_theta, state, p); }), "theta"));
  Eigen::Matrix3Xd narrow(3, n - 1);
  EXPECT_TRUE(names(refusal([&] { model.perturbation_map(theta, state, narrow); }), "p"));
  Eigen::MatrixXd rows(model.n_selected(), n - 1);
  EXPECT_TRUE(names(refusal([&] { model.select_rows(p, rows); }), "rows"));
  Eigen::MatrixXd derivative(3, n);
  EXPECT_TRUE(names(refusal([&] { zpm::perturbation_map_derivative(model, theta, derivative); }), "derivative"));
  EXPECT_TRUE(names(refusal([&] { zpm::integrate_base(model, zpm::RowMatrix::Zero(2, n + 1), zpm::Pose2::Zero(), 0.1); }),
                    "path"));

  zpm::NullSpaceProjector projector(n);
  Eigen::VectorXd out(n);
  const Eigen::MatrixXd s = Eigen::MatrixXd::Ones(3, n);
  EXPECT_TRUE(names(refusal([&] { projector.project(s, short_theta, out); }), "delta"));
  EXPECT_TRUE(names(refusal([&] { projector.project(Eigen::MatrixXd::Ones(7, n), theta, out); }), "s must"));

  zpm::CollisionWorld::Scratch query(*scene.world);
  EXPECT_TRUE(names(refusal([&] { scene.world->is_valid(short_theta, query); }), "theta"));
  EXPECT_TRUE(names(refusal([&] { scene.world->clearance(short_theta, query); }), "theta"));
  EXPECT_TRUE(names(refusal([&] { scene.world->is_motion_valid(theta, short_theta, query); }), "theta"));
  const Eigen::VectorXd nan = Eigen::VectorXd::Constant(n, std::nan(""));
  EXPECT_TRUE(names(refusal([&] { scene.world->is_valid(nan, query); }), "finite"));

  zpm::ZpmConnector connector(scene.model, zpm::ConnectorSettings{});
  EXPECT_TRUE(names(refusal([&] { connector.connect(short_theta, theta, {}); }), "a must"));
  EXPECT_TRUE(names(refusal([&] { connector.shoot(short_theta, Eigen::VectorXd::Zero(4 * n), false); }), "a must"));

  zpm::ZpmSteering steering(scene.model, zpm::SteeringSettings{});
  Eigen::VectorXd current = theta, step(n);
  EXPECT_TRUE(names(refusal([&] { steering.extend(current, short_theta, 1e-9, {}, {}); }), "target"));
  EXPECT_TRUE(names(refusal([&] { steering.step(current, short_theta, step); }), "target"));
}
