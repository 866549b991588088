#include "zpm/manifold/zpm_connector.hpp"
#include "zpm/math/checks.hpp"

#include <Eigen/SVD>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

namespace zpm {

namespace {
// Damping: the initial mu relative to the mean diagonal of J J^T, its bounds, and its factors.
constexpr double kInitialDamping = 1e-3, kMinDamping = 1e-14, kMaxDamping = 1e8;
constexpr double kDampingDown = 3.0, kDampingUp = 4.0;
// An accepted step with an updated Jacobian that shrinks the error by less than this refreshes it.
constexpr double kSlowProgress = 0.9;
// A solve whose endpoint error is still above kStallError (rad) and fell by
// less than a tenth over the last kStallWindow iterations has stalled, and
// such solves crawl and almost never converge: it is abandoned for the next
// initial guess (or the planner's next pair).
constexpr int kStallWindow = 6;
constexpr double kStallRatio = 0.9, kStallError = 3e-2;
// While the endpoint error is e, the steps are solved to a residual of
// kResidualPerError * e (at most kLoosestResidual, at least the settings'
// step_residual): what they then leave in the endpoint is far below e, and
// the fixed-point iterations that a tight residual costs are saved until e
// is small. A curve accepted as connected is shot again at step_residual.
constexpr double kResidualPerError = 1e-5, kLoosestResidual = 1e-5;
// The coarse curve is solved to this endpoint error (rad) only: refining it
// moves its end by far more, so the fine solve starts there whatever the
// coarse one reached (the measurement is in the tuning notes).
constexpr double kCoarseTolerance = 1e-6;
const double kPi = std::acos(-1.0);
}  // namespace

std::vector<Eigen::VectorXd> interior_states(const RowMatrix& path) {
  std::vector<Eigen::VectorXd> states;
  for (Eigen::Index r = 1; r + 1 < path.rows(); ++r) states.emplace_back(path.row(r).transpose());
  return states;
}

const char* to_string(ConnectionStatus status) {
  switch (status) {
    case ConnectionStatus::kConnected: return "connected";
    case ConnectionStatus::kInvalid: return "invalid";
    case ConnectionStatus::kTooLong: return "too long";
    case ConnectionStatus::kNotConverged: return "not converged";
    case ConnectionStatus::kStepFailed: return "step failed";
    case ConnectionStatus::kInterrupted: return "interrupted";
  }
  return "unknown";
}

void ConnectorSettings::check() const {
  kModes.check("modes", modes);
  kSteps.check("steps", steps);
  kMaxStep.check("max_step", max_step);
  kMaxIterations.check("max_iterations", max_iterations);
  kGuesses.check("guesses", guesses);
  kSpread.check("spread", spread);
  kTolerance.check("tolerance", tolerance);
  kMaxArc.check("max_arc", max_arc);
  kStepIterations.check("step_iterations", step_iterations);
  kStepResidual.check("step_residual", step_residual);
  kRankToleranceRange.check("rank_tolerance", rank_tolerance);
  kCheckIteration.check("check_iteration", check_iteration);
  kCheckError.check("check_error", check_error);
}

ConnectorSettings ConnectorSettings::planner_joins() {
  ConnectorSettings settings;
  settings.guesses = 1;
  settings.steps = 16;
  settings.check_iteration = 4;
  settings.bracket_guess = false;
  return settings;
}

ZpmConnector::ZpmConnector(std::shared_ptr<const PerturbationMap> model, const ConnectorSettings& settings,
                           std::uint_fast32_t seed)
    : model_(std::move(model)),
      settings_(checked(settings)),
      estimate_(*model_, settings.rank_tolerance),
      zero_step_(model_, settings.step_iterations, settings.step_residual, settings.rank_tolerance),
      n_(model_->n_joints()),
      lu_(n_),
      ldlt_(n_) {
  const auto& s = settings_;
  rng_.setLocalSeed(seed);
  const int unknowns = s.modes * n_;
  use_steps(s.steps);
  jacobian_.resize(n_, unknowns);
  shot_jacobian_.resize(n_, unknowns);
  damping_ = kInitialDamping;
  projector_.resize(n_, n_);
  derivative_.resize(n_, n_);
  lhs_.resize(n_, n_);
  transfer_.resize(n_, 2 * n_);
  mapped_.resize(n_, 2 * n_);
  solved_.resize(n_, unknowns);
  normal_.resize(n_, n_);
  for (Eigen::VectorXd* v : {&control_, &step_, &mid_, &residual_, &multiplier_,
                             &from_, &to_})
    v->resize(n_);
  coefficients_.resize(unknowns);
  errors_.resize(std::max(s.max_iterations, 1));
  trial_.resize(unknowns);
  step_coefficients_.resize(unknowns);
  step_end_.resize(n_);
}

void ZpmConnector::use_steps(int steps) {
  if (steps == steps_) return;
  steps_ = steps;
  const int modes = settings_.modes;
  modes_.resize(modes, steps);
  for (int k = 0; k < steps; ++k)
    for (int m = 0; m < modes; ++m) modes_(m, k) = std::cos(m * kPi * (k + 0.5) / steps) / steps;
  states_.resize(n_, steps + 1);
  shot_states_.resize(n_, steps + 1);
  rows_.resize(model_->n_selected(), steps * n_);
  shot_rows_.resize(model_->n_selected(), steps * n_);
}

bool ZpmConnector::shoot(const Eigen::VectorXd& a, const Eigen::VectorXd& c, bool jacobian, bool warm) {
  require_size("a", a.size(), n_);
  require_size("c", c.size(), modes_.rows() * n_);
  const Eigen::Map<const Eigen::MatrixXd> coefficients(c.data(), n_, modes_.rows());
  shot_states_.col(0) = a;
  if (jacobian) shot_jacobian_.setZero();
  for (int k = 0; k < steps_; ++k) {
    control_.noalias() = coefficients * modes_.col(k);
    const Eigen::Ref<const Eigen::MatrixXd> previous = rows_.middleCols(k * n_, n_);
    if (!zero_step_.solve(shot_states_.col(k), control_, 0.0, step_, warm ? &previous : nullptr)) return false;
    shot_rows_.middleCols(k * n_, n_) = zero_step_.last_mean_rows();
    shot_states_.col(k + 1) = shot_states_.col(k) + step_;
    if (!jacobian) continue;
    // The step is d = f(theta_k + d / 2, c) with f(theta, c) = Proj(theta) u(c)
    // to the order that matters here, so (I - D / 2) dd = D dtheta_k + Proj du,
    // D = df / dtheta at the midpoint.
    mid_ = shot_states_.col(k) + 0.5 * step_;
    zero_step_.projection_jacobian(mid_, control_, projector_, derivative_);
    lhs_ = -0.5 * derivative_;
    lhs_.diagonal().array() += 1.0;
    lu_.compute(lhs_);
    // (I - D / 2)^-1 applied to D and Proj (2 n columns), not to the modes n columns of D J + Proj du.
    transfer_.leftCols(n_) = derivative_;
    transfer_.rightCols(n_) = projector_;
    mapped_ = lu_.solve(transfer_);
    solved_.noalias() = mapped_.leftCols(n_) * shot_jacobian_;
    for (Eigen::Index m = 0; m < modes_.rows(); ++m) solved_.middleCols(m * n_, n_) += modes_(m, k) * mapped_.rightCols(n_);
    shot_jacobian_ += solved_;
  }
  return shot_states_.allFinite();
}

double ZpmConnector::solve(const Eigen::VectorXd& a, const Eigen::VectorXd& b, double tolerance, bool reuse_jacobian,
                           int& iterations, bool& step_failed, const std::function<bool()>& stop,
                           const MotionCheck* motion_valid, bool* collided) {
  const int last = steps_;
  zero_step_.set_residual_tolerance(settings_.step_residual);
  if (!shoot(a, coefficients_, !reuse_jacobian)) {
    step_failed = true;
    return std::numeric_limits<double>::infinity();
  }
  std::swap(states_, shot_states_);
  std::swap(rows_, shot_rows_);
  if (!reuse_jacobian) std::swap(jacobian_, shot_jacobian_);
  bool exact_jacobian = !reuse_jacobian;
  residual_ = b - states_.col(last);
  double error = residual_.norm();
  double mu = -1.0;
  bool checked_error = settings_.check_error <= 0.0;
  double loosest = std::max(kLoosestResidual, settings_.step_residual);
  const auto residual_for = [&](double e) {
    return std::clamp(kResidualPerError * e, settings_.step_residual, loosest);
  };
  bool tight = true;  // states_ shot at step_residual
  // The current curve shot again at step_residual; false if a step failed.
  const auto shoot_tight = [&] {
    zero_step_.set_residual_tolerance(settings_.step_residual);
    tight = true;
    if (!shoot(a, coefficients_, false, true)) {
      error = std::numeric_limits<double>::infinity();
      return false;
    }
    std::swap(states_, shot_states_);
    std::swap(rows_, shot_rows_);
    residual_ = b - states_.col(last);
    error = residual_.norm();
    return true;
  };
  const auto converged_tight = [&] {
    return error <= tolerance && (tight || (shoot_tight() && error <= tolerance));
  };
  for (int it = 0; it < settings_.max_iterations && !converged_tight(); ++it) {
    if (stop && stop()) break;
    errors_(it) = error;
    if (it >= 2 * kStallWindow && error > kStallError && error > kStallRatio * errors_(it - kStallWindow)) break;
    if (motion_valid && *motion_valid) {
      const bool at_iteration = it == settings_.check_iteration && it > 0;
      const bool below = !checked_error && error < settings_.check_error;
      checked_error |= below;
      if ((at_iteration || below) && !valid(*motion_valid)) {
        *collided = true;
        break;
      }
    }
    ++iterations;
    // Minimum-norm step of the damped linearisation: dc = J^T (J J^T + mu I)^-1 r.
    normal_.noalias() = jacobian_ * jacobian_.transpose();
    const double scale = normal_.diagonal().mean();
    if (mu < 0.0) mu = (reuse_jacobian ? damping_ : kInitialDamping) * scale;
    damping_ = mu / scale;
    normal_.diagonal().array() += mu;
    ldlt_.compute(normal_);
    multiplier_ = ldlt_.solve(residual_);
    step_coefficients_.noalias() = jacobian_.transpose() * multiplier_;
    trial_ = coefficients_ + step_coefficients_;
    zero_step_.set_residual_tolerance(residual_for(error));
    const bool shot = shoot(a, trial_, false, true);
    const double trial_error = shot ? (b - shot_states_.col(last)).norm() : std::numeric_limits<double>::infinity();
    if (trial_error < error) {
      // Broyden's rank-one update makes J map the step taken onto the change
      // of the end it caused: a forward pass costs a third of one with the
      // variational equation, and the exact Jacobian returns when the
      // updated one stops making good progress.
      step_end_ = shot_states_.col(last) - states_.col(last);
      step_end_.noalias() -= jacobian_ * step_coefficients_;
      jacobian_.noalias() += (step_end_ / step_coefficients_.squaredNorm()) * step_coefficients_.transpose();
      std::swap(states_, shot_states_);
      std::swap(rows_, shot_rows_);
      coefficients_.swap(trial_);
      tight = zero_step_.residual_tolerance() <= settings_.step_residual;
      residual_ = b - states_.col(last);
      const bool slow = trial_error > kSlowProgress * error;
      error = trial_error;
      mu = std::max(mu / kDampingDown, kMinDamping * scale);
      exact_jacobian = false;
      if (!slow) continue;
    } else if (exact_jacobian) {
      mu *= kDampingUp;
      if (mu <= kMaxDamping * scale) continue;
      if (loosest <= settings_.step_residual) break;  // stalled: no step along the gradient helps
      // Or the loose steps' rounding hides the little progress left: go on with tight ones.
      loosest = settings_.step_residual;
      mu = kInitialDamping * scale;
      if (!shoot_tight()) break;
      continue;
    }
    // The updated Jacobian failed or slowed down: recompute it at the current curve.
    if (!shoot(a, coefficients_, true, true)) break;
    std::swap(jacobian_, shot_jacobian_);
    exact_jacobian = true;
  }
  converged_tight();
  zero_step_.set_residual_tolerance(settings_.step_residual);  // for shoot() called on its own
  return error;
}

double ZpmConnector::longest_step() const {
  double longest = 0.0;
  for (int k = 0; k < steps_; ++k) longest = std::max(longest, (states_.col(k + 1) - states_.col(k)).norm());
  return longest;
}

double ZpmConnector::arc_length() const {
  double arc = 0.0;
  for (int k = 0; k < steps_; ++k) arc += (states_.col(k + 1) - states_.col(k)).norm();
  return arc;
}

bool ZpmConnector::valid(const MotionCheck& motion_valid) {
  if (!motion_valid) return true;
  for (int k = 0; k < steps_; ++k) {
    from_ = states_.col(k);
    to_ = states_.col(k + 1);
    if (!motion_valid(from_, to_)) return false;
  }
  return true;
}

void ZpmConnector::add_bracket_loop(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  estimate_.at(0.5 * (a + b));
  if (!estimate_.loop_areas(b - a, areas_)) return;
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(areas_, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const double gain = M_PI * std::sqrt(1.5 * svd.singularValues()(0));
  coefficients_.segment(n_, n_) += gain * (estimate_.basis() * svd.matrixV().col(0));
  coefficients_.segment(2 * n_, n_) += gain * (estimate_.basis() * svd.matrixU().col(0));
}

ZpmConnection ZpmConnector::connect(const Eigen::VectorXd& a, const Eigen::VectorXd& b, const MotionCheck& motion_valid,
                                 const std::function<bool()>& stop, double max_arc) {
  if (a.size() != n_ || !a.allFinite()) throw std::invalid_argument("a must have n_joints finite entries");
  if (b.size() != n_ || !b.allFinite()) throw std::invalid_argument("b must have n_joints finite entries");
  if (std::isnan(max_arc)) throw std::invalid_argument("max_arc must not be NaN");
  const double longest_arc = std::min(max_arc, settings_.max_arc);
  ZpmConnection out;
  bool invalid = false, too_long = false, every_step_failed = true, interrupted = false;
  out.endpoint_error = std::numeric_limits<double>::infinity();
  for (int guess = 0; guess < settings_.guesses; ++guess) {
    if (stop && stop()) {
      interrupted = true;
      break;
    }
    coefficients_.setZero();
    coefficients_.head(n_) = b - a;
    if (guess == 0 && settings_.bracket_guess && settings_.modes >= 3) add_bracket_loop(a, b);
    if (guess > 0)
      for (Eigen::Index i = n_; i < coefficients_.size(); ++i) coefficients_(i) = rng_.gaussian(0.0, settings_.spread);
    bool step_failed = false;
    double error = 0.0;
    bool converged = false;
    const auto acceptable = [&] { return converged && arc_length() <= longest_arc && valid(motion_valid); };
    use_steps(settings_.steps);
    bool collided = false;
    // The coarse curve decides first: a refined curve lies within O(step^2)
    // of it, so one that collides or swings too wide is dropped before the
    // costlier fine solve.
    const double coarse_tolerance = std::max(kCoarseTolerance, settings_.tolerance);
    error = solve(a, b, coarse_tolerance, false, out.iterations, step_failed, stop, &motion_valid, &collided);
    converged = !step_failed && error <= coarse_tolerance;
    bool keep = acceptable();
    const double longest = keep ? longest_step() : 0.0;
    if (keep && (longest > settings_.max_step || error > settings_.tolerance)) {
      if (longest > settings_.max_step) use_steps(static_cast<int>(std::ceil(steps_ * longest / settings_.max_step)));
      // The coarse curve's Jacobian is the fine one's to O(step^2): computing it again would cost three shots.
      error = solve(a, b, settings_.tolerance, true, out.iterations, step_failed, stop);
      converged = !step_failed && error <= settings_.tolerance;
      keep = acceptable();
    }
    ++out.guesses;
    every_step_failed &= step_failed;
    if (step_failed) continue;
    const double arc = arc_length();
    if (keep || error < out.endpoint_error) {
      out.path = states_.transpose();
      out.arc_length = arc;
      out.endpoint_error = error;
    }
    if (keep) {
      out.status = ConnectionStatus::kConnected;
      return out;
    }
    if (collided)
      invalid = true;
    else if (converged)
      (arc > longest_arc ? too_long : invalid) = true;
    if (stop && stop()) {
      interrupted = true;
      break;
    }
  }
  if (interrupted)
    out.status = ConnectionStatus::kInterrupted;
  else if (invalid)
    out.status = ConnectionStatus::kInvalid;
  else if (too_long)
    out.status = ConnectionStatus::kTooLong;
  else if (every_step_failed)
    out.status = ConnectionStatus::kStepFailed;
  else
    out.status = ConnectionStatus::kNotConverged;
  return out;
}

}  // namespace zpm
