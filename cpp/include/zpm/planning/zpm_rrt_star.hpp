/// @file
/// ZPM-RRT*: an anytime, asymptotically optimal ZPM-RRT (Karaman and
/// Frazzoli's RRT*, with the exact connection as its two-point steering).
#pragma once

#include <ompl/base/OptimizationObjective.h>

#include <chrono>
#include <functional>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "zpm/planning/zpm_rrt.hpp"

namespace zpm {

/**
   @anchor gZPMRRTstar
   @par Short description
   ZPM-RRT* grows ZPM-RRT's trees in exact mode (one from OMPL's start state,
   one from each goal state, every edge on the ZPM) and, like RRT*, gives each
   new vertex the cheapest parent among its neighbours and rewires the
   neighbours through it, where an exact connection (ZpmConnector) makes the
   edge. Neighbours are those within the RRT* radius, capped by
   connect_radius, whose decay the ball dimension of the ZPM's sub-Riemannian
   geometry (its Hausdorff dimension) sets; they are tried in the order of
   the sub-Riemannian distance estimate (ZpmDistanceEstimate) and skipped
   where even the chord, a lower bound on any curve, cannot pay. Until the
   first join the trees grow as ZPM-RRT's, which find one sooner. Every join
   of the trees is kept; whenever the cheapest path through one falls, it is
   smoothed (smoothing_passes) and published if shorter than the last, then
   optimised as a whole (optimize_zpm_path, optimization_iterations) and
   published again if that shortened it, until the termination condition or
   the objective's cost threshold; with each
   vertex added after the first join, one shortcut between two states of the
   published path drawn at random (shortcut_zpm_path) is tried, and the path
   republished if it is kept, as OMPL's AnytimePathShortening interleaves
   shortcutting with planning. It minimises OMPL's path length (the arc of
   the dense path).

   @par External documentation
   S. Karaman, E. Frazzoli, Sampling-based optimal motion planning for
   non-holonomic dynamical systems, ICRA 2013.
*/
class ZPMRRTstar : public ZPMRRT {
 public:
  ZPMRRTstar(const ompl::base::SpaceInformationPtr& si, std::shared_ptr<const PerturbationMap> model);

  ompl::base::PlannerStatus solve(const ompl::base::PlannerTerminationCondition& ptc) override;
  void clear() override;

  /** Scales the RRT* radius above its asymptotic lower bound (as OMPL's RRTstar's rewire_factor). */
  void setRewireFactor(double factor) { rewire_factor_ = checked(kRewireFactorRange, "rewire_factor", factor); }
  double getRewireFactor() const { return rewire_factor_; }
  /** Exact connections a new vertex tries for a cheaper parent, and again to rewire its neighbours. */
  void setRewireAttempts(int attempts) {
    rewire_attempts_ = static_cast<int>(checked(kRewireAttemptsRange, "rewire_attempts", attempts));
  }
  int getRewireAttempts() const { return rewire_attempts_; }
  /** SQP iterations that optimise each cheaper path as a whole before it is published (0: none). */
  void setOptimizationIterations(int iterations) {
    optimization_iterations_ =
        static_cast<int>(checked(kOptimizationIterationsRange, "optimization_iterations", iterations));
  }
  int getOptimizationIterations() const { return optimization_iterations_; }

  /** Arc (rad) of the best path published so far; infinite before the first. */
  double getBestCost() const { return published_cost_; }
  /** (seconds since solve began, best cost) at every improvement of the last solve. */
  const std::vector<std::pair<double, double>>& getCostHistory() const { return cost_history_; }
  /** Vertices given a cheaper parent (when added, or by rewiring) since clear(). */
  std::size_t getRewireCount() const { return rewires_; }
  /** Hausdorff dimension the RRT* radius decays with (set by solve). */
  double getBallDimension() const { return ball_dimension_; }

  /** What each declared parameter means, by name. */
  static const std::map<std::string, std::string>& parameterDescriptions();

  static constexpr ParameterRange kRewireFactorRange{0.1, 0.1, 10.0};
  static constexpr ParameterRange kRewireAttemptsRange{0, 1, 20};
  static constexpr ParameterRange kOptimizationIterationsRange{0, 10, 10000};

 protected:
  bool vertexAdded(Motion* vertex, bool in_main_tree, const ompl::base::PlannerTerminationCondition& ptc) override;
  /// Also forgets the joins and the best path: they end on the old goal states.
  void goalStatesChanged() override;
  bool worthJoining(const Motion* main, const Motion* goal_side, double estimate) const override;
  void joined(Motion* main, Motion* goal_side, ZpmConnection&& connection) override;

 private:
  /// A join of the main tree to a goal-state tree; its cost follows its vertices' as they are rewired.
  struct Join {
    Motion* main;
    Motion* goal_side;
    RowMatrix path;
    double arc_length;
    double cost() const { return main->cost + arc_length + goal_side->cost; }
  };

  /// No join, no best path.
  void forgetJoins();
  /// The vertices of vertex's tree within the RRT* radius whose chords stay within connect_gap.
  std::vector<Motion*> neighbourhood(Motion* vertex, bool in_main_tree);
  /// Tries the neighbours cheapest first by cost plus estimate; keeps the first cheaper parent connected.
  void chooseParent(Motion* vertex, const std::vector<Motion*>& near, const ompl::base::PlannerTerminationCondition& ptc);
  /// Reparents the neighbours that an exact connection from vertex makes cheaper.
  void rewire(Motion* vertex, const std::vector<Motion*>& near, const ompl::base::PlannerTerminationCondition& ptc);
  /// child's edge becomes connection's curve from parent, its subtree's costs shift by the change.
  void reparent(Motion* child, Motion* parent, const RowMatrix& connection, double cost);
  /// Publishes the cheapest join's path, smoothed, if it beats the best so far; then optimised
  /// (optimize_zpm_path), again if that shortened it.
  void publishIfBetter();
  /// Tries one shortcut between two states of the published path (shortcut_zpm_path), published if kept.
  void shortenPublished();
  /// Publishes published_path_ and records its cost.
  void publish();
  /// The RRT* radius for a tree of `vertices`, capped by connect_radius.
  double radius(std::size_t vertices) const;

  double rewire_factor_{1.1};
  int rewire_attempts_{2};
  int optimization_iterations_{40};
  std::vector<Join> joins_;
  std::size_t rewires_{0};
  double best_cost_;       ///< of the cheapest join, through the trees
  double published_cost_;  ///< of the path published, smoothed
  ZpmPath published_path_;
  std::function<bool()> stop_;  ///< the termination condition of the solve under way
  double ball_dimension_{0.0};
  double radius_constant_{0.0};
  ompl::base::OptimizationObjectivePtr opt_;
  std::chrono::steady_clock::time_point started_;
  std::vector<std::pair<double, double>> cost_history_;
};

}  // namespace zpm
