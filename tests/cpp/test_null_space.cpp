// The ZPM basis (JacobiSVD) and the fast projector.
#include <gtest/gtest.h>

#include <Eigen/Dense>

#include "helpers.hpp"
#include "zpm/math/null_space.hpp"
#include "zpm/planar/perturbation_model.hpp"

using namespace zpm;

namespace {
const auto rows_at = zpm::testing::selected_rows;
}

TEST(NullSpace, BasisIsOrthonormalAndAnnihilatesP) {
  const Chain chain(13, 6, 1.0 / 13);
  const auto model = viscous_model(chain, 10.0, kAllComponents);
  const Eigen::VectorXd theta = Eigen::VectorXd::LinSpaced(12, -1.0, 1.0).array().sin();
  Eigen::MatrixXd basis;
  const Eigen::MatrixXd s = rows_at(model, theta);
  EXPECT_EQ(null_space_basis(s, kDefaultRankTolerance, basis), 3);
  ASSERT_EQ(basis.cols(), 9);
  EXPECT_LT((s * basis).cwiseAbs().maxCoeff(), 1e-13);
  EXPECT_TRUE((basis.transpose() * basis).isIdentity(1e-13));
}

TEST(NullSpace, ProjectorAgreesWithTheBasisAndFallsBackWhenSingular) {
  const Chain chain(9, 4, 1.0 / 9);
  const auto model = viscous_model(chain, 10.0, kAllComponents);
  NullSpaceProjector projector(8);
  const Eigen::VectorXd delta = Eigen::VectorXd::LinSpaced(8, 1.0, -2.0);
  Eigen::VectorXd out(8);
  Eigen::MatrixXd basis;
  for (double scale : {1.0, 1e-3, 0.0}) {  // regular, nearly straight, straight
    const Eigen::VectorXd theta = scale * Eigen::VectorXd::LinSpaced(8, 0.3, 1.1);
    const Eigen::MatrixXd s = rows_at(model, theta);
    const int rank = projector.project(s, delta, out);
    EXPECT_EQ(rank, null_space_basis(s, kDefaultRankTolerance, basis));
    EXPECT_LT((out - basis * (basis.transpose() * delta)).cwiseAbs().maxCoeff(), 1e-9) << scale;
    EXPECT_EQ(projector.used_fallback(), scale < 1.0) << scale;
  }
}

TEST(NullSpace, OrientationOnlyLeavesALargerManifold) {
  const Chain chain(7, 3, 1.0 / 7);
  const auto model = mechanical_model(chain, 1.0, 1.0, 1.0 / 588.0, kPsi);
  Eigen::MatrixXd basis;
  EXPECT_EQ(null_space_basis(rows_at(model, Eigen::VectorXd::Constant(6, 0.4)), kDefaultRankTolerance, basis), 1);
  EXPECT_EQ(basis.cols(), 5);
}
