// pybind11 bindings: zpm._core. Thin by design: argument checking with
// messages that name the argument lives in the Python package, numerics in
// the C++ library; here each call only allocates the per-call scratch and
// forwards. C++ std::invalid_argument surfaces as ValueError.
#include <pybind11/eigen.h>
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <chrono>
#include <memory>

#include "zpm/base_integration.hpp"
#include "zpm/chain.hpp"
#include "zpm/collision_world.hpp"
#include "zpm/connection.hpp"
#include "zpm/null_space.hpp"
#include "zpm/planning.hpp"
#include "zpm/scenario.hpp"
#include "zpm/zpm_connector.hpp"
#include "zpm/zpm_steering.hpp"

#include <ompl/util/Console.h>

namespace py = pybind11;
using namespace zpm;

namespace {

using Model = PerturbationModel;
using ModelPtr = std::shared_ptr<Model>;

Eigen::Matrix3Xd evaluate(const Model& model, const Eigen::VectorXd& theta) {
  ChainState state(model.chain());
  Eigen::Matrix3Xd p(3, model.chain().n_joints());
  model.perturbation_map(theta, state, p);
  return p;
}

Eigen::MatrixXd selected_rows(const Model& model, const Eigen::VectorXd& theta) {
  Eigen::MatrixXd rows(model.n_selected(), model.chain().n_joints());
  model.select_rows(evaluate(model, theta), rows);
  return rows;
}

ChainState kinematics(const Chain& chain, const Eigen::VectorXd& theta) {
  ChainState state(chain);
  forward_kinematics(chain, theta, state);
  return state;
}

}  // namespace

PYBIND11_MODULE(_core, m) {
  m.doc() = "zpm compiled core (use the zpm package, not this module)";
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);  // OMPL's per-solve INFO lines would flood experiments
  m.attr("DEFAULT_RANK_TOLERANCE") = kDefaultRankTolerance;

  py::class_<Chain>(m, "Chain")
      .def(py::init<int, int, double>(), py::arg("n_links"), py::arg("base_link"), py::arg("link_length"))
      .def_readonly("n_links", &Chain::n_links)
      .def_readonly("base_link", &Chain::base_link)
      .def_readonly("link_length", &Chain::link_length)
      .def_property_readonly("n_joints", &Chain::n_joints)
      .def("link_poses",
           [](const Chain& c, const Eigen::VectorXd& theta) {
             return RowMatrix(kinematics(c, theta).link_poses.transpose());
           })
      .def("hand_positions",
           [](const Chain& c, const Eigen::VectorXd& theta) {
             return Eigen::Matrix2d(hand_positions(c, kinematics(c, theta)).transpose());
           })
      .def("hand_jacobian", [](const Chain& c, const Eigen::VectorXd& theta) {
        Eigen::Matrix<double, 4, Eigen::Dynamic> j(4, c.n_joints());
        hand_jacobian(c, kinematics(c, theta), j);
        return j;
      });

  py::class_<Model, ModelPtr>(m, "PerturbationModel")
      .def_property_readonly("chain", &Model::chain)
      .def_property_readonly("components", &Model::components)
      .def("perturbation_map", &evaluate, py::arg("theta"))
      .def("selected_rows", &selected_rows, py::arg("theta"))
      .def("perturbation_map_derivative",
           [](const Model& model, const Eigen::VectorXd& theta) {
             const int n = model.chain().n_joints();
             Eigen::MatrixXd d(3, n * n);
             perturbation_map_derivative(model, theta, d);
             return d;
           })
      .def("zpm_basis",
           [](const Model& model, const Eigen::VectorXd& theta, double tolerance) {
             Eigen::MatrixXd basis;
             const int rank = null_space_basis(selected_rows(model, theta), tolerance, basis);
             return py::make_tuple(basis, rank);
           })
      .def("project", [](const Model& model, const Eigen::VectorXd& theta, const Eigen::VectorXd& delta,
                         double tolerance) {
        NullSpaceProjector projector(model.chain().n_joints(), tolerance);
        Eigen::VectorXd out(delta.size());
        const int rank = projector.project(selected_rows(model, theta), delta, out);
        return py::make_tuple(out, rank, projector.used_fallback());
      });

  m.def("viscous_connection",
        [](const Chain& c, double k, unsigned components) -> ModelPtr {
          return std::make_shared<MetricConnection>(viscous_connection(c, k, components));
        });
  m.def("mechanical_connection",
        [](const Chain& c, double mass, double base_mass, double base_inertia, unsigned components) -> ModelPtr {
          return std::make_shared<MetricConnection>(mechanical_connection(c, mass, base_mass, base_inertia, components));
        });
  m.def("callback_connection", [](const Chain& c, py::function f, unsigned components) -> ModelPtr {
    // The callable may be reached from threads that released the GIL.
    auto call = [f = std::move(f)](const Eigen::VectorXd& theta, Eigen::Matrix3Xd& p) {
      py::gil_scoped_acquire gil;
      p = f(theta).cast<Eigen::Matrix3Xd>();
    };
    return std::make_shared<CallbackConnection>(c, std::move(call), components);
  });

  m.def("integrate_base",
        [](const Model& model, const Eigen::Ref<const RowMatrix>& path, const Eigen::Vector3d& start,
           double max_step) { return integrate_base(model, path, start, max_step); },
        py::call_guard<py::gil_scoped_release>());

  py::class_<CollisionWorld, std::shared_ptr<CollisionWorld>>(m, "CollisionWorld")
      .def(py::init<const Chain&, const Eigen::Ref<const RowMatrix>&, double, const Eigen::Ref<const RowMatrix>&,
                    const Eigen::Vector3d&>())
      .def_property_readonly("obstacles_in_base", &CollisionWorld::obstacles_in_base)
      .def("is_valid",
           [](const CollisionWorld& w, const Eigen::VectorXd& theta) {
             CollisionWorld::Query q(w);
             return w.is_valid(theta, q);
           })
      .def("clearance",
           [](const CollisionWorld& w, const Eigen::VectorXd& theta) {
             CollisionWorld::Query q(w);
             return w.clearance(theta, q);
           })
      .def("is_motion_valid", [](const CollisionWorld& w, const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
        CollisionWorld::Query q(w);
        return w.is_motion_valid(a, b, q);
      });

  py::class_<PlanOutcome>(m, "PlanOutcome")
      .def_readonly("solved", &PlanOutcome::solved)
      .def_readonly("status", &PlanOutcome::status)
      .def_readonly("path", &PlanOutcome::path)
      .def_readonly("start_index", &PlanOutcome::start_index)
      .def_readonly("zpm_entry", &PlanOutcome::zpm_entry)
      .def_readonly("exact", &PlanOutcome::exact)
      .def_readonly("smoothing_reduction", &PlanOutcome::smoothing_reduction)
      .def_readonly("planning_time", &PlanOutcome::planning_time)
      .def_readonly("tree_size", &PlanOutcome::tree_size)
      .def_readonly("params", &PlanOutcome::params);
  m.attr("PLANNERS") = planner_names();
  m.def(
      "plan_once",
      [](ModelPtr model, std::shared_ptr<CollisionWorld> world, const Eigen::VectorXd& goal, const RowMatrix& starts,
         const std::string& planner, const std::map<std::string, std::string>& params, std::uint32_t seed,
         double time_limit, double resolution) {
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
        PlanRequest request{model, world, goal, starts, planner, params, seed, time_limit, resolution, interrupt};
        PlanOutcome outcome;
        {
          py::gil_scoped_release release;
          outcome = plan_once(request);
        }
        if (interrupted) throw py::error_already_set();
        return outcome;
      });
  m.def("steer", [](ModelPtr model, std::shared_ptr<CollisionWorld> world, const Eigen::VectorXd& from,
                    const Eigen::VectorXd& target, double dt, double max_arc, double tolerance) {
    SteeringSettings settings;
    settings.dt = dt;
    settings.max_arc = max_arc;
    const SteeredPath steered = [&] {
      py::gil_scoped_release release;
      return steer(model, world.get(), from, target, settings, tolerance);
    }();
    return py::make_tuple(steered.states, to_string(steered.result.stop), steered.result.arc_length);
  });
  py::class_<Connection>(m, "Connection")
      .def_property_readonly("status", [](const Connection& c) { return std::string(to_string(c.status)); })
      .def_property_readonly("connected", &Connection::connected)
      .def_readonly("path", &Connection::path)
      .def_readonly("arc_length", &Connection::arc_length)
      .def_readonly("endpoint_error", &Connection::endpoint_error)
      .def_readonly("iterations", &Connection::iterations)
      .def_readonly("guesses", &Connection::guesses);
  m.def(
      "connect",
      [](ModelPtr model, std::shared_ptr<CollisionWorld> world, const Eigen::VectorXd& a, const Eigen::VectorXd& b,
         int modes, int steps, double max_step, int max_iterations, int guesses, double spread, double tolerance,
         double max_arc, std::uint32_t seed) {
        ConnectorSettings settings;
        settings.modes = modes;
        settings.steps = steps;
        settings.max_step = max_step;
        settings.max_iterations = max_iterations;
        settings.guesses = guesses;
        settings.spread = spread;
        settings.tolerance = tolerance;
        settings.max_arc = max_arc;
        py::gil_scoped_release release;
        ZpmConnector connector(model, settings, seed);
        std::unique_ptr<CollisionWorld::Query> query;
        if (world) query = std::make_unique<CollisionWorld::Query>(*world);
        ZpmConnector::MotionCheck valid;
        if (world)
          valid = [&](const Eigen::VectorXd& from, const Eigen::VectorXd& to) {
            return world->is_motion_valid(from, to, *query);
          };
        return connector.connect(a, b, valid);
      },
      py::arg("model"), py::arg("world"), py::arg("a"), py::arg("b"), py::arg("modes"), py::arg("steps"),
      py::arg("max_step"), py::arg("max_iterations"), py::arg("guesses"), py::arg("spread"), py::arg("tolerance"),
      py::arg("max_arc"), py::arg("seed"));
  m.def("u_shapes", &u_shapes);
  m.def("load_emplacement", [](const std::string& path, int n_obstacles) {
    const Scenario scene = load_emplacement(path, n_obstacles);
    const Chain& chain = scene.model->chain();
    py::dict out;
    out["name"] = scene.name;
    out["n_links"] = chain.n_links;
    out["base_link"] = chain.base_link;
    out["drag_ratio"] = scene.drag_ratio;
    out["goal"] = scene.goal;
    out["starts"] = scene.starts;
    out["obstacles"] = scene.obstacles;
    out["link_radius"] = scene.link_radius;
    out["joint_limits"] = scene.joint_limits;
    return out;
  });
}
