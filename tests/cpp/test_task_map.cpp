// Tasks (goal regions): their Jacobians against central differences of their
// own residuals, the virtual manipulator's base shift against the centre of
// mass computed body by body, landing on a region along the ZPM (the base's
// motion integrated afresh along the landing), and ZPMRRT ending where it lands.
#include <gtest/gtest.h>

#include <random>

#include "zpm/manifold/base_integration.hpp"
#include "zpm/manifold/shape_validity.hpp"
#include "zpm/manifold/task_goal.hpp"
#include "zpm/manifold/task_landing.hpp"
#include "zpm/planar/hand_task.hpp"
#include "zpm/planar/perturbation_model.hpp"
#include "zpm/planar/scenario.hpp"
#include "zpm/planning/planning.hpp"
#include "zpm/spatial/frame_task.hpp"
#include "zpm/spatial/spatial_model.hpp"

using namespace zpm;

namespace {

// dr/dq by central differences, which the task's Jacobian must be minus of.
Eigen::MatrixXd residual_differences(const TaskMap& task, const Eigen::VectorXd& q, double h = 1e-6) {
  auto scratch = task.make_scratch();
  Eigen::VectorXd plus(task.n_rows()), minus(task.n_rows());
  Eigen::MatrixXd unused(task.n_rows(), task.n_joints()), out(task.n_rows(), task.n_joints());
  for (int j = 0; j < task.n_joints(); ++j) {
    Eigen::VectorXd shifted = q;
    shifted(j) += h;
    task.evaluate(shifted, *scratch, plus, unused);
    shifted(j) -= 2.0 * h;
    task.evaluate(shifted, *scratch, minus, unused);
    out.col(j) = (plus - minus) / (2.0 * h);
  }
  return out;
}

Eigen::MatrixXd jacobian_of(const TaskMap& task, const Eigen::VectorXd& q) {
  Eigen::VectorXd residual(task.n_rows());
  Eigen::MatrixXd jacobian(task.n_rows(), task.n_joints());
  task.evaluate(q, *task.make_scratch(), residual, jacobian);
  return jacobian;
}

std::shared_ptr<const SpatialTree> bent_arm() {
  std::vector<RevoluteJoint> joints;
  std::vector<BodyInertia> bodies;
  const Eigen::Vector3d axes[] = {Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitY(), Eigen::Vector3d(1, 1, 0).normalized()};
  for (int j = 0; j < 6; ++j) {
    joints.push_back({j, {Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.3, 0.05 * j, 0.0)}, axes[j % 3]});
    BodyInertia body{1.0 + 0.2 * j, Eigen::Vector3d(0.15, 0.01, -0.02), Eigen::Vector3d(0.01, 0.02, 0.02).asDiagonal()};
    bodies.push_back(body);
  }
  BodyInertia base{8.0, Eigen::Vector3d(0.02, 0.0, 0.01), Eigen::Vector3d(0.3, 0.4, 0.5).asDiagonal()};
  return std::make_shared<SpatialTree>(base, joints, bodies);
}

}  // namespace

TEST(HandTask, JacobianIsTheResidualsDerivative) {
  const Chain chain(9, 4, 1.0 / 9.0);
  HandTarget left{0, Eigen::Vector2d(-0.3, 0.2), 0.4};
  HandTarget right{1, Eigen::Vector2d(0.35, 0.1), std::nullopt};
  const HandTask task(chain, Pose2(0.1, -0.2, 0.7), {left, right});
  ASSERT_EQ(task.n_rows(), 5);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> angle(-1.5, 1.5);
  for (int trial = 0; trial < 5; ++trial) {
    const Eigen::VectorXd q = Eigen::VectorXd::NullaryExpr(chain.n_joints(), [&] { return angle(rng); });
    EXPECT_LT((jacobian_of(task, q) + residual_differences(task, q)).cwiseAbs().maxCoeff(), 1e-8);
  }
  EXPECT_THROW(HandTask(chain, Pose2::Zero(), {HandTarget{2}}), std::invalid_argument);
  EXPECT_THROW(HandTask(chain, Pose2::Zero(), {}), std::invalid_argument);
}

TEST(FrameTask, JacobianIsTheResidualsDerivativeWithAndWithoutTheBasesShift) {
  const auto tree = bent_arm();
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> angle(-1.5, 1.5);
  const Eigen::VectorXd start = Eigen::VectorXd::NullaryExpr(6, [&] { return angle(rng); });
  FrameTarget target{6, Pose3{Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.05, 0.0, 0.02)},
                     Eigen::Vector3d(0.8, 0.3, -0.1), Eigen::Matrix3d::Identity()};
  FrameTarget middle{3, Pose3::identity(), Eigen::Vector3d(0.4, 0.0, 0.0), std::nullopt};
  for (const bool shifted : {false, true}) {
    const FrameTask task(tree, {target, middle},
                         shifted ? std::optional<Eigen::Vector3d>(centre_of_mass(*tree, start)) : std::nullopt);
    ASSERT_EQ(task.n_rows(), 9);
    for (int trial = 0; trial < 4; ++trial) {
      const Eigen::VectorXd q = Eigen::VectorXd::NullaryExpr(6, [&] { return angle(rng); });
      EXPECT_LT((jacobian_of(task, q) + residual_differences(task, q)).cwiseAbs().maxCoeff(), 1e-7) << shifted;
    }
  }
  EXPECT_THROW(FrameTask(tree, {FrameTarget{7}}, std::nullopt), std::invalid_argument);
}

TEST(FrameTask, TheVirtualManipulatorsBaseKeepsTheCentreOfMassStill) {
  // With the attitude held, the base moves by c(q_start) - c(q): the whole centre of mass, body by body, stays put.
  const auto tree = bent_arm();
  const Eigen::VectorXd start = Eigen::VectorXd::LinSpaced(6, -0.5, 0.7), q = Eigen::VectorXd::LinSpaced(6, 0.9, -0.4);
  const FrameTarget origin{0, Pose3::identity(), Eigen::Vector3d::Zero(), std::nullopt};
  const FrameTask task(tree, {origin}, centre_of_mass(*tree, start));
  Eigen::VectorXd residual(3);
  Eigen::MatrixXd jacobian(3, 6);
  task.evaluate(q, *task.make_scratch(), residual, jacobian);
  const Eigen::Vector3d base = -residual;  // the base's own frame origin, in the world
  SpatialTreeData data(*tree);
  forward_kinematics(*tree, q, data);
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();
  double mass = 0.0;
  for (int i = 0; i < tree->n_bodies(); ++i) {
    moment += tree->body(i).mass * (base + data.poses[i].rotation * tree->body(i).com + data.poses[i].translation);
    mass += tree->body(i).mass;
  }
  EXPECT_LT((moment / mass - centre_of_mass(*tree, start)).norm(), 1e-14);
}

TEST(TaskLanding, PutsTheSwimmersHandsOnTheirTargetsWithoutMovingTheBase) {
  const Scenario scene = load_emplacement(ZPM_DATA_DIR "/emplacement.json", 0);
  const auto& model = scene.model;
  std::vector<HandTarget> targets{{0, scene.targets.row(0).transpose()}, {1, scene.targets.row(1).transpose()}};
  const auto task = std::make_shared<HandTask>(model->chain(), Pose2::Zero(), targets);
  int landed = 0;
  for (Eigen::Index k = 0; k < scene.starts.rows(); ++k) {
    const TaskLandingPath landing = land_on_task(scene.model, task, scene.world.get(), scene.starts.row(k).transpose(),
                                                 SteeringSettings{});
    if (landing.result.stop != SteeringStop::kReached) continue;
    ++landed;
    EXPECT_LE(landing.error, 1.0);
    // Every step on the ZPM: the base, integrated afresh with fine substeps, stays where it was.
    EXPECT_LT(scene.model->base_displacement(landing.states), 1e-7);  // the protocol's bound on exact plans
  }
  EXPECT_GE(landed, 8);  // of the 24 U-shapes in free space, about 10 land (DESIGN, round 4)
}

TEST(TaskGoal, SolvesOntoTheRegionInsideTheLimitsOrSaysNone) {
  const Scenario scene = load_emplacement(ZPM_DATA_DIR "/emplacement.json", 1);
  const auto& model = scene.model;
  const HandTask task(model->chain(), Pose2::Zero(), {{0, scene.targets.row(0).transpose()}, {1, scene.targets.row(1).transpose()}});
  const std::optional<Eigen::VectorXd> found = solve_task(task, *scene.world, scene.starts.row(3).transpose());
  ASSERT_TRUE(found.has_value());
  Eigen::VectorXd residual(4);
  Eigen::MatrixXd jacobian(4, task.n_joints());
  task.evaluate(*found, *task.make_scratch(), residual, jacobian);
  EXPECT_LE(task.error(residual), 1.0);
  EXPECT_TRUE(scene.world->is_valid(*found, *scene.world->make_scratch()));
  const HandTask far(model->chain(), Pose2::Zero(), {{1, Eigen::Vector2d(3.0, 0.0)}});  // beyond the right arm
  EXPECT_FALSE(solve_task(far, *scene.world, scene.starts.row(3).transpose()).has_value());
}

TEST(ZPMRRT, ExactPlansToAHandGoalEndOnTheRegion) {
  const Scenario scene = load_emplacement(ZPM_DATA_DIR "/emplacement.json", 2);
  const auto& model = scene.model;
  PlanRequest request;
  request.model = scene.model;
  request.world = scene.world;
  request.starts = scene.starts;
  request.task = std::make_shared<HandTask>(model->chain(), Pose2::Zero(),
                                            std::vector<HandTarget>{{0, scene.targets.row(0).transpose()}, {1, scene.targets.row(1).transpose()}});
  request.time_limit = 10.0;
  const PlanAttempt outcome = plan_once(request);
  ASSERT_TRUE(outcome.solved) << outcome.status;
  EXPECT_TRUE(outcome.exact);
  EXPECT_GT(outcome.landings, 0u);
  Eigen::VectorXd residual(4);
  Eigen::MatrixXd jacobian(4, model->chain().n_joints());
  request.task->evaluate(outcome.path.bottomRows<1>().transpose(), *request.task->make_scratch(), residual, jacobian);
  EXPECT_LE(request.task->error(residual), 1.0);
  EXPECT_EQ((outcome.goal - outcome.path.bottomRows<1>().transpose()).norm(), 0.0);
  EXPECT_LT(scene.model->base_displacement(outcome.path), 1e-7);
}
