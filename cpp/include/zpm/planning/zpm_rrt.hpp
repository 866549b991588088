/// @file
/// ZPM-RRT: an RRT whose every edge lies on the zero-perturbation manifold
/// (the paper's Algorithms 1 and 2).
#pragma once

#include <ompl/base/Planner.h>
#include <ompl/base/goals/GoalStates.h>
#include <ompl/datastructures/NearestNeighbors.h>
#include <ompl/util/RandomNumbers.h>

#include <Eigen/Core>
#include <functional>
#include <map>
#include <memory>
#include <queue>
#include <string>
#include <vector>

#include "zpm/manifold/brackets.hpp"
#include "zpm/manifold/perturbation_map.hpp"
#include "zpm/manifold/task_landing.hpp"
#include "zpm/manifold/task_map.hpp"
#include "zpm/manifold/zpm_connector.hpp"
#include "zpm/manifold/zpm_steering.hpp"
#include "zpm/math/types.hpp"
#include "zpm/planning/parameters.hpp"
#include "zpm/planning/zpm_smoothing.hpp"

namespace zpm {

/**
   @anchor gZPMRRT
   @par Short description
   ZPM-RRT grows a tree from OMPL's start state (the shape where precision
   matters) towards the states of an ompl::base::GoalStates (the shapes the
   robot may come from), every edge on the zero-perturbation manifold, the
   null space of the robot's PerturbationMap, so the base does not move along
   the plan. In exact mode (the default) trees grow from the goal states too
   and are joined by exact ZPM connections (ZpmConnector); in hop mode a
   vertex within alpha of a goal state hops to it off the ZPM, as in the
   paper. ZPM smoothing then shortens the path. The algorithm, its departures
   from the paper's pseudo-code and its parameters: docs/guide/planning.md.

   @par External documentation
   B. A. Bittner, J. Reid, K. C. Wolfe, Floating-base manipulation on
   zero-perturbation manifolds.
*/
/// Methods follow OMPL's naming (camelCase), as in every OMPL planner; data
/// members and the rest of zpm's C++ are snake_case.
class ZPMRRT : public ompl::base::Planner {
 public:
  ZPMRRT(const ompl::base::SpaceInformationPtr& si, std::shared_ptr<const PerturbationMap> model);
  ~ZPMRRT() override;

  ompl::base::PlannerStatus solve(const ompl::base::PlannerTerminationCondition& ptc) override;
  void clear() override;
  void setup() override;
  void getPlannerData(ompl::base::PlannerData& data) const override;

  // Every setter checks its value against the range it declares (the
  // k...Range constants) and throws ompl::Exception naming the parameter
  // otherwise, as every misuse of the planner does; the defaults are the
  // initial values of the members.

  /** Steering step length (rad). */
  void setStepSize(double dt) { steering_settings_.dt = checked(kStepSizeRange, "dt", dt); }
  double getStepSize() const { return steering_settings_.dt; }
  /** Arc length between tree vertices (rad). */
  void setVertexSpacing(double spacing) { vertex_spacing_ = checked(kVertexSpacingRange, "vertex_spacing", spacing); }
  double getVertexSpacing() const { return vertex_spacing_; }
  /** Probability of sampling one of the goal states (as OMPL's RRT's goal_bias). */
  void setGoalBias(double bias) { goal_bias_ = checked(kGoalBiasRange, "goal_bias", bias); }
  double getGoalBias() const { return goal_bias_; }
  /** How the tree joins a goal state: "exact" (an exact ZPM connection) or "hop" (a straight hop). */
  void setConnection(const std::string& connection);
  const std::string& getConnection() const { return connection_; }
  /** Distance (rad) from a vertex to a goal state at which an exact connection is tried; 0 (the default):
      derived from the scene in setup (kOpenJoins where its valid shapes are convex, else kClutteredJoins). */
  void setConnectRadius(double radius);
  double getConnectRadius() const { return connect_radius_; }
  /** Largest first-order base motion |S((a + b) / 2) (b - a)| of the chord
      (model length scale and rad) between two vertices that try an exact connection; 0 (the default): derived
      from the scene in setup, as connect_radius. */
  void setConnectGap(double gap);
  double getConnectGap() const { return connect_gap_; }
  /** Distance (rad) within which a stalled goal-state tree bridges towards its target (exact mode; 0: never). */
  void setBridgeRadius(double radius) { bridge_radius_ = checked(kBridgeRadiusRange, "bridge_radius", radius); }
  double getBridgeRadius() const { return bridge_radius_; }
  /** Distance (rad) from a vertex to a goal state at which the search hops over ("hop" mode). */
  void setAlpha(double alpha) { alpha_ = checked(kAlphaRange, "alpha", alpha); }
  double getAlpha() const { return alpha_; }
  /** Cap on one extension's arc length (rad). */
  void setMaxExtension(double arc) { steering_settings_.max_arc = checked(kMaxArcRange, "max_extension", arc); }
  double getMaxExtension() const { return steering_settings_.max_arc; }
  /** Passes of ZPM smoothing on a solution (0 disables it). */
  void setSmoothingPasses(int passes) {
    smoothing_passes_ = static_cast<int>(checked(kSmoothingPassesRange, "smoothing_passes", passes));
  }
  int getSmoothingPasses() const { return smoothing_passes_; }

  /** A task whose goal region the search may end on instead of OMPL's start
      state (exact mode): each vertex of the goal-state trees tries to land on
      it by horizontal steering (TaskLanding), and a landing solves the problem,
      the path ending where it landed. OMPL's start state, a shape on the region,
      stays the main tree's root, which joins by exact connections as before:
      the way in where J N cannot reach the region. Null (the default): no task.
      Throws ompl::Exception for a task of another joint count. */
  void setTask(std::shared_ptr<const TaskMap> task);
  const std::shared_ptr<const TaskMap>& getTask() const { return task_; }
  /** Landings tried and landings that reached the region, in the last solve. */
  std::size_t getLandingAttempts() const { return landing_attempts_; }

  /** What each declared parameter means, by name (for tools that list them). */
  static const std::map<std::string, std::string>& parameterDescriptions();

  /** Seeds the planner's own random choices (sampling and smoothing). */
  void setLocalSeed(std::uint_fast32_t seed) { rng_.setLocalSeed(seed); }

  /** Number of states at the beginning of the last solution path (from OMPL's
      start state) that lie on the ZPM: all of them in exact mode, all but the
      hop's end in hop mode. */
  std::size_t getZpmStateCount() const { return zpm_state_count_; }
  /** Arc length (rad) that smoothing removed from the last solution path. */
  double getSmoothingReduction() const { return smoothing_reduction_; }

  static constexpr ParameterRange kVertexSpacingRange{0.01, 0.01, 2.0};
  static constexpr ParameterRange kGoalBiasRange{0.0, 0.05, 1.0};
  static constexpr ParameterRange kConnectRadiusRange{0.0, 0.01, 3.0};
  static constexpr ParameterRange kConnectGapRange{0.0, 0.01, 10.0};

  /// connect_radius and connect_gap as setup derives them from the scene.
  struct JoinReach {
    double radius;
    double gap;
  };
  /// Amid obstacles, where most joins end colliding (docs/performance/tuning.md).
  static constexpr JoinReach kClutteredJoins{0.5, 0.12};
  /// Where the valid shapes are convex (a joint box alone), so no join collides: wider joins pay.
  static constexpr JoinReach kOpenJoins{1.0, 0.2};
  static constexpr ParameterRange kBridgeRadiusRange{0.0, 0.05, 3.0};
  static constexpr ParameterRange kAlphaRange{0.01, 0.01, 3.0};
  static constexpr ParameterRange kSmoothingPassesRange{0, 1, 10};

 protected:
  class Motion {
   public:
    explicit Motion(const ompl::base::SpaceInformationPtr& si) : state(si->allocState()) {}
    ompl::base::State* state;
    Motion* parent{nullptr};
    /// Steering states strictly between the parent and this vertex, in order.
    std::vector<Eigen::VectorXd> arc;
    /// exhausted[i]: steering from here towards goal state i was tried, or this
    /// vertex lies on such a steering curve. Steering is deterministic, so
    /// trying again would retrace the same curve.
    std::vector<bool> exhausted;
    /// In a goal-state tree (exact mode): the index of the goal state at its root; -1 in the main tree.
    int root_goal{-1};
    /// Arc (rad) from the tree's root down to this vertex, and the vertices whose parent it is.
    double cost{0.0};
    std::vector<Motion*> children;
  };
  using Tree = ompl::NearestNeighbors<Motion*>;

  /// solve()'s steps, each returning UNKNOWN when planning can go on, else why
  /// not. startSearch: the goal states, addRoots and prepareSearch.
  ompl::base::PlannerStatus startSearch(const ompl::base::GoalStates*& goal, std::vector<Motion*>& new_roots);
  /// The main tree's new roots and (exact mode) the goal-state trees.
  ompl::base::PlannerStatus addRoots(const ompl::base::GoalStates& goal, std::vector<Motion*>& new_roots);
  /// The goal states differ from the last solve's (goals_ holds the new ones):
  /// the goal-state trees and the main tree's exhausted marks, which refer to
  /// the old ones by index, start again; the main tree is kept.
  virtual void goalStatesChanged();
  /// Whether state is an isolated point of the ZPM in exact mode (then skipped, and logged as a `role` state).
  bool isolatedInExactMode(const ompl::base::State* state, const char* role) const;
  /// The sampler, steering and connector for this solve, and the join state reset.
  void prepareSearch();
  /// Grows the trees until a vertex reaches a goal state (true) or ptc fires.
  bool growUntilJoined(const ompl::base::GoalStates& goal, const std::vector<Motion*>& new_roots,
                       const ompl::base::PlannerTerminationCondition& ptc);
  /// Whether a new main-tree vertex reaches a goal state: by a join (exact) or a hop.
  bool reachesGoal(Motion* vertex, const ompl::base::PlannerTerminationCondition& ptc);
  /// Called for every vertex the trees gain (of the main tree if in_main_tree);
  /// true stops the search. Here: whether the vertex reaches a goal state or
  /// joins the main tree.
  virtual bool vertexAdded(Motion* vertex, bool in_main_tree, const ompl::base::PlannerTerminationCondition& ptc);
  /// Whether joinTrees should try to join main to goal_side, whose joining the
  /// estimate puts at `estimate` rad. Here: always.
  virtual bool worthJoining(const Motion* main, const Motion* goal_side, double estimate) const;
  /// Records the connection joinTrees found from main to goal_side.
  virtual void joined(Motion* main, Motion* goal_side, ZpmConnection&& connection);
  /// Exact mode, after each main-tree extension: the goal-state trees grow
  /// towards target_state and, while joins are rare, a stalled one bridges.
  bool growGoalTreesTowards(const ompl::base::State* target_state, std::size_t extensions,
                            const ompl::base::PlannerTerminationCondition& ptc);
  /// The solution from OMPL's start state to goals_[goal_reached_] (set here in exact mode).
  /** Lands from a goal-state tree's vertex on the task's region; true if it
      reached it, the landing then kept for solutionPath unless a shorter one is. */
  bool landsOnTask(Motion* goal_side, const ompl::base::PlannerTerminationCondition& ptc);
  ZpmPath solutionPath();
  /** Continues path from the goal-state tree's vertex `from` up to its root, and sets goal_reached_ to it. */
  void appendUpGoalTree(ZpmPath& path, const Motion* from);
  /// Adds the dense path, and the hop to goal_shape if it does not end there, to the problem definition.
  void publishPath(const ZpmPath& path, const Eigen::VectorXd& goal_shape);

  void freeMemory();
  static void freeTree(Tree& tree, const ompl::base::SpaceInformationPtr& si);
  double distanceFunction(const Motion* a, const Motion* b) const { return si_->distance(a->state, b->state); }
  Motion* addVertex(Tree& tree, Motion* parent, std::vector<Eigen::VectorXd>& arc, const Eigen::VectorXd& shape);
  /// ExtendAlongZPM from `from` towards target, adding vertices to tree every
  /// vertex_spacing of arc and at the extension's end (marked exhausted for
  /// goal state `towards` if >= 0); on_vertex is called for each and stops the
  /// extension by returning true. Returns the last vertex added, or nullptr,
  /// and sets *stop (if given) to why steering stopped.
  Motion* extendTree(Tree& tree, Motion* from, const Eigen::VectorXd& target, int towards,
                     const std::function<bool(Motion*)>& on_vertex, const ompl::base::PlannerTerminationCondition& ptc,
                     SteeringStop* stop = nullptr);
  /// Exact mode: the vertex a goal-state tree gains by an exact connection
  /// from `from` towards target (see bridge_radius), or nullptr if the
  /// connection fails, its end is invalid, or its chord is too short to try.
  Motion* bridgeTowards(Motion* from, const Eigen::VectorXd& target, const ompl::base::PlannerTerminationCondition& ptc);
  /// Exact mode: of the vertices of tree nearest target by chord, the one
  /// the sub-Riemannian estimate prices cheapest to reach it; null if tree is empty.
  Motion* cheapestToReach(Tree& tree, Motion* target);
  /// Exact mode: tries exact connections from motion (of the main tree if
  /// in_main_tree, else of a goal-state tree) to the nearest vertices of the
  /// other trees; on success hands the pair and the connection to joined().
  bool joinTrees(Motion* motion, bool in_main_tree, const ompl::base::PlannerTerminationCondition& ptc);
  /// The main-tree vertex nearest to goal state `goal` not yet exhausted for it; null if none is.
  Motion* nearestFresh(std::size_t goal);
  /// Queues a main-tree vertex in fresh_, by its distance to every goal state.
  void queueFresh(Motion* motion);
  /// Hop mode: the goal state within alpha of shape whose valid hop moves the base least, or -1.
  int hopWithLeastDisplacement(const Eigen::VectorXd& shape) const;
  bool motionValid(const Eigen::VectorXd& from, const Eigen::VectorXd& to) const;
  /// Replaces a connect_radius or connect_gap of 0 by the scene's value (kOpenJoins or kClutteredJoins).
  void deriveJoinReach();
  /// value if range allows it; else throws ompl::Exception naming the parameter.
  double checked(const ParameterRange& range, const std::string& name, double value) const;

  std::shared_ptr<const PerturbationMap> model_;
  const MotionCheck motion_valid_;  ///< motionValid, for steering, connections and smoothing
  SteeringSettings steering_settings_;
  std::unique_ptr<ZpmSteering> steering_;
  std::unique_ptr<ZpmConnector> connector_;
  std::string connection_{"exact"};
  double connect_radius_{0.0};  ///< 0 until setup derives it (setConnectRadius)
  double connect_gap_{0.0};     ///< 0 until setup derives it (setConnectGap)
  double bridge_radius_{1.0};
  std::size_t join_attempts_{0};  ///< exact connections joinTrees tried in this solve
  /// Exact mode: the chord's first-order base motion |S((a + b) / 2) (b - a)|, compared with connect_gap.
  double chordGap(const Eigen::Ref<const Eigen::VectorXd>& a, const Eigen::Ref<const Eigen::VectorXd>& b);
  /// Exact mode: rows of P at a chord's midpoint, for chordGap.
  std::unique_ptr<PerturbationMap::Scratch> map_scratch_;
  Eigen::MatrixXd chord_rows_;
  Eigen::VectorXd chord_mid_;
  /// Exact mode: ranks the pairs joinTrees tries, by the sub-Riemannian estimate from the new vertex's brackets.
  std::unique_ptr<ZpmDistanceEstimate> distance_estimate_;
  /// cheapestToReach's scratch: the goal-state trees' vertices it prices, and one's gap to the target.
  std::vector<Motion*> candidates_;
  Eigen::VectorXd candidate_gap_;
  /// Exact mode: the connection found, from joined_main_ (main tree) to joined_goal_ (a goal-state tree).
  RowMatrix connection_path_;
  Motion* joined_main_{nullptr};
  Motion* joined_goal_{nullptr};
  Motion* hop_vertex_{nullptr};  ///< hop mode: the vertex that hops to goals_[goal_reached_]
  /// Exact mode with a task: its landing, and the goal-state tree's vertex the last landing that reached the
  /// region left from (landing_arc_: the states from there, the landed shape last).
  std::shared_ptr<const TaskMap> task_;
  std::unique_ptr<TaskLanding> landing_;
  Motion* landed_from_{nullptr};
  std::vector<Eigen::VectorXd> landing_arc_;
  double landing_arc_length_{0.0};
  std::size_t landing_attempts_{0};
  std::vector<Eigen::VectorXd> goals_;  ///< the goal states of this solve
  struct Queued {
    double distance;
    Motion* motion;
    bool operator<(const Queued& other) const { return distance > other.distance; }  // nearest on top
  };
  /// fresh_[i]: the main tree's vertices by distance to goal state i, each
  /// dropped once it surfaces exhausted, so that skipping the exhausted ones
  /// costs nothing per query however many there are (tuning notes).
  std::vector<std::priority_queue<Queued>> fresh_;
  int goal_reached_{-1};         ///< the goal state the solution reaches
  double smoothing_reduction_{0.0};
  double vertex_spacing_{0.5};
  double goal_bias_{0.5};
  double alpha_{0.5};
  int smoothing_passes_{3};

  ompl::base::StateSamplerPtr sampler_;
  std::shared_ptr<Tree> nn_;        ///< the main tree, rooted at OMPL's start state
  std::shared_ptr<Tree> goal_trees_;  ///< exact mode: the trees rooted at the goal states
  ompl::RNG rng_;
  Motion* last_goal_motion_{nullptr};
  std::size_t zpm_state_count_{0};
  mutable ompl::base::State* scratch_from_{nullptr};
  mutable ompl::base::State* scratch_to_{nullptr};
};

}  // namespace zpm
