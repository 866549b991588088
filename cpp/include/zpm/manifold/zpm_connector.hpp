/// @file
/// Exact connection of two shapes on the zero-perturbation manifold, by
/// shooting.
///
/// The ZPM is a non-integrable distribution: nearby shapes are joined on it by
/// curves longer than the chord (the brackets of the null-space fields span
/// what the fields do not). The connector searches among the curves
///   theta'(s) = Proj_ZPM(theta) v(s),  v(s) = sum_m c_m cos(m pi s),  s in [0, 1],
/// m = 0..modes-1, c_m in R^n, integrated by `steps` ZeroPerturbationSteps (the
/// fourth-order zero-perturbation step of ZPM steering), step k along
/// v(s_k) / steps at its midpoint s_k. Every segment of every curve tried is
/// thus zero-perturbation to fourth order, whatever c is; the search only has
/// to bring the end theta_N(c) onto b. It solves theta_N(c) = b (n equations,
/// modes * n unknowns) by Levenberg-Marquardt with minimum-norm steps
/// dc = J^T (J J^T + mu I)^-1 (b - theta_N).
///
/// Sensitivities J = d theta_N / dc come from the variational equation of the
/// midpoint rule along the computed steps (directional derivatives of
/// Proj(theta) u by forward differences): one pass costs about n + 1 extra
/// projections per step, against modes * n whole extra passes for a
/// finite-difference Jacobian. It differs from
/// the exact derivative of the discrete map by O(step^2) relative, which
/// turns the last iterations' quadratic convergence linear with a small rate;
/// the end itself is always evaluated exactly. While the endpoint error e is
/// large, the trial curves' steps are solved to a residual of 1e-5 e (at
/// most 1e-5) rather than step_residual, which leaves far less than e in the
/// end and saves fixed-point iterations; a curve that reaches tolerance is
/// shot again at step_residual and must still be within it.
///
/// Drift: each step drifts O(|d|^5), so the drift per radian of arc falls as
/// max |d|^4 (about 1e-9 body lengths per rad at 0.05 rad on the 13-link
/// swimmer). A curve that converges with a step longer than max_step is
/// solved again, from its coefficients, with proportionally more steps: the
/// control is continuous in s, so the finer solve starts next to its answer,
/// and it starts from the coarse solve's Jacobian and damping, which differ
/// from its own by O(step^2). The coarse solve itself stops at an endpoint
/// error of 1e-6 rad (or tolerance, if larger): refining moves the end far
/// more than that, and a curve already fine enough is solved on from there.
///
/// A converged curve is kept only if every segment passes motion_valid
/// (collisions and joint limits) and its arc is at most max_arc. A curve that
/// still collides while converging is abandoned early: the coarse curve is
/// checked once at iteration check_iteration and once when its endpoint error
/// first falls below check_error: by then almost every curve that will end
/// colliding already collides, and most planning time is spent on such
/// curves. Otherwise,
/// and when the solve stalls, the next initial guess is tried: the first is
/// the chord (c_0 = b - a), the others add random cosine modes (spread rad per
/// coefficient) from the connector's seeded generator, so that the search
/// sweeps different homotopy classes of curves around obstacles.
///
/// With bracket_guess, the first guess also carries the loop the first
/// brackets at the chord's midpoint price for its vertical part (brackets.hpp):
/// a chord across the ZPM projects to no motion at all, and near such a curve
/// the end's sensitivity to c lacks the vertical directions, so the chord
/// alone cannot start a solve there. Modes 1 and 2 along the loop's dominant
/// plane (r, l) of the area matrix K, c_1 = g N r and c_2 = g N l, enclose the
/// area 2 g^2 / (3 pi^2) in it; g is chosen so that this is K's largest
/// singular value.
#pragma once

#include <ompl/util/RandomNumbers.h>

#include <Eigen/Core>
#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <vector>

#include "zpm/manifold/brackets.hpp"
#include "zpm/manifold/perturbation_map.hpp"
#include "zpm/manifold/zero_perturbation_step.hpp"
#include "zpm/math/range.hpp"
#include "zpm/math/types.hpp"

namespace zpm {

struct ConnectorSettings {
  int modes = 4;                      ///< cosine modes per joint (m = 0..modes-1)
  int steps = 32;                     ///< zero-perturbation steps from a to b while solving
  double max_step = 0.05;             ///< rad; a converged curve with a longer step is re-solved with more steps
  int max_iterations = 30;            ///< Levenberg-Marquardt iterations per initial guess
  int guesses = 4;                    ///< initial guesses tried (the chord first)
  double spread = 0.5;                ///< rad; standard deviation of the random modes of later guesses
  double tolerance = 1e-10;           ///< rad; endpoint error at which a solve has converged
  double max_arc = 20.0;              ///< rad; longer curves are refused (they swing the arms wide)
  int step_iterations = 30;           ///< fixed-point iterations allowed per step
  double step_residual = 1e-12;       ///< |S_mean d| / |d| at which a step of a returned curve is accepted
  double rank_tolerance = kDefaultRankTolerance;
  int check_iteration = 8;            ///< the coarse curve is checked for validity at this iteration (0: never)
  double check_error = 3e-2;          ///< rad; and when its endpoint error first falls below this (0: never)
  bool bracket_guess = true;          ///< the first guess adds the brackets' loop (needs modes >= 3)

  /// Each setting's range, declared once: check() and the bindings read them.
  static constexpr ParameterRange kModes{1, 1, 16}, kSteps{4, 1, 1000}, kMaxStep{1e-6, 0.01, 1.0},
      kMaxIterations{0, 1, 10000}, kGuesses{1, 1, 1000}, kSpread{0.0, 0.1, 100.0}, kTolerance{1e-14, 1e-14, 1e-3},
      kMaxArc{1e-3, 1.0, 1e4}, kStepIterations{1, 1, 1000}, kStepResidual{1e-16, 1e-13, 1e-6},
      kCheckIteration{0, 1, 10000}, kCheckError{0.0, 0.01, 1.0};
  /// Throws std::invalid_argument naming the first setting outside its range.
  void check() const;

  /// The profile ZPMRRT joins its trees with (and ZPMRRTstar): one initial
  /// guess per attempt (a failed attempt costs one solve; the trees soon offer
  /// other pairs), 16 steps and a validity check at iteration 4 (most attempts
  /// end colliding: coarser and earlier makes them cheaper; a connected curve
  /// is refined all the same), and no brackets' loop (it joined more gaps, but
  /// its loops then left the limits or collided: no plan was faster).
  static ConnectorSettings planner_joins();
};

/// Why a connection stopped.
enum class ConnectionStatus {
  kConnected,     ///< on b to within tolerance, valid throughout
  kInvalid,       ///< every curve collided or left the joint limits (converged, or abandoned while converging)
  kTooLong,       ///< converged, but longer than max_arc
  kNotConverged,  ///< no initial guess reached b (within max_iterations, or before its error stalled)
  kStepFailed,    ///< the ZPM step failed along every curve tried (singular shapes)
  kInterrupted,   ///< the termination condition fired
};

const char* to_string(ConnectionStatus status);

struct ZpmConnection {
  ConnectionStatus status = ConnectionStatus::kNotConverged;
  RowMatrix path;               ///< (steps + 1) x n from a (steps as refined); the last row within endpoint_error of b
  double arc_length = 0.0;      ///< rad, of path
  double endpoint_error = 0.0;  ///< rad, |last row - b| of the best curve found
  int iterations = 0;           ///< Levenberg-Marquardt iterations over all guesses
  int guesses = 0;              ///< initial guesses tried
  bool connected() const { return status == ConnectionStatus::kConnected; }
};

/// The states of a connection's curve strictly between its ends, in order: a
/// caller that joins two shapes it holds ends on the shapes themselves (the
/// last row is within the connector's tolerance of b).
std::vector<Eigen::VectorXd> interior_states(const RowMatrix& path);

class ZpmConnector {
 public:
  ZpmConnector(std::shared_ptr<const PerturbationMap> model, const ConnectorSettings& settings,
               std::uint_fast32_t seed = 0);

  /// Joins a to b on the ZPM. motion_valid may be empty (no obstacles, no
  /// limits); stop is polled once per iteration and may be empty. Curves
  /// longer than max_arc (when below settings.max_arc) are refused too, judged
  /// on the coarse curve before its refinement: a caller that wants only a
  /// connection shorter than a path it has (a smoothing shortcut) does not
  /// pay for refining one that is not. Throws std::invalid_argument if a or b
  /// do not have n_joints finite entries.
  ZpmConnection connect(const Eigen::VectorXd& a, const Eigen::VectorXd& b, const MotionCheck& motion_valid,
                     const std::function<bool()>& stop = {},
                     double max_arc = std::numeric_limits<double>::infinity());

  /// Integrates the curve of coefficients c (modes * n, mode-major: c_m is
  /// c.segment(m n, n)) from a, into shot_states(); with jacobian, also
  /// d end / dc into shot_jacobian(). False if a step failed. Public for tests
  /// and benchmarks of the integration and its sensitivities.
  /// With warm, each step starts from the mean rows of the same step of the
  /// current iterate's curve (see ZeroPerturbationStep::solve). Throws
  /// std::invalid_argument naming a or c if of the wrong size.
  bool shoot(const Eigen::VectorXd& a, const Eigen::VectorXd& c, bool jacobian, bool warm = false);
  const Eigen::MatrixXd& shot_states() const { return shot_states_; }      // n x (steps + 1)
  const Eigen::MatrixXd& shot_jacobian() const { return shot_jacobian_; }  // n x (modes n)

 private:
  /// Levenberg-Marquardt from coefficients_ until the endpoint error is at
  /// most tolerance; leaves the best curve in states_ and returns its
  /// endpoint error. With reuse_jacobian, starts from jacobian_ and the
  /// damping as the last solve left them (at other steps) instead of
  /// computing the Jacobian at the first curve and damping afresh. With
  /// motion_valid, abandons a curve that fails it at a check (see
  /// check_iteration), setting collided.
  double solve(const Eigen::VectorXd& a, const Eigen::VectorXd& b, double tolerance, bool reuse_jacobian,
               int& iterations, bool& step_failed, const std::function<bool()>& stop,
               const MotionCheck* motion_valid = nullptr, bool* collided = nullptr);
  /// Adds to coefficients_ the modes 1 and 2 of the loop the brackets at the
  /// midpoint of a and b price for the vertical part of b - a, if any.
  void add_bracket_loop(const Eigen::VectorXd& a, const Eigen::VectorXd& b);
  double arc_length() const;
  double longest_step() const;
  /// Sizes the buffers for this many steps (allocates only when it changes).
  void use_steps(int steps);
  bool valid(const MotionCheck& motion_valid);

  std::shared_ptr<const PerturbationMap> model_;
  ConnectorSettings settings_;
  ZpmDistanceEstimate estimate_;  ///< the brackets of bracket_guess
  Eigen::MatrixXd areas_;         ///< k x k, the loop's areas
  ZeroPerturbationStep zero_step_;
  ompl::RNG rng_;
  int n_;
  int steps_ = 0;  ///< of the solve under way: settings_.steps, or more once refined
  Eigen::MatrixXd modes_;         ///< modes x steps: cos(m pi s_k) / steps
  /// The current iterate's curve and sensitivities, and the last shot's (swapped in when accepted).
  Eigen::MatrixXd states_, shot_states_;      ///< n x (steps + 1), column k the state after k steps
  Eigen::MatrixXd rows_, shot_rows_;          ///< r x (steps n), block k the mean rows of step k
  Eigen::MatrixXd jacobian_, shot_jacobian_;  ///< n x (modes n)
  double damping_;                            ///< the damping mu of the last iteration, relative to the mean diagonal of J J^T
  Eigen::MatrixXd projector_, derivative_, lhs_;  ///< n x n
  Eigen::MatrixXd transfer_, mapped_;             ///< n x 2 n: [D, Proj] and (I - D / 2)^-1 [D, Proj]
  Eigen::MatrixXd solved_;                        ///< n x (modes n)
  Eigen::PartialPivLU<Eigen::MatrixXd> lu_;
  Eigen::VectorXd coefficients_, trial_, control_, step_, mid_, residual_;
  Eigen::VectorXd from_, to_, step_coefficients_, step_end_;
  Eigen::VectorXd errors_;  ///< endpoint error at the start of each iteration of a solve
  Eigen::MatrixXd normal_;        ///< n x n, J J^T + mu I
  Eigen::LDLT<Eigen::MatrixXd> ldlt_;
  Eigen::VectorXd multiplier_;
};

}  // namespace zpm
