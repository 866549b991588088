#include "zpm/manifold/metric_connection.hpp"

#include "zpm/math/checks.hpp"
#include "zpm/math/se3.hpp"

namespace zpm {

template <>
Eigen::Matrix3d bracket_matrix<3>(const Eigen::Vector3d& xi) {
  Eigen::Matrix3d m;
  m << 0.0, -xi.z(), xi.y(),
       xi.z(), 0.0, -xi.x(),
       0.0, 0.0, 0.0;
  return m;
}

template <>
Matrix6 bracket_matrix<6>(const Twist3& xi) {
  return ad(xi);
}

template <int D>
void metric_map_derivative(MetricSweep<D>& sweep, const JointRelations& relations,
                           const Eigen::Ref<const Eigen::Matrix<double, D, Eigen::Dynamic>>& p,
                           Eigen::Ref<Eigen::Matrix<double, D, Eigen::Dynamic>> derivative) {
  using Square = typename MetricSweep<D>::Square;
  const int n = relations.n_joints();
  require_shape("p", p.rows(), p.cols(), D, n);
  require_size("derivative columns", derivative.cols(), static_cast<Eigen::Index>(n) * n);
  // dP_k = M^-1 Z_k with Z_k = -D_k (P + S on the joints carrying k) + ad_k^T B on those it moves.
  for (int k = 0; k < n; ++k) {
    const Square ad_transposed = bracket_matrix<D>(sweep.twists.col(k)).transpose();
    const Square lifted = ad_transposed * sweep.moved[k];  // C_k symmetric: -D_k = lifted + lifted^T
    const Square change = lifted + lifted.transpose();
    for (int j = 0; j < n; ++j) {
      sweep.carried.col(j) = p.col(j);
      if (relations(j, k) == JointRelation::kCarries) sweep.carried.col(j) += sweep.twists.col(j);
    }
    sweep.change.noalias() = change * sweep.carried;
    for (int j = 0; j < n; ++j)
      if (relations(j, k) == JointRelation::kMovedBy) sweep.change.col(j).noalias() += ad_transposed * sweep.coupling.col(j);
    derivative.middleCols(static_cast<Eigen::Index>(k) * n, n).noalias() = sweep.locked_inverse * sweep.change;
  }
}

template void metric_map_derivative<3>(MetricSweep<3>&, const JointRelations&,
                                       const Eigen::Ref<const Eigen::Matrix<double, 3, Eigen::Dynamic>>&,
                                       Eigen::Ref<Eigen::Matrix<double, 3, Eigen::Dynamic>>);
template void metric_map_derivative<6>(MetricSweep<6>&, const JointRelations&,
                                       const Eigen::Ref<const Eigen::Matrix<double, 6, Eigen::Dynamic>>&,
                                       Eigen::Ref<Eigen::Matrix<double, 6, Eigen::Dynamic>>);

}  // namespace zpm
