#include "zpm/planning/planning.hpp"

#include <ompl/base/PlannerData.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/goals/GoalStates.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/planners/rrt/RRT.h>
#include <ompl/base/ScopedState.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>

#include "zpm/manifold/shape_validity.hpp"
#include "zpm/manifold/task_goal.hpp"
#include "zpm/planning/ompl_space.hpp"
#include "zpm/planning/parameters.hpp"
#include "zpm/planning/task_goal_region.hpp"
#include "zpm/planning/zpm_rrt.hpp"
#include "zpm/planning/zpm_rrt_star.hpp"

namespace zpm {

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace {

// OMPL's RRT with its own goal-bias RNG seeded (the state sampler is seeded by
// the space), so that a baseline plan is reproducible too.
class SeededRRT : public og::RRT {
 public:
  SeededRRT(const ob::SpaceInformationPtr& si, std::uint_fast32_t seed) : og::RRT(si) { rng_.setLocalSeed(seed); }
};

ob::PlannerPtr make_planner(const PlanRequest& request, const ob::SpaceInformationPtr& si) {
  if (request.planner == "zpm-rrt") {
    auto planner = std::make_shared<ZPMRRT>(si, request.model);
    planner->setLocalSeed(request.seed);
    return planner;
  }
  if (request.planner == "zpm-rrt*") {
    auto planner = std::make_shared<ZPMRRTstar>(si, request.model);
    planner->setLocalSeed(request.seed);
    return planner;
  }
  if (request.planner == "rrt") return std::make_shared<SeededRRT>(si, request.seed);
  std::string known;
  for (const std::string& name : planner_names()) known += (known.empty() ? "" : ", ") + name;
  throw std::invalid_argument("unknown planner '" + request.planner + "' (known: " + known + ")");
}

// Rows of the path with its straight segments cut into pieces of at most
// resolution, except those of the ZPM part (from states[entry] on, when
// on_zpm); entry is mapped to the dense index. Each ZPM segment is a
// zero-perturbation step, whose base motion vanishes over the whole chord
// only: a state cut in between lies off the ZPM.
RowMatrix densify(const std::vector<Eigen::VectorXd>& states, double resolution, bool on_zpm, std::size_t& entry) {
  std::vector<Eigen::VectorXd> rows{states.front()};
  std::size_t dense_entry = 0;
  for (std::size_t k = 1; k < states.size(); ++k) {
    const Eigen::VectorXd delta = states[k] - states[k - 1];
    const int pieces =
        on_zpm && k > entry ? 1 : std::max(1, static_cast<int>(std::ceil(delta.norm() / resolution - 1e-9)));
    for (int p = 1; p < pieces; ++p) rows.push_back(states[k - 1] + (static_cast<double>(p) / pieces) * delta);
    rows.push_back(states[k]);  // exactly, so that the path ends on the goal shape
    if (k == entry) dense_entry = rows.size() - 1;
  }
  entry = dense_entry;
  RowMatrix out(rows.size(), states.front().size());
  for (std::size_t r = 0; r < rows.size(); ++r) out.row(r) = rows[r].transpose();
  return out;
}

// A valid shape on the task's region for the tree's root: solved from each start shape, the one nearest
// its start; failing those, a sample of the region from uniformly sampled shapes (the space's sampler,
// seeded with the plan).
std::optional<Eigen::VectorXd> goal_on_task(const PlanRequest& request, const ob::SpaceInformationPtr& si) {
  std::optional<Eigen::VectorXd> best;
  double nearest = std::numeric_limits<double>::infinity();
  for (Eigen::Index k = 0; k < request.starts.rows(); ++k) {
    const Eigen::VectorXd start = request.starts.row(k).transpose();
    if (auto found = solve_task(*request.task, *request.world, start); found && (*found - start).norm() < nearest)
      nearest = (*found - start).norm(), best = std::move(found);
  }
  if (best) return best;
  const TaskGoalRegion region(si, request.task, request.world);
  ob::ScopedState<> sample(si);
  region.sampleGoal(sample.get());
  if (!region.isSatisfied(sample.get()) || !si->isValid(sample.get())) return std::nullopt;
  return Eigen::VectorXd(as_vector(sample.get(), request.task->n_joints()));
}

}  // namespace

const std::vector<std::string>& planner_names() {
  static const std::vector<std::string> names{"zpm-rrt", "zpm-rrt*", "rrt"};
  return names;
}

namespace {

// A one-joint map that never perturbs: planners declare the same parameters,
// with the same ranges, on every model, so any model will do.
class ReferenceMap final : public PerturbationMap {
 public:
  ReferenceMap() : PerturbationMap(1, 1, 1u) {}
  std::unique_ptr<Scratch> make_scratch() const override { return std::make_unique<Scratch>(); }
  void selected_rows(const Eigen::Ref<const Eigen::VectorXd>&, Scratch&,
                     Eigen::Ref<Eigen::MatrixXd> rows) const override {
    rows.setZero();
  }
  double base_displacement(const Eigen::Ref<const RowMatrix>&) const override { return 0.0; }
};

// A planner of kind `planner` on the reference map, for its declared parameters.
ob::PlannerPtr reference_planner(const std::string& planner) {
  static const auto model = std::make_shared<ReferenceMap>();
  static const auto world = std::make_shared<JointLimits>((RowMatrix(1, 2) << -1.0, 1.0).finished());
  PlanRequest request;
  request.model = model;
  request.planner = planner;
  return make_planner(request, make_space_information(world, 0));
}

}  // namespace

std::vector<PlannerParameter> planner_parameters(const std::string& planner) {
  // OMPL declares no descriptions; its RRT's, in its documentation's words.
  static const std::map<std::string, std::string> rrt{
      {"goal_bias", "probability of sampling one of the goal states (a start shape)"},
      {"intermediate_states", "keep RRT's intermediate states along each extension (0 or 1)"},
      {"range", "RRT's longest extension (rad; 0: chosen by OMPL from the space)"},
  };
  const auto& descriptions = planner == "zpm-rrt"    ? ZPMRRT::parameterDescriptions()
                            : planner == "zpm-rrt*" ? ZPMRRTstar::parameterDescriptions()
                                                    : rrt;
  const ob::PlannerPtr instance = reference_planner(planner);
  std::vector<PlannerParameter> out;
  for (const auto& [name, param] : instance->params().getParams()) {
    const auto described = descriptions.find(name);
    out.push_back({name, param->getValue(), param->getRangeSuggestion(),
                   described == descriptions.end() ? std::string() : described->second});
  }
  return out;
}

void check_planner_parameters(const std::string& planner, const std::map<std::string, std::string>& params) {
  const ob::PlannerPtr instance = reference_planner(planner);
  for (const auto& [name, value] : params) set_parameter(instance->params(), name, value);
}

PlanAttempt plan_once(const PlanRequest& request) {
  if (!request.model) throw std::invalid_argument("model must not be null");
  if (!request.world) throw std::invalid_argument("world must not be null");
  const int n = request.world->n_joints();
  if (request.model->n_joints() != n) throw std::invalid_argument("model and world must have the same number of joints");
  if (request.task && request.task->n_joints() != n)
    throw std::invalid_argument("task must have the world's joint count");
  if ((request.goal.size() != n && !(request.task && request.goal.size() == 0)) || !request.goal.allFinite())
    throw std::invalid_argument("goal must have n_joints finite entries (or none, with a task)");
  if (request.starts.cols() != n || request.starts.rows() == 0 || !request.starts.allFinite())
    throw std::invalid_argument("starts must have at least one row of n_joints finite entries");
  if (!(request.time_limit > 0.0)) throw std::invalid_argument("time_limit must be positive");
  if (!(request.resolution >= 0.0) || !std::isfinite(request.resolution))
    throw std::invalid_argument("resolution must be >= 0 (0: the planner's dt)");

  const ob::SpaceInformationPtr si = make_space_information(request.world, request.seed);
  const ob::PlannerPtr planner = make_planner(request, si);
  for (const auto& [name, value] : request.params) set_parameter(planner->params(), name, value);

  Eigen::VectorXd goal = request.goal;
  if (goal.size() == 0) {
    std::optional<Eigen::VectorXd> found = goal_on_task(request, si);
    if (!found) {
      PlanAttempt outcome;
      outcome.refused = true;
      outcome.status = "No valid shape was found on the task's goal region";
      planner->params().getParams(outcome.params);
      return outcome;
    }
    goal = *found;
  }
  if (auto* zpm = dynamic_cast<ZPMRRT*>(planner.get()); zpm && request.task && request.planner == "zpm-rrt")
    zpm->setTask(request.task);

  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  define_problem(*pdef, goal, request.starts);
  planner->setProblemDefinition(pdef);
  planner->setup();

  ob::PlannerTerminationCondition ptc = ob::timedPlannerTerminationCondition(request.time_limit);
  if (request.interrupt) ptc = ob::plannerOrTerminationCondition(ptc, ob::PlannerTerminationCondition(request.interrupt));
  const auto begin = std::chrono::steady_clock::now();
  const ob::PlannerStatus status = planner->solve(ptc);
  PlanAttempt outcome;
  outcome.planning_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
  outcome.status = status.asString();
  // OMPL's start is our goal shape and its goal states our start shapes.
  outcome.refused = status == ob::PlannerStatus::INVALID_GOAL || status == ob::PlannerStatus::INVALID_START;
  if (status == ob::PlannerStatus::INVALID_GOAL)
    outcome.status = "No start shape is valid and, for an exact plan, reachable on the ZPM";
  else if (status == ob::PlannerStatus::INVALID_START)
    outcome.status = "The goal shape is not valid or, for an exact plan, not reachable on the ZPM";
  planner->params().getParams(outcome.params);
  ob::PlannerData data(si);
  planner->getPlannerData(data);
  outcome.tree_size = data.numVertices();
  if (const auto* star = dynamic_cast<const ZPMRRTstar*>(planner.get())) outcome.cost_history = star->getCostHistory();
  if (const auto* zpm = dynamic_cast<const ZPMRRT*>(planner.get())) outcome.landings = zpm->getLandingAttempts();
  if (status != ob::PlannerStatus::EXACT_SOLUTION) return outcome;

  // OMPL order: goal shape -> ... -> a start shape. Executed in reverse.
  const auto& geometric = *pdef->getSolutionPath()->as<og::PathGeometric>();
  std::vector<Eigen::VectorXd> states;
  for (std::size_t k = geometric.getStateCount(); k-- > 0;) states.emplace_back(as_vector(geometric.getState(k), n));
  const auto* zpm = dynamic_cast<const ZPMRRT*>(planner.get());
  // RRT's segments are cut as finely as ZPM-RRT's steps would be by default.
  const double resolution =
      request.resolution > 0.0 ? request.resolution : zpm ? zpm->getStepSize() : SteeringSettings{}.dt;
  std::size_t entry = zpm ? states.size() - zpm->getZpmStateCount() : 0;
  // The path ends on a start shape to within the goal threshold; snap to the
  // nearest one so that the path begins exactly there.
  Eigen::Index nearest = 0;
  (request.starts.rowwise() - states.front().transpose()).rowwise().norm().minCoeff(&nearest);
  const Eigen::VectorXd start = request.starts.row(nearest).transpose();
  if ((start - states.front()).norm() > 0.0) {
    if (!request.world->is_motion_valid(start, states.front(), *request.world->make_scratch())) {
      outcome.status = "Refused: the snap onto the nearest start shape collides";
      return outcome;
    }
    states.insert(states.begin(), start);
    if (zpm) ++entry;
  }
  outcome.path = densify(states, resolution, zpm != nullptr, entry);
  outcome.goal = states.back();
  outcome.zpm_entry = static_cast<int>(entry);
  outcome.exact = zpm != nullptr && entry == 0;
  if (zpm) outcome.smoothing_reduction = zpm->getSmoothingReduction();
  outcome.start_index = static_cast<int>(nearest);
  outcome.solved = true;
  return outcome;
}

}  // namespace zpm
