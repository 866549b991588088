// Planning: one attempt of ZPM-RRT, ZPM-RRT* or RRT, planner parameters, ZPM steering
// and exact ZPM connections.
#include <pybind11/eigen.h>
#include <pybind11/functional.h>
#include <pybind11/stl.h>

#include <chrono>
#include <optional>

#include "arrays.hpp"
#include "bindings.hpp"
#include "zpm/manifold/shape_validity.hpp"
#include "zpm/manifold/zpm_connector.hpp"
#include "zpm/manifold/task_landing.hpp"
#include "zpm/manifold/zpm_steering.hpp"
#include "zpm/planning/planning.hpp"

namespace zpm::bindings {

namespace {

// A read-write setting with its meaning, and its range in the class's RANGES.
template <class Settings, class Member>
void bind_setting(py::class_<Settings>& settings, const char* name, Member member, const ParameterRange& range,
                  const char* meaning) {
  settings.def_readwrite(name, member, meaning);
  settings.attr("RANGES")[name] = py::make_tuple(range.low, range.high);
}

using MapPtr = std::shared_ptr<const PerturbationMap>;
using WorldPtr = std::shared_ptr<const ShapeValidity>;

MotionCheck motion_check(const WorldPtr& world, std::unique_ptr<ShapeValidity::Scratch>& query) {
  if (!world) return {};
  query = world->make_scratch();
  return [&world, &query](const Eigen::VectorXd& from, const Eigen::VectorXd& to) {
    return world->is_motion_valid(from, to, *query);
  };
}

}  // namespace

void bind_planning(py::module_& m) {
  m.attr("PLANNERS") = planner_names();

  py::class_<PlannerParameter>(m, "PlannerParameter", "A parameter a planner declares.")
      .def_readonly("name", &PlannerParameter::name, "Its name.")
      .def_readonly("default_value", &PlannerParameter::default_value, "Its default, as OMPL prints it.")
      .def_readonly("range", &PlannerParameter::range, "OMPL's range suggestion (low:step:high, or a,b,...).")
      .def_readonly("description", &PlannerParameter::description, "What it means.");
  m.def("planner_parameters", &planner_parameters, py::arg("planner"),
        "The parameters the planner declares, with defaults and ranges.");
  m.def("check_planner_parameters", &check_planner_parameters, py::arg("planner"), py::arg("params"),
        "Check parameter values (as text) as plan_once would, without planning; ValueError names the first bad one.");

  py::class_<PlanAttempt>(m, "PlanAttempt", "One planning attempt's result (zpm.plan gathers attempts into a PlanResult).")
      .def_readonly("solved", &PlanAttempt::solved, "Whether a start shape was joined to the goal shape.")
      .def_readonly("status", &PlanAttempt::status, "OMPL's status, or why a solution was refused.")
      .def_readonly("refused", &PlanAttempt::refused, "Whether the planner refused the problem (no retry can help).")
      .def_readonly("path", &PlanAttempt::path, "(k, n_joints) from starts[start_index] to the goal.")
      .def_readonly("start_index", &PlanAttempt::start_index, "Row of starts the path begins at, -1 if unsolved.")
      .def_readonly("zpm_entry", &PlanAttempt::zpm_entry, "path[zpm_entry:] lies on the ZPM.")
      .def_readonly("exact", &PlanAttempt::exact, "ZPM-RRT's path lies on the ZPM throughout.")
      .def_readonly("smoothing_reduction", &PlanAttempt::smoothing_reduction, "Arc (rad) smoothing removed.")
      .def_readonly("planning_time", &PlanAttempt::planning_time, "Seconds in the planner.")
      .def_readonly("tree_size", &PlanAttempt::tree_size, "Vertices in the planner's trees.")
      .def_readonly("params", &PlanAttempt::params, "Every planner parameter as used.")
      .def_readonly("cost_history", &PlanAttempt::cost_history,
                    "ZPM-RRT*: (seconds into planning, arc of the best path) at each improvement.")
      .def_readonly("goal", &PlanAttempt::goal, "The shape the path ends on (the goal, or where it landed on the task).")
      .def_readonly("landings", &PlanAttempt::landings, "Landings on the task's region tried (ZPM-RRT, exact mode).");
  m.def(
      "plan_once",
      [](MapPtr model, WorldPtr world, const Eigen::VectorXd& goal, const RowMatrix& starts,
         const std::string& planner, const std::map<std::string, std::string>& params, std::uint32_t seed,
         double time_limit, const std::optional<std::shared_ptr<const TaskMap>>& task) {
        // Ctrl-C: the planner polls this; every 20 ms it takes the GIL and lets
        // Python run its signal handlers. A KeyboardInterrupt stops the planner
        // and is re-raised once the GIL is back.
        bool interrupted = false;
        auto last_check = std::chrono::steady_clock::now();
        const auto interrupt = [&] {
          const auto now = std::chrono::steady_clock::now();
          if (interrupted || now - last_check < std::chrono::milliseconds(20)) return interrupted;
          last_check = now;
          py::gil_scoped_acquire gil;
          interrupted = PyErr_CheckSignals() != 0;
          return interrupted;
        };
        PlanRequest request{model, world, goal, task.value_or(nullptr), starts, planner, params, seed, time_limit, 0.0,
                            interrupt};
        PlanAttempt outcome;
        {
          py::gil_scoped_release release;
          outcome = plan_once(request);
        }
        if (interrupted) throw py::error_already_set();
        return outcome;
      },
      py::arg("model"), py::arg("world"), py::arg("goal"), py::arg("starts"), py::arg("planner"), py::arg("params"),
      py::arg("seed"), py::arg("time_limit"), py::arg("task") = std::nullopt,
      "One planning attempt from any row of starts to goal (empty with a task: a shape on its region); ValueError "
      "names a bad argument or parameter.");

  py::class_<SteeredPath>(m, "SteeredPath", "One extension of ZPM steering.")
      .def_readonly("states", &SteeredPath::states, "(k, n_joints) from the start shape, one row per step.")
      .def_property_readonly(
          "stop", [](const SteeredPath& s) { return std::string(to_string(s.result.stop)); }, "Why steering stopped.")
      .def_property_readonly(
          "arc_length", [](const SteeredPath& s) { return s.result.arc_length; }, "Arc length travelled (rad).");
  // ZPM steering's settings, with their defaults, ranges and meanings from the core.
  py::class_<SteeringSettings> steering(m, "SteeringSettings",
                                        "Settings of ZPM steering (zpm/manifold/zpm_steering.hpp).");
  steering.def(py::init<>(), "The defaults.")
      .def("check", &SteeringSettings::check, "Raises ValueError naming the first setting outside its range.");
  steering.attr("RANGES") = py::dict();
  const auto steering_setting = [&](const char* name, auto member, const ParameterRange& range, const char* meaning) {
    bind_setting(steering, name, member, range, meaning);
  };
  steering_setting("dt", &SteeringSettings::dt, kStepSizeRange, "Step length in joint space (rad).");
  steering_setting("max_arc", &SteeringSettings::max_arc, kMaxArcRange, "Cap on one extension's arc (rad).");
  steering_setting("max_iterations", &SteeringSettings::max_iterations, SteeringSettings::kMaxIterations,
                   "Fixed-point iterations allowed per step.");
  steering_setting("residual_tolerance", &SteeringSettings::residual_tolerance, SteeringSettings::kResidualTolerance,
                   "Relative residual ``|S_mean d| / |d|`` at which a step is accepted.");
  steering_setting("rank_tolerance", &SteeringSettings::rank_tolerance, kRankToleranceRange,
                   "Relative singular-value tolerance of P's rank.");
  m.def(
      "steer",
      [](MapPtr model, WorldPtr world, const Eigen::VectorXd& start, const Eigen::VectorXd& target,
         const SteeringSettings& settings, double tolerance) {
        py::gil_scoped_release release;
        return steer(model, world.get(), start, target, settings, tolerance);
      },
      py::arg("model"), py::arg("world").none(true), py::arg("start"), py::arg("target"), py::arg("settings"),
      py::arg("tolerance"), "Steers start towards target along the ZPM; world may be None; settings are checked.");

  m.def(
      "land_on_task",
      [](MapPtr model, std::shared_ptr<const TaskMap> task, WorldPtr world, const Eigen::VectorXd& from, const SteeringSettings& settings) {
        TaskLandingPath landing;
        {
          py::gil_scoped_release release;
          landing = land_on_task(std::move(model), std::move(task), world.get(), from, settings);
        }
        return py::make_tuple(landing.states, to_string(landing.result.stop), landing.error);
      },
      py::arg("model"), py::arg("task"), py::arg("world").none(true), py::arg("start"), py::arg("settings"),
      "(states, stop, error): horizontal steering from start onto the task's region; world may be None.");
  m.def(
      "task_reach",
      [](MapPtr model, std::shared_ptr<const TaskMap> task, const Eigen::VectorXd& q, double rank_tolerance) {
        SteeringSettings settings;
        settings.rank_tolerance = rank_tolerance;
        return TaskLanding(std::move(model), std::move(task), settings).reach(q);
      },
      py::arg("model"), py::arg("task"), py::arg("q"), py::arg("rank_tolerance"),
      "Singular values (descending) of J N at q: the task's Jacobian on an orthonormal ZPM basis.");

  py::class_<ZpmConnection>(m, "ZpmConnection", "An exact ZPM connection's result.")
      .def_property_readonly(
          "status", [](const ZpmConnection& c) { return std::string(to_string(c.status)); }, "Why it stopped.")
      .def_property_readonly("connected", &ZpmConnection::connected, "On b within tolerance and valid throughout.")
      .def_readonly("path", &ZpmConnection::path, "(k, n_joints) from a; the last row within endpoint_error of b.")
      .def_readonly("arc_length", &ZpmConnection::arc_length, "Arc length of path (rad).")
      .def_readonly("endpoint_error", &ZpmConnection::endpoint_error, "``|last row - b|`` of the best curve (rad).")
      .def_readonly("iterations", &ZpmConnection::iterations, "Levenberg-Marquardt iterations over all guesses.")
      .def_readonly("guesses", &ZpmConnection::guesses, "Initial guesses tried.");
  // The connector's settings, with their defaults, ranges and meanings from the core.
  py::class_<ConnectorSettings> settings(m, "ConnectorSettings",
                                         "Settings of the exact ZPM connector (zpm/manifold/zpm_connector.hpp).");
  settings.def(py::init<>(), "The defaults.")
      .def("check", &ConnectorSettings::check, "Raises ValueError naming the first setting outside its range.")
      .def_static("planner_joins", &ConnectorSettings::planner_joins,
                  "The profile ZPM-RRT joins its trees with: one guess, 16 steps, the validity check at iteration 4, "
                  "no brackets' loop.");
  settings.attr("RANGES") = py::dict();
  const auto setting = [&](const char* name, auto member, const ParameterRange& range, const char* meaning) {
    bind_setting(settings, name, member, range, meaning);
  };
  setting("modes", &ConnectorSettings::modes, ConnectorSettings::kModes, "Cosine modes per joint.");
  setting("steps", &ConnectorSettings::steps, ConnectorSettings::kSteps, "Zero-perturbation steps while solving.");
  setting("max_step", &ConnectorSettings::max_step, ConnectorSettings::kMaxStep,
          "Longest step of a returned curve (rad); a converged curve with a longer one is solved again finer.");
  setting("max_iterations", &ConnectorSettings::max_iterations, ConnectorSettings::kMaxIterations,
          "Levenberg-Marquardt iterations per initial guess.");
  setting("guesses", &ConnectorSettings::guesses, ConnectorSettings::kGuesses,
          "Initial guesses: the chord first, then random cosine modes.");
  setting("spread", &ConnectorSettings::spread, ConnectorSettings::kSpread,
          "Standard deviation of the later guesses' random modes (rad).");
  setting("tolerance", &ConnectorSettings::tolerance, ConnectorSettings::kTolerance,
          "Endpoint error at which a solve has converged (rad).");
  setting("max_arc", &ConnectorSettings::max_arc, ConnectorSettings::kMaxArc, "Longer curves are refused (rad).");
  setting("step_iterations", &ConnectorSettings::step_iterations, ConnectorSettings::kStepIterations,
          "Fixed-point iterations allowed per zero-perturbation step.");
  setting("step_residual", &ConnectorSettings::step_residual, ConnectorSettings::kStepResidual,
          "Relative residual ``|S_mean d| / |d|`` at which a step of a returned curve is accepted "
          "(trial curves far from b are solved more loosely).");
  setting("rank_tolerance", &ConnectorSettings::rank_tolerance, kRankToleranceRange,
          "Relative singular-value tolerance of P's rank.");
  setting("check_iteration", &ConnectorSettings::check_iteration, ConnectorSettings::kCheckIteration,
          "Iteration at which the coarse curve is checked for validity (0: never).");
  setting("check_error", &ConnectorSettings::check_error, ConnectorSettings::kCheckError,
          "Endpoint error (rad) below which the coarse curve is checked once (0: never).");
  settings.def_readwrite("bracket_guess", &ConnectorSettings::bracket_guess,
                         "Whether the first guess adds the loop the first brackets price for the chord's vertical "
                         "part (with at least 3 modes).");
  m.def(
      "connect",
      [](MapPtr model, WorldPtr world, const Eigen::VectorXd& a, const Eigen::VectorXd& b,
         const ConnectorSettings& settings, std::uint32_t seed) {
        py::gil_scoped_release release;
        ZpmConnector connector(model, settings, seed);
        std::unique_ptr<ShapeValidity::Scratch> query;
        return connector.connect(a, b, motion_check(world, query));
      },
      py::arg("model"), py::arg("world").none(true), py::arg("a"), py::arg("b"), py::arg("settings"), py::arg("seed"),
      "Joins a to b on the ZPM by shooting; world may be None; settings are checked.");
}

}  // namespace zpm::bindings
