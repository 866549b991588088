#include "zpm/planning/zpm_rrt.hpp"

#include <ompl/base/goals/GoalStates.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/tools/config/SelfConfig.h>

#include <algorithm>
#include <limits>
#include <numeric>
#include <stdexcept>

#include "zpm/manifold/zpm_singularity.hpp"
#include "zpm/planning/kd_tree.hpp"
#include "zpm/planning/ompl_space.hpp"
#include "zpm/planning/zpm_smoothing.hpp"

namespace zpm {

namespace ob = ompl::base;

ZPMRRT::ZPMRRT(const ob::SpaceInformationPtr& si, std::shared_ptr<const PerturbationMap> model)
    : ob::Planner(si, "ZPMRRT"),
      model_(std::move(model)),
      motion_valid_([this](const Eigen::VectorXd& a, const Eigen::VectorXd& b) { return motionValid(a, b); }) {
  if (!model_) throw ompl::Exception(getName(), "model must not be null");
  specs_.approximateSolutions = false;
  specs_.directed = true;
  specs_.multithreaded = false;
  // Every default was chosen by measurement (docs/performance/tuning.md).
  declareParam<double>("dt", this, &ZPMRRT::setStepSize, &ZPMRRT::getStepSize, kStepSizeRange.suggestion());
  declareParam<double>("vertex_spacing", this, &ZPMRRT::setVertexSpacing, &ZPMRRT::getVertexSpacing,
                       kVertexSpacingRange.suggestion());
  declareParam<double>("goal_bias", this, &ZPMRRT::setGoalBias, &ZPMRRT::getGoalBias, kGoalBiasRange.suggestion());
  declareParam<std::string>("connection", this, &ZPMRRT::setConnection, &ZPMRRT::getConnection, "exact,hop");
  declareParam<double>("connect_radius", this, &ZPMRRT::setConnectRadius, &ZPMRRT::getConnectRadius,
                       kConnectRadiusRange.suggestion());
  declareParam<double>("connect_gap", this, &ZPMRRT::setConnectGap, &ZPMRRT::getConnectGap,
                       kConnectGapRange.suggestion());
  declareParam<double>("bridge_radius", this, &ZPMRRT::setBridgeRadius, &ZPMRRT::getBridgeRadius,
                       kBridgeRadiusRange.suggestion());
  declareParam<double>("alpha", this, &ZPMRRT::setAlpha, &ZPMRRT::getAlpha, kAlphaRange.suggestion());
  declareParam<double>("max_extension", this, &ZPMRRT::setMaxExtension, &ZPMRRT::getMaxExtension,
                       kMaxArcRange.suggestion());
  declareParam<int>("smoothing_passes", this, &ZPMRRT::setSmoothingPasses, &ZPMRRT::getSmoothingPasses,
                    kSmoothingPassesRange.suggestion());
}

const std::map<std::string, std::string>& ZPMRRT::parameterDescriptions() {
  static const std::map<std::string, std::string> descriptions{
      {"alpha", "hop mode: distance (rad) to a start shape at which the search hops over"},
      {"bridge_radius", "exact mode: distance (rad) within which a stalled goal-state tree bridges towards its "
                        "target by an exact connection (0: never)"},
      {"connect_gap", "exact mode: largest first-order base motion, the norm of S((a + b) / 2) (b - a), of "
                      "the chord between two vertices that try an exact connection (0: derived from the scene, "
                      "wider where its valid shapes are convex)"},
      {"connect_radius", "exact mode: distance (rad) at which vertices of the two sides try an exact connection "
                         "(0: derived from the scene, wider where its valid shapes are convex)"},
      {"connection", "\"exact\" (every edge on the ZPM) or \"hop\" (the paper's straight hop to a start shape)"},
      {"dt", "steering step (rad), also the resolution of the returned path off the ZPM"},
      {"goal_bias", "probability of sampling one of the planner's goal states (a start shape)"},
      {"max_extension", "cap on one extension's arc (rad)"},
      {"smoothing_passes", "passes of ZPM smoothing (shortcuts by exact connections)"},
      {"vertex_spacing", "arc (rad) between the vertices added along a steered curve"},
  };
  return descriptions;
}

void ZPMRRT::setConnection(const std::string& connection) {
  if (connection != "exact" && connection != "hop")
    throw ompl::Exception(getName(), "connection must be one of {exact,hop}, got '" + connection + "'");
  connection_ = connection;
}

double ZPMRRT::checked(const ParameterRange& range, const std::string& name, double value) const {
  try {
    return range.check(name, value);
  } catch (const std::invalid_argument& error) {
    throw ompl::Exception(getName(), error.what());
  }
}

ZPMRRT::~ZPMRRT() {
  freeMemory();
  if (scratch_from_) si_->freeState(scratch_from_);
  if (scratch_to_) si_->freeState(scratch_to_);
}

void ZPMRRT::setup() {
  Planner::setup();
  if (static_cast<int>(si_->getStateDimension()) != model_->n_joints())
    throw ompl::Exception(getName(), "the state space dimension differs from the model's joint count");
  // In joint angles (a real vector space) a k-d tree finds the same nearest vertices as OMPL's default GNAT,
  // whose queries took half of a long plan's time (tuning notes).
  const bool euclidean = dynamic_cast<const ob::RealVectorStateSpace*>(si_->getStateSpace().get()) != nullptr;
  for (std::shared_ptr<Tree>* tree : {&nn_, &goal_trees_}) {
    if (!*tree && euclidean)
      *tree = std::make_shared<NearestNeighborsKdTree<Motion*>>(
          model_->n_joints(), [n = model_->n_joints()](Motion* const& m) -> const double* {
            return as_vector(m->state, n).data();
          });
    if (!*tree) tree->reset(ompl::tools::SelfConfig::getDefaultNearestNeighbors<Motion*>(this));
    (*tree)->setDistanceFunction([this](const Motion* a, const Motion* b) { return distanceFunction(a, b); });
  }
  if (!scratch_from_) scratch_from_ = si_->allocState();
  if (!scratch_to_) scratch_to_ = si_->allocState();
  deriveJoinReach();
}

void ZPMRRT::deriveJoinReach() {
  const auto* checker = dynamic_cast<const WorldValidityChecker*>(si_->getStateValidityChecker().get());
  const JoinReach& reach = checker && checker->world().is_convex() ? kOpenJoins : kClutteredJoins;
  if (connect_radius_ == 0.0) connect_radius_ = reach.radius;
  if (connect_gap_ == 0.0) connect_gap_ = reach.gap;
}

// A 0 set after setup is derived at once: setup does not run again, and a reach of 0 would join nothing.
void ZPMRRT::setConnectRadius(double radius) {
  connect_radius_ = checked(kConnectRadiusRange, "connect_radius", radius);
  if (isSetup()) deriveJoinReach();
}

void ZPMRRT::setConnectGap(double gap) {
  connect_gap_ = checked(kConnectGapRange, "connect_gap", gap);
  if (isSetup()) deriveJoinReach();
}

void ZPMRRT::setTask(std::shared_ptr<const TaskMap> task) {
  if (task && task->n_joints() != model_->n_joints())
    throw ompl::Exception(getName(), "the task has " + std::to_string(task->n_joints()) + " joints, the model " +
                                         std::to_string(model_->n_joints()));
  task_ = std::move(task);
  landing_.reset();
}

void ZPMRRT::clear() {
  Planner::clear();
  sampler_.reset();
  freeMemory();
  if (nn_) nn_->clear();
  if (goal_trees_) goal_trees_->clear();
  last_goal_motion_ = nullptr;
  joined_main_ = joined_goal_ = nullptr;
  fresh_.clear();
  zpm_state_count_ = 0;
  smoothing_reduction_ = 0.0;
  connection_path_.resize(0, 0);
}

void ZPMRRT::freeTree(Tree& tree, const ob::SpaceInformationPtr& si) {
  std::vector<Motion*> motions;
  tree.list(motions);
  for (Motion* motion : motions) {
    si->freeState(motion->state);
    delete motion;
  }
}

void ZPMRRT::freeMemory() {
  if (nn_) freeTree(*nn_, si_);
  if (goal_trees_) freeTree(*goal_trees_, si_);
}

bool ZPMRRT::motionValid(const Eigen::VectorXd& from, const Eigen::VectorXd& to) const {
  const int n = model_->n_joints();
  as_vector(scratch_from_, n) = from;
  as_vector(scratch_to_, n) = to;
  return si_->checkMotion(scratch_from_, scratch_to_);
}

ZPMRRT::Motion* ZPMRRT::nearestFresh(std::size_t goal) {
  auto& queue = fresh_[goal];
  for (; !queue.empty(); queue.pop())
    if (!queue.top().motion->exhausted[goal]) return queue.top().motion;
  return nullptr;
}

void ZPMRRT::queueFresh(Motion* motion) {
  const auto shape = as_vector(motion->state, model_->n_joints());
  for (std::size_t i = 0; i < fresh_.size(); ++i) fresh_[i].push({(shape - goals_[i]).norm(), motion});
}

ZPMRRT::Motion* ZPMRRT::addVertex(Tree& tree, Motion* parent, std::vector<Eigen::VectorXd>& arc,
                                  const Eigen::VectorXd& shape) {
  auto* motion = new Motion(si_);
  motion->exhausted.assign(parent->exhausted.size(), false);
  motion->root_goal = parent->root_goal;
  as_vector(motion->state, model_->n_joints()) = shape;
  motion->parent = parent;
  motion->cost = parent->cost + polyline_length(as_vector(parent->state, model_->n_joints()), arc, shape);
  parent->children.push_back(motion);
  motion->arc = std::move(arc);
  arc.clear();
  tree.add(motion);
  if (motion->root_goal < 0) queueFresh(motion);
  return motion;
}

ZPMRRT::Motion* ZPMRRT::extendTree(Tree& tree, Motion* from, const Eigen::VectorXd& target, int towards,
                                   const std::function<bool(Motion*)>& on_vertex,
                                   const ob::PlannerTerminationCondition& ptc, SteeringStop* stop) {
  const int n = model_->n_joints();
  Eigen::VectorXd current = as_vector(from->state, n), last = current;
  std::vector<Eigen::VectorXd> arc;
  Motion* parent = from;
  Motion* added = nullptr;
  bool done = false;
  double spacing = 0.0;
  const auto add = [&](const Eigen::VectorXd& shape) {
    parent = added = addVertex(tree, parent, arc, shape);
    if (towards >= 0) parent->exhausted[towards] = true;
    spacing = 0.0;
    done = on_vertex(added);
  };
  const auto on_step = [&](const Eigen::VectorXd& shape) {
    spacing += (shape - last).norm();
    last = shape;
    if (spacing < vertex_spacing_)
      arc.push_back(shape);
    else
      add(shape);
    return !done && !ptc;
  };
  const SteeringStop stopped = steering_->extend(current, target, 1e-9, motion_valid_, on_step).stop;
  if (stop) *stop = stopped;
  if (!done && !arc.empty()) {  // the extension's end becomes a vertex too
    const Eigen::VectorXd end = arc.back();
    arc.pop_back();
    add(end);
  }
  return added;
}

namespace {
// Goal states within radius of shape, nearest first.
std::vector<std::pair<double, int>> goals_within(const Eigen::VectorXd& shape, const std::vector<Eigen::VectorXd>& goals,
                                                 double radius) {
  std::vector<std::pair<double, int>> near;
  for (std::size_t i = 0; i < goals.size(); ++i) {
    const double d = (goals[i] - shape).norm();
    if (d < radius) near.emplace_back(d, static_cast<int>(i));
  }
  std::sort(near.begin(), near.end());
  return near;
}

// Exact connections a new vertex tries: each costs one shooting solve (tens
// of milliseconds), and the nearest candidates are the likeliest to connect.
constexpr std::size_t kConnectionsPerVertex = 2;

// Bridges are for trees that do not meet; amid obstacles, where trees meet,
// they mostly collide, so they wait until joins are this rare.
constexpr std::size_t kBridgeExtensionsPerJoin = 200;

// A goal-state tree grows from whichever of the vertices this many nearest
// by chord the estimate prices cheapest: the chord's nearest often lies
// across the ZPM from the target, where steering stalls (tuning notes).
constexpr std::size_t kExtensionCandidates = 32;

// A bridge's chord lies mostly across the ZPM, and one shorter than this
// (rad) does not start the planner's connector solve (tuning notes).
constexpr double kShortestBridge = 0.1;
}  // namespace

bool ZPMRRT::joinTrees(Motion* motion, bool in_main_tree, const ob::PlannerTerminationCondition& ptc) {
  const int n = model_->n_joints();
  Tree& other = in_main_tree ? *goal_trees_ : *nn_;
  std::vector<Motion*> near;
  other.nearestR(motion, connect_radius_, near);
  // Pairs whose chord leaves the ZPM by more than connect_gap are not tried:
  // the loops that cancel a wide gap are wide, and wide loops collide. The
  // rest are tried cheapest first by the estimate of what joining costs;
  // those the first brackets cannot join (infinite) last, for higher ones may.
  const auto here = as_vector(motion->state, n);
  near.erase(std::remove_if(near.begin(), near.end(),
                            [&](const Motion* m) { return chordGap(here, as_vector(m->state, n)) > connect_gap_; }),
             near.end());
  if (near.empty()) return false;
  distance_estimate_->at(here);
  std::vector<std::pair<double, Motion*>> ranked;
  ranked.reserve(near.size());
  for (Motion* m : near) {
    const double estimate = distance_estimate_->of(as_vector(m->state, n) - here).total();
    if (in_main_tree ? worthJoining(motion, m, estimate) : worthJoining(m, motion, estimate))
      ranked.emplace_back(estimate, m);
  }
  std::sort(ranked.begin(), ranked.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  for (std::size_t k = 0; k < std::min(ranked.size(), kConnectionsPerVertex) && !ptc; ++k) {
    Motion* main = in_main_tree ? motion : ranked[k].second;
    Motion* goal_side = in_main_tree ? ranked[k].second : motion;
    ++join_attempts_;
    ZpmConnection connection =
        connector_->connect(as_vector(main->state, n), as_vector(goal_side->state, n), motion_valid_,
                            [&ptc] { return ptc.eval(); });
    if (connection.connected()) {
      joined(main, goal_side, std::move(connection));
      return true;
    }
  }
  return false;
}

bool ZPMRRT::worthJoining(const Motion*, const Motion*, double) const { return true; }

void ZPMRRT::joined(Motion* main, Motion* goal_side, ZpmConnection&& connection) {
  connection_path_ = std::move(connection.path);
  joined_main_ = main;
  joined_goal_ = goal_side;
}

bool ZPMRRT::vertexAdded(Motion* vertex, bool in_main_tree, const ob::PlannerTerminationCondition& ptc) {
  if (in_main_tree) return reachesGoal(vertex, ptc);
  return landsOnTask(vertex, ptc) || joinTrees(vertex, false, ptc);
}

bool ZPMRRT::landsOnTask(Motion* goal_side, const ob::PlannerTerminationCondition& ptc) {
  if (!landing_) return false;
  ++landing_attempts_;
  Eigen::VectorXd current = as_vector(goal_side->state, model_->n_joints());
  std::vector<Eigen::VectorXd> arc;
  const SteeringResult landed = landing_->land(current, motion_valid_, [&](const Eigen::VectorXd& shape) {
    arc.push_back(shape);
    return !ptc;
  });
  if (landed.stop != SteeringStop::kReached || arc.empty()) return false;
  if (landed_from_ == nullptr || landed.arc_length < landing_arc_length_) {  // the shortest of the roots' landings
    landed_from_ = goal_side;
    landing_arc_ = std::move(arc);
    landing_arc_length_ = landed.arc_length;
  }
  return true;
}

double ZPMRRT::chordGap(const Eigen::Ref<const Eigen::VectorXd>& a, const Eigen::Ref<const Eigen::VectorXd>& b) {
  chord_mid_ = 0.5 * (a + b);
  model_->selected_rows(chord_mid_, *map_scratch_, chord_rows_);
  return (chord_rows_ * (b - a)).norm();
}

ZPMRRT::Motion* ZPMRRT::bridgeTowards(Motion* from, const Eigen::VectorXd& target,
                                      const ob::PlannerTerminationCondition& ptc) {
  const int n = model_->n_joints();
  const auto here = as_vector(from->state, n);
  const double gap = chordGap(here, target);
  // The part of the chord a join could cross: a gap of at most connect_gap.
  const double fraction = gap > connect_gap_ ? connect_gap_ / gap : 1.0;
  if (fraction * (target - here).norm() < kShortestBridge) return nullptr;
  as_vector(scratch_to_, n) = here + fraction * (target - here);
  if (!si_->isValid(scratch_to_)) return nullptr;
  ZpmConnection connection =
      connector_->connect(here, as_vector(scratch_to_, n), motion_valid_, [&ptc] { return ptc.eval(); });
  if (!connection.connected()) return nullptr;
  // The vertex is the curve's own end (within 1e-10 rad of the point aimed
  // at), so that the tree's edges stay exactly on the ZPM.
  std::vector<Eigen::VectorXd> arc = interior_states(connection.path);
  return addVertex(*goal_trees_, from, arc, connection.path.row(connection.path.rows() - 1).transpose());
}

int ZPMRRT::hopWithLeastDisplacement(const Eigen::VectorXd& shape) const {
  RowMatrix hop(2, model_->n_joints());
  int best = -1;
  double least = std::numeric_limits<double>::infinity();
  for (const auto& [distance, index] : goals_within(shape, goals_, alpha_)) {
    if (!motionValid(shape, goals_[index])) continue;
    hop.row(0) = shape.transpose();
    hop.row(1) = goals_[index].transpose();
    const double displacement = model_->base_displacement(hop);
    if (displacement < least) least = displacement, best = index;
  }
  return best;
}

ob::PlannerStatus ZPMRRT::startSearch(const ob::GoalStates*& goal, std::vector<Motion*>& new_roots) {
  checkValidity();
  goal = dynamic_cast<const ob::GoalStates*>(pdef_->getGoal().get());
  if (goal == nullptr || goal->getStateCount() == 0) {
    OMPL_ERROR("%s: the goal must be an ompl::base::GoalStates with at least one state", getName().c_str());
    return ob::PlannerStatus::INVALID_GOAL;
  }
  const int n = model_->n_joints();
  std::vector<Eigen::VectorXd> goals;
  for (std::size_t i = 0; i < goal->getStateCount(); ++i) goals.emplace_back(as_vector(goal->getState(i), n));
  const bool changed = goals != goals_;
  goals_ = std::move(goals);
  if (changed) goalStatesChanged();
  if (const ob::PlannerStatus refused = addRoots(*goal, new_roots); refused != ob::PlannerStatus::UNKNOWN)
    return refused;
  prepareSearch();
  return ob::PlannerStatus::UNKNOWN;
}

ob::PlannerStatus ZPMRRT::solve(const ob::PlannerTerminationCondition& ptc) {
  const ob::GoalStates* goal = nullptr;
  std::vector<Motion*> new_roots;
  if (const ob::PlannerStatus refused = startSearch(goal, new_roots); refused != ob::PlannerStatus::UNKNOWN)
    return refused;
  OMPL_INFORM("%s: starting planning with %u states already in datastructure", getName().c_str(), nn_->size());
  if (!growUntilJoined(*goal, new_roots, ptc)) {
    OMPL_INFORM("%s: no goal state reached; created %u states", getName().c_str(), nn_->size() + goal_trees_->size());
    return ob::PlannerStatus::TIMEOUT;
  }
  ZpmPath path = solutionPath();
  const double unsmoothed = path.arc_length();
  smooth_zpm_path(path, *connector_, motion_valid_, rng_, smoothing_passes_, [&ptc] { return ptc.eval(); });
  smoothing_reduction_ = unsmoothed - path.arc_length();
  publishPath(path, goals_[goal_reached_]);
  return ob::PlannerStatus::EXACT_SOLUTION;
}

void ZPMRRT::goalStatesChanged() {
  if (goal_trees_) {
    freeTree(*goal_trees_, si_);
    goal_trees_->clear();
  }
  std::vector<Motion*> vertices;
  if (nn_) nn_->list(vertices);
  for (Motion* vertex : vertices) vertex->exhausted.assign(goals_.size(), false);
}

bool ZPMRRT::isolatedInExactMode(const ob::State* state, const char* role) const {
  if (connection_ != "exact" ||
      !isolated_on_zpm(*model_, as_vector(state, model_->n_joints()), steering_settings_.rank_tolerance))
    return false;
  // Informational: a start set may hold such a shape among others (emplacement-1 does), on every solve.
  OMPL_INFORM("%s: skipping a %s state that is an isolated point of the ZPM: no zero-perturbation motion reaches it",
              getName().c_str(), role);
  return true;
}

ob::PlannerStatus ZPMRRT::addRoots(const ob::GoalStates& goal, std::vector<Motion*>& new_roots) {
  // No exact plan starts or ends on an isolated point of the ZPM (see
  // zpm_singularity.hpp): the trees would grow for the whole time limit
  // without a chance of joining there.
  const bool exact = connection_ == "exact";
  while (const ob::State* st = pis_.nextStart()) {
    if (isolatedInExactMode(st, "start")) continue;
    auto* motion = new Motion(si_);
    si_->copyState(motion->state, st);
    motion->exhausted.assign(goal.getStateCount(), false);
    nn_->add(motion);
    new_roots.push_back(motion);
  }
  if (nn_->size() == 0) {
    OMPL_ERROR("%s: there are no valid initial states (isolated points of the ZPM are not, in exact mode)",
               getName().c_str());
    return ob::PlannerStatus::INVALID_START;
  }
  if (exact && goal_trees_->size() == 0)
    for (std::size_t i = 0; i < goal.getStateCount(); ++i) {
      if (!si_->isValid(goal.getState(i)) || isolatedInExactMode(goal.getState(i), "goal")) continue;
      auto* root = new Motion(si_);
      si_->copyState(root->state, goal.getState(i));
      root->root_goal = static_cast<int>(i);
      goal_trees_->add(root);
    }
  if (exact && goal_trees_->size() == 0) {
    OMPL_ERROR("%s: no goal state is valid and reachable on the ZPM", getName().c_str());
    return ob::PlannerStatus::INVALID_GOAL;
  }
  return ob::PlannerStatus::UNKNOWN;
}

void ZPMRRT::prepareSearch() {
  const int n = model_->n_joints();
  if (!sampler_) sampler_ = si_->allocStateSampler();
  if (!steering_ || steering_->settings().dt != steering_settings_.dt ||
      steering_->settings().max_arc != steering_settings_.max_arc)
    steering_ = std::make_unique<ZpmSteering>(model_, steering_settings_);
  // Seeded from the planner's generator, so that a seed fixes the connections too.
  connector_ = std::make_unique<ZpmConnector>(model_, ConnectorSettings::planner_joins(),
                                              static_cast<std::uint_fast32_t>(rng_.uniformInt(0, 1 << 30)));
  connection_path_.resize(0, 0);
  joined_main_ = joined_goal_ = hop_vertex_ = landed_from_ = nullptr;
  goal_reached_ = -1;
  join_attempts_ = landing_attempts_ = 0;
  if (task_ && connection_ == "exact" && !landing_)
    landing_ = std::make_unique<TaskLanding>(model_, task_, steering_settings_);
  // From the whole main tree: it may hold vertices of earlier solves.
  fresh_.assign(goals_.size(), {});
  std::vector<Motion*> vertices;
  nn_->list(vertices);
  for (Motion* vertex : vertices) queueFresh(vertex);
  if (!map_scratch_) map_scratch_ = model_->make_scratch();
  if (!distance_estimate_) distance_estimate_ = std::make_unique<ZpmDistanceEstimate>(*model_);
  chord_rows_.resize(model_->n_selected(), n);
}

bool ZPMRRT::reachesGoal(Motion* vertex, const ob::PlannerTerminationCondition& ptc) {
  if (connection_ == "exact") return joinTrees(vertex, true, ptc);
  goal_reached_ = hopWithLeastDisplacement(as_vector(vertex->state, model_->n_joints()));
  if (goal_reached_ < 0) return false;
  hop_vertex_ = vertex;
  return true;
}

bool ZPMRRT::growUntilJoined(const ob::GoalStates& goal, const std::vector<Motion*>& new_roots,
                             const ob::PlannerTerminationCondition& ptc) {
  bool solved = false;
  if (landing_) {  // every goal state lands first: where J N reaches the region, no search is needed
    std::vector<Motion*> roots;
    goal_trees_->list(roots);
    for (Motion* root : roots)
      if (!ptc && root->parent == nullptr) solved = landsOnTask(root, ptc) || solved;
  }
  for (Motion* root : new_roots)
    if (!solved && !ptc) solved = vertexAdded(root, true, ptc);

  const int n = model_->n_joints();
  Motion sample_motion(si_);
  std::size_t extensions = 0;
  while (!solved && !ptc) {
    ++extensions;
    int towards = -1;  // the goal state sampled, if any
    if (rng_.uniform01() < goal_bias_) {
      towards = rng_.uniformInt(0, static_cast<int>(goals_.size()) - 1);
      si_->copyState(sample_motion.state, goal.getState(towards));
    } else {
      sampler_->sampleUniform(sample_motion.state);
    }
    Motion* parent = towards < 0 ? nn_->nearest(&sample_motion) : nearestFresh(towards);
    if (parent == nullptr) continue;
    if (towards >= 0) parent->exhausted[towards] = true;
    const Eigen::VectorXd sample = as_vector(sample_motion.state, n);
    Motion* newest = extendTree(
        *nn_, parent, sample, towards, [&](Motion* v) { return solved = vertexAdded(v, true, ptc); }, ptc);
    if (!solved && !ptc && connection_ == "exact" && goal_trees_->size() > 0)
      solved = growGoalTreesTowards(newest ? newest->state : sample_motion.state, extensions, ptc);
  }
  si_->freeState(sample_motion.state);
  return solved;
}

bool ZPMRRT::growGoalTreesTowards(const ob::State* target_state, std::size_t extensions,
                                  const ob::PlannerTerminationCondition& ptc) {
  // RRT-Connect's second half: the goal-state trees grow towards the main tree's newest vertex.
  Motion target_motion(si_);
  si_->copyState(target_motion.state, target_state);
  Motion* from = cheapestToReach(*goal_trees_, &target_motion);
  const Eigen::VectorXd target = as_vector(target_motion.state, model_->n_joints());
  si_->freeState(target_motion.state);
  bool solved = false;
  const auto join = [&](Motion* w) { return solved = vertexAdded(w, false, ptc); };
  SteeringStop stop = SteeringStop::kReached;
  Motion* end = extendTree(*goal_trees_, from, target, -1, join, ptc, &stop);
  if (solved || ptc || stop != SteeringStop::kNoProgress || bridge_radius_ <= 0.0 ||
      (join_attempts_ + 1) * kBridgeExtensionsPerJoin > extensions)
    return solved;
  if (end == nullptr) end = from;
  if ((target - as_vector(end->state, model_->n_joints())).norm() >= bridge_radius_) return false;
  Motion* bridged = bridgeTowards(end, target, ptc);
  if (bridged != nullptr && !join(bridged) && !ptc) extendTree(*goal_trees_, bridged, target, -1, join, ptc);
  return solved;
}

ZPMRRT::Motion* ZPMRRT::cheapestToReach(Tree& tree, Motion* target) {
  tree.nearestK(target, kExtensionCandidates, candidates_);
  if (candidates_.empty()) return nullptr;
  const int n = model_->n_joints();
  const auto to = as_vector(target->state, n);
  distance_estimate_->at(to);
  // The nearest by chord where the first brackets reach none (every estimate infinite).
  Motion* cheapest = candidates_.front();
  double least = std::numeric_limits<double>::infinity();
  for (Motion* m : candidates_) {
    candidate_gap_ = as_vector(m->state, n) - to;
    if (distance_estimate_->lower_bound(candidate_gap_) >= least) continue;
    if (const double estimate = distance_estimate_->of(candidate_gap_).total(); estimate < least)
      least = estimate, cheapest = m;
  }
  return cheapest;
}

ZpmPath ZPMRRT::solutionPath() {
  // From OMPL's start state down the main tree to its joined vertex, then
  // (exact mode) the connection and up the goal-state tree to its root.
  const int n = model_->n_joints();
  const bool exact = connection_ == "exact";
  ZpmPath path;
  if (landed_from_ != nullptr) {  // from the landed shape back along the landing, then up the goal-state tree
    path.vertices.push_back(landing_arc_.back());
    path.arcs.emplace_back(landing_arc_.rbegin() + 1, landing_arc_.rend());
    path.vertices.emplace_back(as_vector(landed_from_->state, n));
    appendUpGoalTree(path, landed_from_);
    return path;
  }
  std::vector<Motion*> chain;
  for (Motion* m = exact ? joined_main_ : hop_vertex_; m != nullptr; m = m->parent) chain.push_back(m);
  std::reverse(chain.begin(), chain.end());
  for (std::size_t k = 0; k < chain.size(); ++k) {
    path.vertices.emplace_back(as_vector(chain[k]->state, n));
    if (k > 0) path.arcs.push_back(chain[k]->arc);
  }
  if (!exact) return path;
  // The connection ends within 1e-10 rad of the joined vertex: end on the vertex itself.
  path.arcs.push_back(interior_states(connection_path_));
  path.vertices.emplace_back(as_vector(joined_goal_->state, n));
  appendUpGoalTree(path, joined_goal_);
  return path;
}

void ZPMRRT::appendUpGoalTree(ZpmPath& path, const Motion* from) {
  const int n = model_->n_joints();
  const Motion* m = from;
  for (; m->parent != nullptr; m = m->parent) {
    path.arcs.emplace_back(m->arc.rbegin(), m->arc.rend());  // travelled from the vertex to its parent
    path.vertices.emplace_back(as_vector(m->parent->state, n));
  }
  goal_reached_ = m->root_goal;
}

void ZPMRRT::publishPath(const ZpmPath& zpm_path, const Eigen::VectorXd& goal_shape) {
  const int n = model_->n_joints();
  std::vector<Eigen::VectorXd> dense = zpm_path.dense();
  zpm_state_count_ = dense.size();
  if ((goal_shape - dense.back()).norm() > 0.0) dense.push_back(goal_shape);  // the hop
  auto path = std::make_shared<ompl::geometric::PathGeometric>(si_);
  ob::State* state = si_->allocState();
  for (const auto& shape : dense) {
    as_vector(state, n) = shape;
    path->append(state);
  }
  si_->freeState(state);
  pdef_->addSolutionPath(path, false, 0.0, getName());
  last_goal_motion_ = hop_vertex_;  // exact mode: the goal-state trees' roots are the goal vertices
  OMPL_INFORM("%s: created %u states; path of %zu states, ZPM part %zu", getName().c_str(),
              nn_->size() + goal_trees_->size(), dense.size(), zpm_state_count_);
}

void ZPMRRT::getPlannerData(ob::PlannerData& data) const {
  Planner::getPlannerData(data);
  std::vector<Motion*> motions;
  if (nn_) nn_->list(motions);
  if (last_goal_motion_) data.addGoalVertex(ob::PlannerDataVertex(last_goal_motion_->state));
  for (const Motion* motion : motions) {
    if (motion->parent == nullptr)
      data.addStartVertex(ob::PlannerDataVertex(motion->state));
    else
      data.addEdge(ob::PlannerDataVertex(motion->parent->state), ob::PlannerDataVertex(motion->state));
  }
  // The goal-state trees: roots are goal states, edges point away from them.
  motions.clear();
  if (goal_trees_) goal_trees_->list(motions);
  for (const Motion* motion : motions) {
    if (motion->parent == nullptr)
      data.addGoalVertex(ob::PlannerDataVertex(motion->state));
    else
      data.addEdge(ob::PlannerDataVertex(motion->parent->state), ob::PlannerDataVertex(motion->state));
  }
}

}  // namespace zpm
