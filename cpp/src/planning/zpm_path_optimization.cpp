#include "zpm/planning/zpm_path_optimization.hpp"

#include <Eigen/SparseCore>
#include <Eigen/SparseCholesky>

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "zpm/manifold/zpm_steering.hpp"

namespace zpm {

void PathOptimizationSettings::check() const {
  kIterations.check("iterations", iterations);
  kClearanceMargin.check("clearance_margin", clearance_margin);
  kClearanceWeight.check("clearance_weight", clearance_weight);
  kStepSizeRange.check("rebuild_step", rebuild_step);
  kRebuildStride.check("rebuild_stride", rebuild_stride);
}

namespace {

// The l1 weight of the horizontality residual in the merit: above the
// constraints' multipliers, so that SQP steps descend it.
constexpr double kMeritWeight = 10.0;
// Central differences for P's derivative (rad) and the clearance's gradient.
constexpr double kDifferenceStep = 1e-5;
constexpr double kClearanceStep = 1e-4;
// Halvings of a step before the optimisation ends.
constexpr int kLineSearchHalvings = 10;
constexpr double kRegularisation = 1e-9;
// A step that lowers the merit by less than this fraction ends the optimisation.
constexpr double kStall = 1e-4;

using States = std::vector<Eigen::VectorXd>;

class Optimiser {
 public:
  Optimiser(const PerturbationMap& model, const MotionCheck& motion_valid, const ClearanceFunction& clearance,
            const PathOptimizationSettings& settings)
      : model_(model),
        motion_valid_(motion_valid),
        clearance_(clearance),
        settings_(settings),
        n_(model.n_joints()),
        r_(model.n_selected()),
        map_scratch_(model.make_scratch()),
        rows_(r_, n_),
        shifted_rows_(r_, n_) {}

  // SQP steps on x's interior states while the merit falls and every segment stays valid.
  int run(States& x, const std::function<bool()>& stop) {
    Eigen::VectorXd residual = horizontality(x);
    double current = merit(x, residual);
    int kept = 0;
    bool stalled = false;
    for (int it = 0; it < settings_.iterations && !(stop && stop()); ++it) {
      Eigen::VectorXd step;
      if (!solve_step(x, residual, step)) break;
      bool accepted = false;
      double t = 1.0;
      for (int h = 0; h <= kLineSearchHalvings && !accepted; ++h, t *= 0.5) {
        States y = x;
        for (std::size_t i = 1; i + 1 < y.size(); ++i) y[i] += t * step.segment(static_cast<Eigen::Index>(i - 1) * n_, n_);
        const Eigen::VectorXd y_residual = horizontality(y);
        const double y_merit = merit(y, y_residual);
        if (y_merit < current && segments_valid(y)) {
          x = std::move(y);
          residual = y_residual;
          stalled = y_merit > (1.0 - kStall) * current;
          current = y_merit;
          accepted = true;
        }
      }
      if (!accepted) break;
      ++kept;
      if (stalled) break;
    }
    return kept;
  }

 private:
  // P at segment k's midpoint times its chord, for every segment.
  Eigen::VectorXd horizontality(const States& x) {
    const Eigen::Index segments = static_cast<Eigen::Index>(x.size()) - 1;
    Eigen::VectorXd c(r_ * segments);
    for (Eigen::Index k = 0; k < segments; ++k) {
      model_.selected_rows(0.5 * (x[k] + x[k + 1]), *map_scratch_, rows_);
      c.segment(k * r_, r_) = rows_ * (x[k + 1] - x[k]);
    }
    return c;
  }

  double shortfall(const Eigen::VectorXd& state) {
    return std::max(0.0, settings_.clearance_margin - clearance_(state));
  }

  double merit(const States& x, const Eigen::VectorXd& residual) {
    double energy = 0.0, penalty = 0.0;
    for (std::size_t k = 0; k + 1 < x.size(); ++k) energy += (x[k + 1] - x[k]).squaredNorm();
    for (std::size_t i = 1; i + 1 < x.size(); ++i) penalty += std::pow(shortfall(x[i]), 2);
    return energy + kMeritWeight * residual.lpNorm<1>() + settings_.clearance_weight * penalty;
  }

  bool segments_valid(const States& x) const {
    for (std::size_t k = 0; k + 1 < x.size(); ++k)
      if (!motion_valid_(x[k], x[k + 1])) return false;
    return true;
  }

  // The KKT system of the step: the energy's block-tridiagonal Hessian and the
  // penalty's Gauss-Newton term, the linearised horizontality as constraints.
  bool solve_step(const States& x, const Eigen::VectorXd& residual, Eigen::VectorXd& step) {
    const int interior = static_cast<int>(x.size()) - 2;
    const int segments = interior + 1;
    const int unknowns = interior * n_;
    std::vector<Eigen::Triplet<double>> entries;
    Eigen::VectorXd rhs = Eigen::VectorXd::Zero(unknowns + r_ * segments);
    for (int i = 0; i < interior; ++i) {
      const Eigen::VectorXd& here = x[i + 1];
      rhs.segment(i * n_, n_) = -2.0 * (2.0 * here - x[i] - x[i + 2]);
      for (int j = 0; j < n_; ++j) {
        entries.emplace_back(i * n_ + j, i * n_ + j, 4.0);
        if (i + 1 < interior) {
          entries.emplace_back(i * n_ + j, (i + 1) * n_ + j, -2.0);
          entries.emplace_back((i + 1) * n_ + j, i * n_ + j, -2.0);
        }
      }
      // The penalty's block is always entered (zero where clearance suffices): one pattern, analysed once.
      const double short_by = shortfall(here);
      if (short_by <= 0.0) {
        for (int a = 0; a < n_; ++a)
          for (int b = 0; b < n_; ++b) entries.emplace_back(i * n_ + a, i * n_ + b, 0.0);
        continue;
      }
      Eigen::VectorXd gradient(n_);
      Eigen::VectorXd probe = here;
      for (int j = 0; j < n_; ++j) {
        probe[j] = here[j] + kClearanceStep;
        const double up = clearance_(probe);
        probe[j] = here[j] - kClearanceStep;
        gradient[j] = (up - clearance_(probe)) / (2.0 * kClearanceStep);
        probe[j] = here[j];
      }
      const double w = settings_.clearance_weight;
      rhs.segment(i * n_, n_) += 2.0 * w * short_by * gradient;
      for (int a = 0; a < n_; ++a)
        for (int b = 0; b < n_; ++b) entries.emplace_back(i * n_ + a, i * n_ + b, 2.0 * w * gradient[a] * gradient[b]);
    }
    Eigen::MatrixXd derivative(r_, n_);
    for (int k = 0; k < segments; ++k) {
      const Eigen::VectorXd mid = 0.5 * (x[k] + x[k + 1]);
      const Eigen::VectorXd chord = x[k + 1] - x[k];
      model_.selected_rows(mid, *map_scratch_, rows_);
      Eigen::VectorXd probe = mid;
      for (int j = 0; j < n_; ++j) {  // column j: dP/dtheta_j at the midpoint, times the chord
        probe[j] = mid[j] + kDifferenceStep;
        model_.selected_rows(probe, *map_scratch_, shifted_rows_);
        derivative.col(j) = shifted_rows_ * chord;
        probe[j] = mid[j] - kDifferenceStep;
        model_.selected_rows(probe, *map_scratch_, shifted_rows_);
        derivative.col(j) = (derivative.col(j) - shifted_rows_ * chord) / (2.0 * kDifferenceStep);
        probe[j] = mid[j];
      }
      const int row = unknowns + k * r_;
      const auto add_block = [&](int state, double sign) {
        for (int a = 0; a < r_; ++a)
          for (int b = 0; b < n_; ++b) {
            const double value = sign * rows_(a, b) + 0.5 * derivative(a, b);
            entries.emplace_back(row + a, state * n_ + b, value);
            entries.emplace_back(state * n_ + b, row + a, value);
          }
      };
      if (k >= 1) add_block(k - 1, -1.0);  // x_k is interior state k - 1
      if (k + 1 <= interior) add_block(k, 1.0);
      rhs.segment(row, r_) = -residual.segment(static_cast<Eigen::Index>(k) * r_, r_);
    }
    // A small negative block for the constraints makes the system quasi-definite (the energy's Hessian is
    // positive definite), so that LDL^T factorises it in any order, dependent rows included.
    for (int a = 0; a < r_ * segments; ++a) entries.emplace_back(unknowns + a, unknowns + a, -kRegularisation);
    kkt_.resize(rhs.size(), rhs.size());
    kkt_.setFromTriplets(entries.begin(), entries.end());
    if (!analysed_) {
      ldlt_.analyzePattern(kkt_);
      analysed_ = true;
    }
    ldlt_.factorize(kkt_);
    if (ldlt_.info() != Eigen::Success) return false;
    const Eigen::VectorXd solution = ldlt_.solve(rhs);
    if (ldlt_.info() != Eigen::Success || !solution.allFinite()) return false;
    step = solution.head(unknowns);
    return true;
  }

  const PerturbationMap& model_;
  const MotionCheck& motion_valid_;
  const ClearanceFunction& clearance_;
  const PathOptimizationSettings& settings_;
  const int n_, r_;
  std::unique_ptr<PerturbationMap::Scratch> map_scratch_;
  Eigen::MatrixXd rows_, shifted_rows_;
  Eigen::SparseMatrix<double> kkt_;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt_;
  bool analysed_ = false;
};

}  // namespace

PathOptimization optimize_zpm_path(ZpmPath& path, std::shared_ptr<const PerturbationMap> model,
                                   ZpmConnector& connector, const MotionCheck& motion_valid,
                                   const ClearanceFunction& clearance, const PathOptimizationSettings& settings,
                                   const std::function<bool()>& stop) {
  settings.check();
  PathOptimization outcome;
  outcome.arc = path.arc_length();
  States x = path.dense();
  if (x.size() < 3) return outcome;
  Optimiser optimiser(*model, motion_valid, clearance, settings);
  outcome.iterations = optimiser.run(x, stop);
  outcome.optimised_arc = polyline_length(x, 0, x.size() - 1);
  if (outcome.iterations == 0 || (stop && stop())) return outcome;

  // Exact again: steering towards every rebuild_stride-th state, then one connection to the end.
  SteeringSettings steering_settings;
  steering_settings.dt = settings.rebuild_step;
  steering_settings.max_arc = kMaxArcRange.high;
  ZpmSteering steering(model, steering_settings);
  Eigen::VectorXd current = x.front();
  States steered;
  const auto record = [&](const Eigen::VectorXd& shape) {
    steered.push_back(shape);
    return !(stop && stop());
  };
  for (std::size_t k = settings.rebuild_stride; k + 1 < x.size(); k += settings.rebuild_stride) {
    const SteeringResult result = steering.extend(current, x[k], 1e-12, motion_valid, record);
    if (result.stop == SteeringStop::kInvalid || result.stop == SteeringStop::kInterrupted) return outcome;
  }
  const double so_far = polyline_length(x.front(), steered, current);
  // A longer curve is refused before its refinement; the rebuilt path is measured below.
  const ZpmConnection connection = connector.connect(current, x.back(), motion_valid, stop, outcome.arc - so_far);
  if (!connection.connected()) return outcome;

  ZpmPath rebuilt;
  rebuilt.vertices = {x.front()};
  if (!steered.empty()) {
    steered.pop_back();  // the last steered state is `current`, a vertex
    rebuilt.arcs.push_back(std::move(steered));
    rebuilt.vertices.push_back(current);
  }
  rebuilt.arcs.push_back(interior_states(connection.path));
  rebuilt.vertices.push_back(x.back());
  const double arc = rebuilt.arc_length();
  if (arc >= outcome.arc - 1e-9) return outcome;
  path = std::move(rebuilt);
  outcome.replaced = true;
  outcome.arc = arc;
  return outcome;
}

}  // namespace zpm
