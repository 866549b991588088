#include "zpm/planning/zpm_smoothing.hpp"

#include <algorithm>
#include <cstdlib>
#include <utility>
#include <vector>

namespace zpm {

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

double polyline_length(const std::vector<Eigen::VectorXd>& states, std::size_t first, std::size_t last) {
  double length = 0.0;
  for (std::size_t k = first; k < last; ++k) length += (states[k + 1] - states[k]).norm();
  return length;
}

namespace {

class Smoother {
 public:
  Smoother(ZpmConnector& connector, const MotionCheck& motion_valid, ompl::RNG& rng,
           const std::function<bool()>& stop)
      : connector_(connector), motion_valid_(motion_valid), rng_(rng), stop_(stop) {}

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
    double old_length = 0.0;
    for (std::size_t k = i; k < j; ++k) old_length += polyline_length(path.vertices[k], path.arcs[k], path.vertices[k + 1]);
    if (refused(path.vertices[i], path.vertices[j])) return false;
    const ZpmConnection connection =
        connector_.connect(path.vertices[i], path.vertices[j], motion_valid_, stop_, old_length);
    if (!connection.connected() || connection.arc_length >= old_length) {
      // Not tried again in a later pass: the stretch between the same two
      // vertices is then no longer, and the planner's connector (one initial
      // guess, the chord) answers the same two ends the same way.
      if (connection.status != ConnectionStatus::kInterrupted) refused_.emplace_back(path.vertices[i], path.vertices[j]);
      return false;
    }
    arc = interior_states(connection.path);  // the ends are the vertices themselves
    return true;
  }

  bool refused(const Eigen::VectorXd& from, const Eigen::VectorXd& to) const {
    return std::any_of(refused_.begin(), refused_.end(),
                       [&](const auto& pair) { return pair.first == from && pair.second == to; });
  }

  ZpmConnector& connector_;
  const MotionCheck& motion_valid_;
  ompl::RNG& rng_;
  const std::function<bool()>& stop_;
  int kept_ = 0;
  // Pairs of vertices whose shortcut was refused (failed, or not shorter).
  std::vector<std::pair<Eigen::VectorXd, Eigen::VectorXd>> refused_;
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

double ZpmPath::arc_length() const {
  double length = 0.0;
  for (std::size_t k = 0; k + 1 < vertices.size(); ++k) length += polyline_length(vertices[k], arcs[k], vertices[k + 1]);
  return length;
}

bool shortcut_zpm_path(ZpmPath& path, ZpmConnector& connector, const MotionCheck& motion_valid, ompl::RNG& rng,
                       const std::function<bool()>& stop) {
  const std::vector<Eigen::VectorXd> states = path.dense();
  std::vector<bool> is_vertex(states.size(), false);
  for (std::size_t k = 0, at = 0; k < path.vertices.size(); ++k) {
    is_vertex[at] = true;
    if (k < path.arcs.size()) at += 1 + path.arcs[k].size();
  }
  const int last = static_cast<int>(states.size()) - 1;
  if (last < 2 || stop()) return false;
  int i = 0, j = 0;
  while (std::abs(i - j) < 2) {
    i = rng.uniformInt(0, last);
    j = rng.uniformInt(0, last);
  }
  if (i > j) std::swap(i, j);
  const double stretch = polyline_length(states, i, j);
  const ZpmConnection connection = connector.connect(states[i], states[j], motion_valid, stop, stretch);
  if (!connection.connected()) return false;
  std::vector<Eigen::VectorXd> curve = interior_states(connection.path);  // the ends are states i and j themselves
  // Below a nanoradian the order of summation decides, not the path.
  if (polyline_length(states[i], curve, states[j]) >= stretch - 1e-9) return false;

  ZpmPath out;
  std::vector<Eigen::VectorXd> arc;
  const auto add_vertex = [&](const Eigen::VectorXd& state) {
    if (!out.vertices.empty()) out.arcs.push_back(std::move(arc));
    arc.clear();
    out.vertices.push_back(state);
  };
  for (int k = 0; k <= last; ++k) {
    if (k == i) {
      add_vertex(states[i]);
      arc = std::move(curve);
      add_vertex(states[j]);
      k = j;
    } else if (is_vertex[k]) {
      add_vertex(states[k]);
    } else {
      arc.push_back(states[k]);
    }
  }
  path = std::move(out);
  return true;
}

int smooth_zpm_path(ZpmPath& path, ZpmConnector& connector, const MotionCheck& motion_valid,
                    ompl::RNG& rng, int passes, const std::function<bool()>& stop) {
  Smoother smoother(connector, motion_valid, rng, stop);
  for (int pass = 0; pass < passes && path.vertices.size() > 2; ++pass) {
    ZpmPath out;
    out.vertices.push_back(path.vertices.front());
    smoother.smooth(path, 0, path.vertices.size() - 1, out);
    path = std::move(out);
  }
  return smoother.kept();
}

}  // namespace zpm
