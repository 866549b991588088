// Isolated points of the ZPM. The test's own evidence is the base motion the
// fourth-order integrator computes along straight joint segments, never the
// derivative of P: leaving a singular shape c along a ZPM direction v, the
// base's pose along the missing row y grows as a(v) s^2. Where a(v) has one
// sign over all ZPM directions, no direction moves the base by zero and c is
// isolated; where it changes sign, motions leave along a cone.
#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <cmath>
#include <random>
#include <string>

#include "helpers.hpp"
#include "zpm/manifold/zpm_singularity.hpp"
#include "zpm/math/null_space.hpp"
#include "zpm/manifold/base_integration.hpp"
#include "zpm/planar/perturbation_model.hpp"
#include "zpm/planar/scenario.hpp"
#include "zpm/planning/planning.hpp"

namespace {

const double kPi = std::acos(-1.0);

// Signs of a(v) over random unit directions v of the ZPM at the singular
// shape c, a by Richardson extrapolation of y^T pose(s) at s and 2 s.
std::pair<int, int> second_order_signs(const zpm::PerturbationModel& model, const Eigen::VectorXd& c) {
  const int n = static_cast<int>(c.size());
  auto scratch = model.make_scratch();
  Eigen::MatrixXd rows(model.n_selected(), n);
  model.selected_rows(c, *scratch, rows);
  EXPECT_EQ(model.n_selected(), 3);  // rows and pose coordinates in the same order (x, y, psi)
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(rows, Eigen::ComputeFullU);
  EXPECT_LT(svd.singularValues()(2), 1e-12 * svd.singularValues()(0)) << "c must be singular";
  const Eigen::Vector3d y = svd.matrixU().col(2);
  Eigen::MatrixXd basis;
  zpm::null_space_basis(rows, zpm::kDefaultRankTolerance, basis);
  EXPECT_EQ(basis.cols(), n - 2);
  std::mt19937 generator(7);
  std::normal_distribution<double> normal;
  const double s = 1e-3;
  const auto along = [&](const Eigen::VectorXd& v, double length) {
    zpm::RowMatrix path(2, n);
    path.row(0) = c.transpose();
    path.row(1) = (c + length * v).transpose();
    return y.dot(zpm::integrate_base(model, path, zpm::Pose2::Zero(), 1e-5)[1]);
  };
  int positive = 0, negative = 0;
  for (int k = 0; k < 100; ++k) {
    Eigen::VectorXd w(basis.cols());
    for (Eigen::Index i = 0; i < w.size(); ++i) w(i) = normal(generator);
    const Eigen::VectorXd v = basis * w.normalized();
    const double a = (8.0 * along(v, s) - along(v, 2.0 * s)) / (4.0 * s * s);
    (a > 0.0 ? positive : negative) += 1;
  }
  return {positive, negative};
}

Eigen::VectorXd folded_at_the_base_link(const zpm::Chain& chain) {
  Eigen::VectorXd theta = Eigen::VectorXd::Zero(chain.n_joints());
  theta(chain.base_link - 1) = theta(chain.base_link) = kPi / 2;
  return theta;
}

}  // namespace

TEST(ZpmSingularity, TheUShapeFoldedAtTheBaseLinkIsIsolated) {
  const zpm::Scenario scene = zpm::load_emplacement(ZPM_DATA_DIR "/emplacement.json", 0);
  const Eigen::VectorXd c = folded_at_the_base_link(scene.model->chain());
  const auto [positive, negative] = second_order_signs(*scene.model, c);
  EXPECT_TRUE(positive == 0 || negative == 0) << positive << " positive, " << negative << " negative";
  EXPECT_TRUE(zpm::isolated_on_zpm(*scene.model, c));
}

TEST(ZpmSingularity, TheStraightShapeIsSingularButNotIsolated) {
  const zpm::Scenario scene = zpm::load_emplacement(ZPM_DATA_DIR "/emplacement.json", 0);
  const Eigen::VectorXd c = Eigen::VectorXd::Zero(scene.model->n_joints());
  const auto [positive, negative] = second_order_signs(*scene.model, c);
  EXPECT_GT(positive, 0);
  EXPECT_GT(negative, 0);
  EXPECT_FALSE(zpm::isolated_on_zpm(*scene.model, c));
}

TEST(ZpmSingularity, RegularShapesAreNotIsolated) {
  const zpm::Scenario scene = zpm::load_emplacement(ZPM_DATA_DIR "/emplacement.json", 0);
  const Eigen::VectorXd folded = folded_at_the_base_link(scene.model->chain());
  for (Eigen::Index r = 0; r < scene.starts.rows(); ++r) {
    const Eigen::VectorXd u = scene.starts.row(r).transpose();
    if ((u - folded).norm() > 0.0) EXPECT_FALSE(zpm::isolated_on_zpm(*scene.model, u)) << "U-shape " << r;
  }
  EXPECT_THROW(zpm::isolated_on_zpm(*scene.model, Eigen::VectorXd::Zero(3)), std::invalid_argument);
}

TEST(ZpmSingularity, ExactPlanningRefusesAnIsolatedStartShapeAtOnce) {
  const zpm::Scenario scene = zpm::load_emplacement(ZPM_DATA_DIR "/emplacement.json", 0);
  zpm::PlanRequest request = zpm::testing::scene_request(scene);
  request.starts = folded_at_the_base_link(scene.model->chain()).transpose();
  request.params = {{"connection", "exact"}};
  request.time_limit = 30.0;  // the status tells a refusal from a timeout
  const zpm::PlanAttempt outcome = zpm::plan_once(request);
  EXPECT_FALSE(outcome.solved);
  EXPECT_NE(outcome.status.find("reachable on the ZPM"), std::string::npos) << outcome.status;
}
