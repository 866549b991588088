#include "zpm/math/substeps.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

namespace zpm {

long substep_count(double length, double max_step) {
  const double pieces = std::ceil(length / max_step);
  if (!(pieces <= kMaxSubsteps)) throw std::invalid_argument("path segment too long for max_step (over 1e8 substeps)");
  return std::max(1L, static_cast<long>(pieces));
}

void check_substep_total(const Eigen::Ref<const RowMatrix>& path, double max_step) {
  if (!(max_step > 0.0) || !std::isfinite(max_step)) throw std::invalid_argument("max_step must be positive");
  double total = 0.0;
  for (Eigen::Index k = 1; k < path.rows(); ++k) total += std::ceil((path.row(k) - path.row(k - 1)).norm() / max_step);
  if (!(total <= kMaxSubsteps)) {
    char text[160];
    std::snprintf(text, sizeof text, "path is too long for max_step=%g: %.3g substeps (at most %g)", max_step, total,
                  kMaxSubsteps);
    throw std::invalid_argument(text);
  }
}

}  // namespace zpm
