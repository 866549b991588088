#include "zpm/zpm_rrt.hpp"

#include <ompl/base/goals/GoalStates.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/tools/config/SelfConfig.h>

#include <algorithm>
#include <limits>
#include <numeric>
#include <stdexcept>

#include "zpm/ompl_space.hpp"
#include "zpm/zpm_singularity.hpp"
#include "zpm/zpm_smoothing.hpp"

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
  // Defaults chosen by measurement on the three emplacement scenes, 30 seeds
  // each: dt 0.1 and vertex spacing 0.5 beat
  // the values first tried (0.05, 0.2) by 2-8x in median and 90th
  // percentile planning time; the fourth-order step keeps the drift of a
  // 0.1 rad step near 1e-9.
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
  for (std::shared_ptr<Tree>* tree : {&nn_, &goal_trees_}) {
    if (!*tree) tree->reset(ompl::tools::SelfConfig::getDefaultNearestNeighbors<Motion*>(this));
    (*tree)->setDistanceFunction([this](const Motion* a, const Motion* b) { return distanceFunction(a, b); });
  }
  if (!scratch_from_) scratch_from_ = si_->allocState();
  if (!scratch_to_) scratch_to_ = si_->allocState();
}

void ZPMRRT::clear() {
  Planner::clear();
  sampler_.reset();
  freeMemory();
  if (nn_) nn_->clear();
  if (goal_trees_) goal_trees_->clear();
  last_goal_motion_ = nullptr;
  joined_main_ = joined_goal_ = nullptr;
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

ZPMRRT::Motion* ZPMRRT::nearestFresh(const Motion* sample, std::size_t goal,
                                     const ob::PlannerTerminationCondition& ptc) {
  std::vector<Motion*> near;
  for (std::size_t k = 8; !ptc; k *= 2) {
    nn_->nearestK(const_cast<Motion*>(sample), k, near);
    for (Motion* motion : near)
      if (!motion->exhausted[goal]) return motion;
    if (near.size() < k) return nullptr;  // every vertex tried
  }
  return nullptr;
}

ZPMRRT::Motion* ZPMRRT::addVertex(Tree& tree, Motion* parent, std::vector<Eigen::VectorXd>& arc,
                                  const Eigen::VectorXd& shape) {
  auto* motion = new Motion(si_);
  motion->exhausted.assign(parent->exhausted.size(), false);
  motion->root_goal = parent->root_goal;
  as_vector(motion->state, model_->n_joints()) = shape;
  motion->parent = parent;
  motion->arc = std::move(arc);
  arc.clear();
  tree.add(motion);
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

// Bridges (about 15 ms each) are for trees that do not meet. Where they do,
// amid obstacles, they mostly collide: bridging at every stall within 1 rad
// solved 28/30 from the single U-shape (21/30 without) but took
// emplacement-3's median from 0.52 to 1.37 s. So they are allowed only while
// the search has made fewer than one join attempt per 200 extensions.
// Scratch build, 30 seeds each, one 10 s attempt, each run beside one
// without bridges: single U-shape 27/30 at one per 50, 100 or 200;
// emplacement-1 median 0.43, 0.46 and 0.37 s against 0.37, 0.36 and 0.36 s
// without; at one per 200, emplacement-2/3 median 0.44/0.60 s against
// 0.45/0.59 s without (p90 1.12/1.87 against 1.04/1.76 s).
constexpr std::size_t kBridgeExtensionsPerJoin = 200;
}  // namespace

bool ZPMRRT::joinTrees(Motion* motion, bool in_main_tree, const ob::PlannerTerminationCondition& ptc) {
  const int n = model_->n_joints();
  Tree& other = in_main_tree ? *goal_trees_ : *nn_;
  std::vector<Motion*> near;
  other.nearestR(motion, connect_radius_, near);
  // Pairs whose chord leaves the ZPM by more than connect_gap are not tried:
  // most of exact mode's time went into connections that end colliding, and
  // those mostly had wide gaps. `make bench` without it (385d38b) and with a
  // gap of 0.12 (2bc8165, bench/results), one run after the other
  // (BM_ConnectorShoot 226 and 238 us): median planning time on
  // emplacement-1/2/3 0.42/0.33/0.43 -> 0.23/0.24/0.35 s, p90 0.80/0.89/1.68
  // -> 0.72/0.59/0.93 s, all 30/30; from the single U-shape 22/30 -> 21/30,
  // median 1.20 -> 0.78 s. Gaps of 0.1 and 0.15 did
  // about as well on the obstacle layouts (scratch runs, 30 seeds); 0.1 with
  // one attempt per vertex solved 18/30 from the single U-shape, where
  // connections with gaps up to 0.2 succeed.
  const auto here = as_vector(motion->state, n);
  near.erase(std::remove_if(near.begin(), near.end(),
                            [&](const Motion* m) { return chordGap(here, as_vector(m->state, n)) > connect_gap_; }),
             near.end());
  std::sort(near.begin(), near.end(), [&](const Motion* a, const Motion* b) {
    return distanceFunction(a, motion) < distanceFunction(b, motion);
  });
  for (std::size_t k = 0; k < std::min(near.size(), kConnectionsPerVertex) && !ptc; ++k) {
    Motion* main = in_main_tree ? motion : near[k];
    Motion* goal_side = in_main_tree ? near[k] : motion;
    ++join_attempts_;
    Connection connection =
        connector_->connect(as_vector(main->state, n), as_vector(goal_side->state, n), motion_valid_,
                            [&ptc] { return ptc.eval(); });
    if (connection.connected()) {
      connection_path_ = std::move(connection.path);
      joined_main_ = main;
      joined_goal_ = goal_side;
      return true;
    }
  }
  return false;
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
  as_vector(scratch_to_, n) = here + fraction * (target - here);
  if (!si_->isValid(scratch_to_)) return nullptr;
  Connection connection =
      connector_->connect(here, as_vector(scratch_to_, n), motion_valid_, [&ptc] { return ptc.eval(); });
  if (!connection.connected()) return nullptr;
  // The vertex is the curve's own end (within 1e-10 rad of the point aimed
  // at), so that the tree's edges stay exactly on the ZPM.
  std::vector<Eigen::VectorXd> arc = interior_states(connection.path);
  return addVertex(*goal_trees_, from, arc, connection.path.row(connection.path.rows() - 1).transpose());
}

int ZPMRRT::hopWithLeastDisplacement(const Eigen::VectorXd& shape, const std::vector<Eigen::VectorXd>& goals) const {
  RowMatrix hop(2, model_->n_joints());
  int best = -1;
  double least = std::numeric_limits<double>::infinity();
  for (const auto& [distance, index] : goals_within(shape, goals, alpha_)) {
    if (!motionValid(shape, goals[index])) continue;
    hop.row(0) = shape.transpose();
    hop.row(1) = goals[index].transpose();
    const double displacement = model_->base_displacement(hop);
    if (displacement < least) least = displacement, best = index;
  }
  return best;
}

ob::PlannerStatus ZPMRRT::solve(const ob::PlannerTerminationCondition& ptc) {
  checkValidity();
  const auto* goal = dynamic_cast<const ob::GoalStates*>(pdef_->getGoal().get());
  if (goal == nullptr || goal->getStateCount() == 0) {
    OMPL_ERROR("%s: the goal must be an ompl::base::GoalStates with at least one state", getName().c_str());
    return ob::PlannerStatus::INVALID_GOAL;
  }
  const int n = model_->n_joints();
  const bool exact = connection_ == "exact";
  std::vector<Eigen::VectorXd> goals;
  for (std::size_t i = 0; i < goal->getStateCount(); ++i) goals.emplace_back(as_vector(goal->getState(i), n));

  // No exact plan starts or ends on an isolated point of the ZPM (see
  // zpm_singularity.hpp): refused here, or the trees would grow for the
  // whole time limit without a chance of joining there.
  const auto isolated = [&](const ob::State* state, const char* role) {
    if (!exact || !isolated_on_zpm(*model_, as_vector(state, n), steering_settings_.rank_tolerance)) return false;
    // Informational: a start set may hold such a shape among others (emplacement-1 does), on every solve.
    OMPL_INFORM("%s: skipping a %s state that is an isolated point of the ZPM: no zero-perturbation motion reaches it",
                getName().c_str(), role);
    return true;
  };
  std::vector<Motion*> new_roots;
  while (const ob::State* st = pis_.nextStart()) {
    if (isolated(st, "start")) continue;
    auto* motion = new Motion(si_);
    si_->copyState(motion->state, st);
    motion->exhausted.assign(goals.size(), false);
    nn_->add(motion);
    new_roots.push_back(motion);
  }
  if (nn_->size() == 0) {
    OMPL_ERROR("%s: there are no valid initial states (isolated points of the ZPM are not, in exact mode)",
               getName().c_str());
    return ob::PlannerStatus::INVALID_START;
  }
  if (exact && goal_trees_->size() == 0)
    for (std::size_t i = 0; i < goals.size(); ++i) {
      if (!si_->isValid(goal->getState(i)) || isolated(goal->getState(i), "goal")) continue;
      auto* root = new Motion(si_);
      si_->copyState(root->state, goal->getState(i));
      root->root_goal = static_cast<int>(i);
      goal_trees_->add(root);
    }
  if (exact && goal_trees_->size() == 0) {
    OMPL_ERROR("%s: no goal state is valid and reachable on the ZPM", getName().c_str());
    return ob::PlannerStatus::INVALID_GOAL;
  }
  if (!sampler_) sampler_ = si_->allocStateSampler();
  if (!steering_ || steering_->settings().dt != steering_settings_.dt ||
      steering_->settings().max_arc != steering_settings_.max_arc)
    steering_ = std::make_unique<ZpmSteering>(model_, steering_settings_);
  // One initial guess per attempt: a failed attempt costs one solve, and the
  // trees soon offer other vertices, other curves. Seeded from the planner's
  // generator, so that a seed fixes the connections too.
  ConnectorSettings connector_settings;
  connector_settings.guesses = 1;
  // Most attempts end colliding: a coarser solve (16 steps; a connected
  // curve is refined to steps of 0.05 rad all the same) and an earlier
  // collision check (iteration 4, not 8) make them cheaper. Measured, 30 seeds
  // in one attempt of 10 s, alone on this machine: emplacement-3 28/30 solved,
  // median 2.47 s with the connector's defaults, 29/30, 1.87 s with these; and
  // from the single U-shape 13/30 and 17/30. A check at iteration 2 loses
  // connections (emplacement-3 median 2.27 s against 1.10 s at 4).
  connector_settings.steps = 16;
  connector_settings.check_iteration = 4;
  connector_ = std::make_unique<ZpmConnector>(model_, connector_settings,
                                              static_cast<std::uint_fast32_t>(rng_.uniformInt(0, 1 << 30)));
  connection_path_.resize(0, 0);
  joined_main_ = joined_goal_ = nullptr;
  join_attempts_ = 0;
  if (!map_scratch_) map_scratch_ = model_->make_scratch();
  chord_rows_.resize(model_->n_selected(), n);
  OMPL_INFORM("%s: starting planning with %u states already in datastructure", getName().c_str(), nn_->size());

  Motion* solution = nullptr;  // hop mode: the vertex that hops to goals[goal_index]
  int goal_index = -1;
  // A new vertex of the main tree: does it reach a goal state?
  const auto reaches_goal = [&](Motion* vertex) {
    if (exact) return joinTrees(vertex, true, ptc);
    if ((goal_index = hopWithLeastDisplacement(as_vector(vertex->state, n), goals)) < 0) return false;
    solution = vertex;
    return true;
  };
  bool solved = false;
  for (Motion* root : new_roots)
    if (!solved && !ptc) solved = reaches_goal(root);

  Motion sample_motion(si_), target_motion(si_);
  Eigen::VectorXd sample(n);
  std::size_t extensions = 0;
  while (!solved && !ptc) {
    ++extensions;
    int towards = -1;  // the goal state sampled, if any
    if (rng_.uniform01() < goal_bias_) {
      towards = rng_.uniformInt(0, static_cast<int>(goals.size()) - 1);
      si_->copyState(sample_motion.state, goal->getState(towards));
    } else {
      sampler_->sampleUniform(sample_motion.state);
    }
    Motion* parent = towards < 0 ? nn_->nearest(&sample_motion) : nearestFresh(&sample_motion, towards, ptc);
    if (parent == nullptr) continue;
    if (towards >= 0) parent->exhausted[towards] = true;
    sample = as_vector(sample_motion.state, n);
    Motion* newest = extendTree(*nn_, parent, sample, towards, [&](Motion* v) { return solved = reaches_goal(v); }, ptc);
    if (solved || ptc || !exact || goal_trees_->size() == 0) continue;
    // RRT-Connect's second half: the goal-state trees grow towards the main tree's newest vertex.
    si_->copyState(target_motion.state, newest ? newest->state : sample_motion.state);
    Motion* from = goal_trees_->nearest(&target_motion);
    const auto target = as_vector(target_motion.state, n);
    const auto join = [&](Motion* w) { return solved = joinTrees(w, false, ptc); };
    SteeringStop stop = SteeringStop::kReached;
    Motion* end = extendTree(*goal_trees_, from, target, -1, join, ptc, &stop);
    if (solved || ptc || stop != SteeringStop::kNoProgress || bridge_radius_ <= 0.0 ||
        (join_attempts_ + 1) * kBridgeExtensionsPerJoin > extensions)
      continue;
    if (end == nullptr) end = from;
    if ((target - as_vector(end->state, n)).norm() >= bridge_radius_) continue;
    Motion* bridged = bridgeTowards(end, target, ptc);
    if (bridged != nullptr && !join(bridged) && !ptc) extendTree(*goal_trees_, bridged, target, -1, join, ptc);
  }
  si_->freeState(sample_motion.state);
  si_->freeState(target_motion.state);
  if (!solved) {
    OMPL_INFORM("%s: no goal state reached; created %u states", getName().c_str(), nn_->size() + goal_trees_->size());
    return ob::PlannerStatus::TIMEOUT;
  }

  // The path from OMPL's start state: down the main tree to its joined vertex,
  // then (exact mode) the connection and up the goal-state tree to its root.
  ZpmPath zpm_path;
  std::vector<Motion*> chain;
  for (Motion* m = exact ? joined_main_ : solution; m != nullptr; m = m->parent) chain.push_back(m);
  std::reverse(chain.begin(), chain.end());
  for (std::size_t k = 0; k < chain.size(); ++k) {
    zpm_path.vertices.emplace_back(as_vector(chain[k]->state, n));
    if (k > 0) zpm_path.arcs.push_back(chain[k]->arc);
  }
  if (exact) {
    // The connection ends within 1e-10 rad of the joined vertex: end on the vertex itself.
    zpm_path.arcs.push_back(interior_states(connection_path_));
    zpm_path.vertices.emplace_back(as_vector(joined_goal_->state, n));
    for (Motion* m = joined_goal_; m->parent != nullptr; m = m->parent) {
      zpm_path.arcs.emplace_back(m->arc.rbegin(), m->arc.rend());  // travelled from the vertex to its parent
      zpm_path.vertices.emplace_back(as_vector(m->parent->state, n));
    }
    goal_index = [&] {
      const Motion* root = joined_goal_;
      while (root->parent != nullptr) root = root->parent;
      return root->root_goal;
    }();
  }
  const double unsmoothed = zpm_path.arc_length();
  smooth_zpm_path(zpm_path, *connector_, motion_valid_, rng_, smoothing_passes_, [&ptc] { return ptc.eval(); });
  smoothing_reduction_ = unsmoothed - zpm_path.arc_length();

  std::vector<Eigen::VectorXd> dense = zpm_path.dense();
  zpm_state_count_ = dense.size();
  if ((goals[goal_index] - dense.back()).norm() > 0.0) dense.push_back(goals[goal_index]);  // the hop
  auto path = std::make_shared<ompl::geometric::PathGeometric>(si_);
  ob::State* state = si_->allocState();
  for (const auto& shape : dense) {
    as_vector(state, n) = shape;
    path->append(state);
  }
  si_->freeState(state);
  pdef_->addSolutionPath(path, false, 0.0, getName());
  last_goal_motion_ = exact ? nullptr : solution;  // exact mode: the goal-state trees' roots are the goal vertices
  OMPL_INFORM("%s: created %u states; path of %zu states, ZPM part %zu", getName().c_str(),
              nn_->size() + goal_trees_->size(), dense.size(), zpm_state_count_);
  return ob::PlannerStatus::EXACT_SOLUTION;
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
