#include "zpm/planning/zpm_rrt_star.hpp"

#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/util/GeometricEquations.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "zpm/planning/ompl_space.hpp"
#include "zpm/planning/zpm_path_optimization.hpp"
#include "zpm/planning/zpm_smoothing.hpp"

namespace zpm {

namespace ob = ompl::base;

ZPMRRTstar::ZPMRRTstar(const ob::SpaceInformationPtr& si, std::shared_ptr<const PerturbationMap> model)
    : ZPMRRT(si, std::move(model)),
      best_cost_(std::numeric_limits<double>::infinity()),
      published_cost_(std::numeric_limits<double>::infinity()) {
  setName("ZPMRRTstar");
  specs_.optimizingPaths = true;
  specs_.canReportIntermediateSolutions = true;
  // Every edge is exact.
  for (const char* name : {"connection", "alpha"}) params().remove(name);
  declareParam<double>("rewire_factor", this, &ZPMRRTstar::setRewireFactor, &ZPMRRTstar::getRewireFactor,
                       kRewireFactorRange.suggestion());
  declareParam<int>("rewire_attempts", this, &ZPMRRTstar::setRewireAttempts, &ZPMRRTstar::getRewireAttempts,
                    kRewireAttemptsRange.suggestion());
  declareParam<int>("optimization_iterations", this, &ZPMRRTstar::setOptimizationIterations,
                    &ZPMRRTstar::getOptimizationIterations, kOptimizationIterationsRange.suggestion());
  addPlannerProgressProperty("best cost REAL", [this] { return std::to_string(published_cost_); });
  addPlannerProgressProperty("joins INTEGER", [this] { return std::to_string(joins_.size()); });
  addPlannerProgressProperty("rewirings INTEGER", [this] { return std::to_string(rewires_); });
  addPlannerProgressProperty("vertices INTEGER", [this] {
    return std::to_string((nn_ ? nn_->size() : 0) + (goal_trees_ ? goal_trees_->size() : 0));
  });
}

const std::map<std::string, std::string>& ZPMRRTstar::parameterDescriptions() {
  static const std::map<std::string, std::string> descriptions = [] {
    std::map<std::string, std::string> all = ZPMRRT::parameterDescriptions();
    for (const char* name : {"connection", "alpha"}) all.erase(name);
    all["smoothing_passes"] = "passes of ZPM smoothing on each cheaper path the trees give before it is published "
                              "(0: the trees' paths as they are)";
    all["connect_radius"] = "largest distance (rad) at which vertices try an exact connection: the cap on the "
                            "RRT* radius for parents and rewiring, and the reach of joins (0: derived from the scene as "
                            "ZPM-RRT's)";
    all["rewire_factor"] = "scales the RRT* radius above its asymptotic bound (as OMPL's RRTstar)";
    all["rewire_attempts"] = "exact connections a new vertex tries for a cheaper parent, and again to rewire "
                             "its neighbours";
    all["optimization_iterations"] = "SQP iterations that optimise each cheaper path as a whole before it is "
                                     "published, made exact again after (0: none)";
    return all;
  }();
  return descriptions;
}

void ZPMRRTstar::clear() {
  ZPMRRT::clear();
  forgetJoins();
  rewires_ = 0;
  cost_history_.clear();
}

void ZPMRRTstar::goalStatesChanged() {
  ZPMRRT::goalStatesChanged();
  forgetJoins();
}

void ZPMRRTstar::forgetJoins() {
  joins_.clear();
  best_cost_ = published_cost_ = std::numeric_limits<double>::infinity();
  published_path_ = {};
}

double ZPMRRTstar::radius(std::size_t vertices) const {
  const double card = static_cast<double>(std::max<std::size_t>(vertices, 2));
  return std::min(connect_radius_, radius_constant_ * std::pow(std::log(card) / card, 1.0 / ball_dimension_));
}

std::vector<ZPMRRT::Motion*> ZPMRRTstar::neighbourhood(Motion* vertex, bool in_main_tree) {
  const int n = model_->n_joints();
  Tree& tree = in_main_tree ? *nn_ : *goal_trees_;
  std::vector<Motion*> near;
  tree.nearestR(vertex, radius(tree.size()), near);
  const auto here = as_vector(vertex->state, n);
  near.erase(std::remove_if(near.begin(), near.end(),
                            [&](const Motion* m) {
                              return m == vertex || m->root_goal != vertex->root_goal ||
                                     chordGap(here, as_vector(m->state, n)) > connect_gap_;
                            }),
             near.end());
  return near;
}

namespace {
// The neighbours by key(neighbour), least first.
template <class Motion, class Key>
std::vector<Motion*> ranked(const std::vector<Motion*>& near, const Key& key) {
  std::vector<std::pair<double, Motion*>> keyed;
  keyed.reserve(near.size());
  for (Motion* m : near) keyed.emplace_back(key(m), m);
  std::sort(keyed.begin(), keyed.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<Motion*> out;
  out.reserve(keyed.size());
  for (const auto& [key_value, m] : keyed) out.push_back(m);
  return out;
}
}  // namespace

void ZPMRRTstar::chooseParent(Motion* vertex, const std::vector<Motion*>& near,
                              const ob::PlannerTerminationCondition& ptc) {
  const int n = model_->n_joints();
  const auto here = as_vector(vertex->state, n);
  int tried = 0;
  for (Motion* m : ranked(near, [&](const Motion* m) {
         return m->cost + distance_estimate_->of(as_vector(m->state, n) - here).total();
       })) {
    if (tried >= rewire_attempts_ || ptc) break;
    // The chord bounds every curve from below; the estimate only ranks.
    if (m == vertex->parent || m->cost + (as_vector(m->state, n) - here).norm() >= vertex->cost) continue;
    ++tried;
    // A curve longer than what it would save is refused before its refinement.
    ZpmConnection connection = connector_->connect(as_vector(m->state, n), here, motion_valid_,
                                                   [&ptc] { return ptc.eval(); }, vertex->cost - m->cost);
    if (connection.connected() && m->cost + connection.arc_length < vertex->cost) {
      reparent(vertex, m, connection.path, m->cost + connection.arc_length);
      return;
    }
  }
}

void ZPMRRTstar::rewire(Motion* vertex, const std::vector<Motion*>& near, const ob::PlannerTerminationCondition& ptc) {
  const int n = model_->n_joints();
  const auto here = as_vector(vertex->state, n);
  int tried = 0;
  // Largest predicted saving first.
  for (Motion* m : ranked(near, [&](const Motion* m) {
         return vertex->cost + distance_estimate_->of(as_vector(m->state, n) - here).total() - m->cost;
       })) {
    if (tried >= rewire_attempts_ || ptc) break;
    if (m == vertex->parent || m->parent == nullptr ||
        vertex->cost + (as_vector(m->state, n) - here).norm() >= m->cost)
      continue;
    ++tried;
    ZpmConnection connection = connector_->connect(here, as_vector(m->state, n), motion_valid_,
                                                   [&ptc] { return ptc.eval(); }, m->cost - vertex->cost);
    if (connection.connected() && vertex->cost + connection.arc_length < m->cost)
      reparent(m, vertex, connection.path, vertex->cost + connection.arc_length);
  }
}

void ZPMRRTstar::reparent(Motion* child, Motion* parent, const RowMatrix& connection, double cost) {
  ++rewires_;
  auto& siblings = child->parent->children;
  siblings.erase(std::remove(siblings.begin(), siblings.end(), child), siblings.end());
  child->parent = parent;
  parent->children.push_back(child);
  // The curve ends within the connector's tolerance of the child: the edge ends on the child itself.
  child->arc = interior_states(connection);
  const double shift = cost - child->cost;
  std::vector<Motion*> subtree{child};
  while (!subtree.empty()) {
    Motion* m = subtree.back();
    subtree.pop_back();
    m->cost += shift;
    subtree.insert(subtree.end(), m->children.begin(), m->children.end());
  }
}

bool ZPMRRTstar::vertexAdded(Motion* vertex, bool in_main_tree, const ob::PlannerTerminationCondition& ptc) {
  // Until the first solution the trees grow as ZPM-RRT's, which find one
  // sooner: rewiring costs connections and shortens only what is joined.
  if (vertex->parent != nullptr && !joins_.empty()) {
    distance_estimate_->at(as_vector(vertex->state, model_->n_joints()));
    const std::vector<Motion*> near = neighbourhood(vertex, in_main_tree);
    chooseParent(vertex, near, ptc);
    rewire(vertex, near, ptc);
    publishIfBetter();
    shortenPublished();
  }
  if (!ptc) joinTrees(vertex, in_main_tree, ptc);
  return opt_->isSatisfied(ob::Cost(published_cost_));
}

bool ZPMRRTstar::worthJoining(const Motion* main, const Motion* goal_side, double) const {
  const int n = model_->n_joints();
  const double chord = (as_vector(main->state, n) - as_vector(goal_side->state, n)).norm();
  return main->cost + chord + goal_side->cost < best_cost_;
}

void ZPMRRTstar::joined(Motion* main, Motion* goal_side, ZpmConnection&& connection) {
  joins_.push_back({main, goal_side, std::move(connection.path), connection.arc_length});
  publishIfBetter();
}

void ZPMRRTstar::publishIfBetter() {
  const auto best = std::min_element(joins_.begin(), joins_.end(),
                                     [](const Join& a, const Join& b) { return a.cost() < b.cost(); });
  // Below a nanoradian the order of summation decides, not the path.
  if (best == joins_.end() || best->cost() >= best_cost_ - 1e-9) return;
  best_cost_ = best->cost();
  joined_main_ = best->main;
  joined_goal_ = best->goal_side;
  connection_path_ = best->path;
  ZpmPath path = solutionPath();
  smooth_zpm_path(path, *connector_, motion_valid_, rng_, smoothing_passes_, stop_);
  if (path.arc_length() >= published_cost_ - 1e-9) return;
  // Published before it is optimised: an optimisation takes a fraction of a second.
  published_path_ = path;
  publish();
  if (optimization_iterations_ == 0 || opt_->isSatisfied(ob::Cost(published_cost_))) return;
  PathOptimizationSettings settings;
  settings.iterations = optimization_iterations_;
  ob::State* state = si_->allocState();
  const auto& checker = *si_->getStateValidityChecker();
  const ClearanceFunction clearance = [&](const Eigen::VectorXd& shape) {
    as_vector(state, model_->n_joints()) = shape;
    return checker.clearance(state);
  };
  optimize_zpm_path(path, model_, *connector_, motion_valid_, clearance, settings, stop_);
  si_->freeState(state);
  if (path.arc_length() >= published_cost_ - 1e-9) return;
  published_path_ = std::move(path);
  publish();
}

void ZPMRRTstar::shortenPublished() {
  if (!published_path_.vertices.empty() &&
      shortcut_zpm_path(published_path_, *connector_, motion_valid_, rng_, stop_))
    publish();
}

void ZPMRRTstar::publish() {
  published_cost_ = published_path_.arc_length();
  pdef_->clearSolutionPaths();
  // Its own end, the goal state it reached: goal_reached_ follows the last solutionPath(), which need not
  // be the one published.
  publishPath(published_path_, published_path_.vertices.back());
  cost_history_.emplace_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count(),
                             published_cost_);
}

ob::PlannerStatus ZPMRRTstar::solve(const ob::PlannerTerminationCondition& ptc) {
  started_ = std::chrono::steady_clock::now();
  cost_history_.clear();
  stop_ = [&ptc] { return ptc.eval(); };
  opt_ = pdef_->hasOptimizationObjective() ? pdef_->getOptimizationObjective()
                                           : std::make_shared<ob::PathLengthOptimizationObjective>(si_);
  if (dynamic_cast<const ob::PathLengthOptimizationObjective*>(opt_.get()) == nullptr) {
    OMPL_ERROR("%s: only OMPL's path length objective is optimised (the arc of the path)", getName().c_str());
    return ob::PlannerStatus::ABORT;
  }
  if (connection_ != "exact") {
    OMPL_ERROR("%s: every edge is an exact connection; connection must be \"exact\"", getName().c_str());
    return ob::PlannerStatus::ABORT;
  }
  const ob::GoalStates* goal = nullptr;
  std::vector<Motion*> new_roots;
  if (const ob::PlannerStatus refused = startSearch(goal, new_roots); refused != ob::PlannerStatus::UNKNOWN)
    return refused;
  const int n = model_->n_joints();

  // Karaman and Frazzoli's radius for a sub-Riemannian geometry: the ball
  // of radius r holds volume ~ r^D, D counting each direction the ZPM has
  // once, each its first brackets reach twice, and the rest (reached by
  // higher brackets, if at all) three times; at OMPL's start state.
  std::vector<Motion*> roots;
  nn_->list(roots);
  const BracketCurvature brackets = bracket_curvature(*model_, as_vector(roots.front()->state, n),
                                                      steering_settings_.rank_tolerance);
  ball_dimension_ = (n - brackets.missing) + 2.0 * brackets.rank + 3.0 * (brackets.missing - brackets.rank);
  const double d = ball_dimension_;
  const auto dimension = static_cast<unsigned int>(std::lround(d));
  radius_constant_ = rewire_factor_ * std::pow(2.0 * (1.0 + 1.0 / d), 1.0 / d) *
                     std::pow(si_->getSpaceMeasure() / ompl::unitNBallMeasure(dimension), 1.0 / d);

  growUntilJoined(*goal, new_roots, ptc);
  stop_ = nullptr;  // it refers to ptc
  OMPL_INFORM("%s: created %u states, %zu joins, best cost %g", getName().c_str(),
              nn_->size() + goal_trees_->size(), joins_.size(), best_cost_);
  return joins_.empty() ? ob::PlannerStatus::TIMEOUT : ob::PlannerStatus::EXACT_SOLUTION;
}

}  // namespace zpm
