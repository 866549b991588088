#include "zpm/perturbation_map.hpp"
#include "zpm/checks.hpp"

#include <bitset>
#include <stdexcept>
#include <string>

namespace zpm {

PerturbationMap::PerturbationMap(int n_joints, int n_rows, unsigned selected)
    : n_joints_(n_joints),
      n_rows_(n_rows),
      components_(selected),
      n_selected_(static_cast<int>(std::bitset<32>(selected).count())) {
  if (n_joints < 1) throw std::invalid_argument("a perturbation map needs at least one joint");
  if (n_rows < 1 || n_rows > 6) throw std::invalid_argument("a base has 1 to 6 components");
  if (selected == 0 || selected >= (1u << n_rows))
    throw std::invalid_argument("components must name at least one of the base's " + std::to_string(n_rows) +
                                " components and no other");
}

void PerturbationMap::check_query(const Eigen::Ref<const Eigen::VectorXd>& q,
                                  const Eigen::Ref<const Eigen::MatrixXd>& rows) const {
  require_size("q", q.size(), n_joints_);
  require_shape("rows", rows.rows(), rows.cols(), n_selected_, n_joints_);
}

}  // namespace zpm
