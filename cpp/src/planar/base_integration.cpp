#include "zpm/planar/base_integration.hpp"

#include <cmath>
#include <stdexcept>

namespace zpm {

RowMatrix integrate_base(const PerturbationModel& model, const Eigen::Ref<const RowMatrix>& path,
                         const Pose2& start, double max_step) {
  const int n = model.chain().n_joints();
  if (path.cols() != n) throw std::invalid_argument("path must have n_joints columns");
  check_substep_total(path, max_step);
  // Gauss-Legendre nodes on [0, 1] and the Magnus commutator weight sqrt(3)/12.
  const double node = std::sqrt(3.0) / 6.0, commutator = std::sqrt(3.0) / 12.0;
  ChainState state(model.chain());
  Eigen::Matrix3Xd p(3, n);
  Eigen::VectorXd step(n), shape(n);
  auto body_twist = [&](const Eigen::VectorXd& at) {
    model.perturbation_map(at, state, p);
    return Twist2(p * step);
  };

  RowMatrix poses(path.rows(), 3);
  Pose2 g = start;
  if (path.rows() > 0) poses.row(0) = g.transpose();
  for (Eigen::Index k = 1; k < path.rows(); ++k) {
    const Eigen::VectorXd from = path.row(k - 1).transpose();
    const Eigen::VectorXd delta = path.row(k).transpose() - from;
    const long substeps = substep_count(delta.norm(), max_step);
    step = delta / static_cast<double>(substeps);
    for (long m = 0; m < substeps; ++m) {
      shape = from + (m + 0.5 - node) * step;
      const Twist2 a = body_twist(shape);
      shape = from + (m + 0.5 + node) * step;
      const Twist2 b = body_twist(shape);
      g = compose(g, exp(0.5 * (a + b) + commutator * bracket(a, b)));
    }
    poses.row(k) = g.transpose();
  }
  return poses;
}

}  // namespace zpm
