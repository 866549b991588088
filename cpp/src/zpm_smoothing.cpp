#include "zpm/zpm_smoothing.hpp"

namespace zpm {

namespace {

double polyline_length(const Eigen::VectorXd& from, const std::vector<Eigen::VectorXd>& arc,
                       const Eigen::VectorXd& to) {
  double length = 0.0;
  const Eigen::VectorXd* previous = &from;
  for (const auto& state : arc) {
    length += (state - *previous).norm();
    previous = &state;
  }
  return length + (to - *previous).norm();
}

class Smoother {
 public:
  Smoother(ZpmSteering& steering, const ZpmSteering::MotionCheck& motion_valid, ompl::RNG& rng,
           const std::function<bool()>& stop, double tolerance)
      : steering_(steering), motion_valid_(motion_valid), rng_(rng), stop_(stop), tolerance_(tolerance) {}

  // Smooths vertices [i, j] of path into out (which already ends with vertex i).
  void smooth(const ZpmPath& path, std::size_t i, std::size_t j, ZpmPath& out) {
    if (j - i >= 2 && !stop_()) {
      std::vector<Eigen::VectorXd> arc;
      if (shortcut(path, i, j, arc)) {
        out.arcs.push_back(std::move(arc));
        out.vertices.push_back(path.vertices[j]);
        ++kept_;
        return;
      }
      const std::size_t k = static_cast<std::size_t>(rng_.uniformInt(static_cast<int>(i) + 1, static_cast<int>(j) - 1));
      smooth(path, i, k, out);
      smooth(path, k, j, out);
      return;
    }
    for (std::size_t k = i; k < j; ++k) {
      out.arcs.push_back(path.arcs[k]);
      out.vertices.push_back(path.vertices[k + 1]);
    }
  }

  int kept() const { return kept_; }

 private:
  bool shortcut(const ZpmPath& path, std::size_t i, std::size_t j, std::vector<Eigen::VectorXd>& arc) {
    const Eigen::VectorXd& target = path.vertices[j];
    double old_length = 0.0;
    for (std::size_t k = i; k < j; ++k) old_length += polyline_length(path.vertices[k], path.arcs[k], path.vertices[k + 1]);
    Eigen::VectorXd current = path.vertices[i];
    auto record = [&](const Eigen::VectorXd& state) {
      arc.push_back(state);
      return !stop_();
    };
    const SteeringResult result = steering_.extend(current, target, tolerance_, motion_valid_, record);
    if (result.stop != SteeringStop::kReached) return false;
    // The chord from the last steering state to the vertex must be valid too.
    if (!arc.empty() && (arc.back() - target).norm() > 0.0 && !motion_valid_(arc.back(), target)) return false;
    if (!arc.empty() && (arc.back() - target).norm() == 0.0) arc.pop_back();
    return polyline_length(path.vertices[i], arc, target) < old_length;
  }

  ZpmSteering& steering_;
  const ZpmSteering::MotionCheck& motion_valid_;
  ompl::RNG& rng_;
  const std::function<bool()>& stop_;
  double tolerance_;
  int kept_ = 0;
};

}  // namespace

std::vector<Eigen::VectorXd> ZpmPath::dense() const {
  std::vector<Eigen::VectorXd> states;
  for (std::size_t k = 0; k < vertices.size(); ++k) {
    states.push_back(vertices[k]);
    if (k < arcs.size()) states.insert(states.end(), arcs[k].begin(), arcs[k].end());
  }
  return states;
}

int smooth_zpm_path(ZpmPath& path, ZpmSteering& steering, const ZpmSteering::MotionCheck& motion_valid,
                    ompl::RNG& rng, int passes, const std::function<bool()>& stop, double tolerance) {
  Smoother smoother(steering, motion_valid, rng, stop, tolerance);
  for (int pass = 0; pass < passes && path.vertices.size() > 2; ++pass) {
    ZpmPath out;
    out.vertices.push_back(path.vertices.front());
    smoother.smooth(path, 0, path.vertices.size() - 1, out);
    path = std::move(out);
  }
  return smoother.kept();
}

}  // namespace zpm
