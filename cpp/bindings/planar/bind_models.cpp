// Chains, perturbation models and base integration.
#include <pybind11/eigen.h>
#include <pybind11/functional.h>
#include <pybind11/stl.h>

#include "arrays.hpp"
#include "bindings.hpp"
#include "zpm/manifold/brackets.hpp"
#include "zpm/manifold/zpm_singularity.hpp"
#include "zpm/math/null_space.hpp"
#include "zpm/manifold/base_integration.hpp"
#include "zpm/planar/chain.hpp"
#include "zpm/planar/perturbation_model.hpp"

namespace zpm::bindings {

namespace {

using Model = PerturbationModel;
using ModelPtr = std::shared_ptr<Model>;

// Scratch for one call on a model: the kinematic state and P, sized for the model.
struct Scratch {
  explicit Scratch(const Model& model) : state(model.chain()), p(3, model.chain().n_joints()) {}
  bool fits(const Model& model) const { return state.link_poses.cols() == model.chain().n_links; }
  ChainData state;
  Eigen::Matrix3Xd p;
};

// The calling thread's scratch, kept between calls so that a call from Python
// allocates only its result. A call made while it is in use (a CustomChain's
// callback evaluating another model) gets scratch of its own.
class ScratchLease {
 public:
  explicit ScratchLease(const Model& model) {
    thread_local std::unique_ptr<Scratch> kept;
    thread_local bool busy = false;
    if (busy) {
      own_ = std::make_unique<Scratch>(model);
      scratch_ = own_.get();
      return;
    }
    if (!kept || !kept->fits(model)) kept = std::make_unique<Scratch>(model);
    scratch_ = kept.get();
    busy_ = &busy;
    busy = true;
  }
  ~ScratchLease() {
    if (busy_) *busy_ = false;
  }
  ScratchLease(const ScratchLease&) = delete;
  ScratchLease& operator=(const ScratchLease&) = delete;
  Scratch& operator*() { return *scratch_; }

 private:
  std::unique_ptr<Scratch> own_;
  Scratch* scratch_ = nullptr;
  bool* busy_ = nullptr;
};

ChainData kinematics(const Chain& chain, const py::handle& theta_in) {
  const DoubleArray theta = as_double_array(theta_in, "theta");
  ChainData state(chain);
  forward_kinematics(chain, vector_arg(theta, "theta", chain.n_joints()), state);
  return state;
}

// P(theta) for one shape (n,) -> (3, n), or for a batch (k, n) -> (k, 3, n).
DoubleArray perturbation_map(const Model& model, const py::handle& theta_in) {
  const DoubleArray theta = as_double_array(theta_in, "theta");
  ScratchLease lease(model);
  Scratch& scratch = *lease;
  return map_shapes(theta, "theta", 3, model.chain().n_joints(), [&](const ConstVectorMap& shape, auto& out) {
    model.perturbation_map(shape, scratch.state, scratch.p);
    out = scratch.p;
  });
}

// The selected rows of map's P at the shape q (argument `name`).
Eigen::MatrixXd selected_rows_at(const PerturbationMap& map, const py::handle& q_in, const char* name) {
  const DoubleArray q = as_double_array(q_in, name);
  const ConstVectorMap shape = vector_arg(q, name, map.n_joints());
  const std::unique_ptr<PerturbationMap::Scratch> scratch = map.make_scratch();
  Eigen::MatrixXd rows(map.n_selected(), map.n_joints());
  map.selected_rows(shape, *scratch, rows);
  return rows;
}

}  // namespace

void bind_models(py::module_& m) {
  m.attr("DEFAULT_RANK_TOLERANCE") = kDefaultRankTolerance;
  m.attr("RANK_TOLERANCE_RANGE") = py::make_tuple(kRankToleranceRange.low, kRankToleranceRange.high);

  py::class_<Chain>(m, "Chain", "A planar serial chain: n_links links of equal length, the base frame on base_link.")
      .def(py::init<int, int, double>(), py::arg("n_links"), py::arg("base_link"), py::arg("link_length"),
           "Raises ValueError unless n_links >= 2, 0 <= base_link < n_links and link_length > 0.")
      .def_readonly("n_links", &Chain::n_links, "Number of links.")
      .def_readonly("base_link", &Chain::base_link, "Index of the link that carries the base frame.")
      .def_readonly("link_length", &Chain::link_length, "Length of every link.")
      .def_property_readonly("n_joints", &Chain::n_joints, "Number of joints, n_links - 1.")
      .def(
          "link_poses",
          [](const Chain& c, const py::handle& theta) { return RowMatrix(kinematics(c, theta).link_poses.transpose()); },
          py::arg("theta"), "Link centres and orientations (x, y, angle) in the base frame, shape (n_links, 3).")
      .def(
          "hand_positions",
          [](const Chain& c, const py::handle& theta) {
            return Eigen::Matrix2d(hand_positions(c, kinematics(c, theta)).transpose());
          },
          py::arg("theta"), "Free ends of link 0 (row 0) and of the last link (row 1), base frame, shape (2, 2).")
      .def(
          "hand_jacobian",
          [](const Chain& c, const py::handle& theta) {
            Eigen::Matrix<double, 4, Eigen::Dynamic> j(4, c.n_joints());
            hand_jacobian(c, kinematics(c, theta), j);
            return j;
          },
          py::arg("theta"), "d(hands)/d(theta) with the base fixed, shape (4, n_joints): rows left x, y, right x, y.");

  py::class_<BracketCurvature>(m, "BracketCurvature", "The ZPM's first brackets at a shape.")
      .def_readonly("missing", &BracketCurvature::missing, "Rank of the selected rows: directions the ZPM lacks.")
      .def_readonly("rank", &BracketCurvature::rank, "Rank of the brackets' vertical parts.")
      .def_readonly("basis", &BracketCurvature::basis, "Orthonormal ZPM basis N (n, k).")
      .def_readonly("vertical", &BracketCurvature::vertical, "F (n, k (k - 1) / 2), pairs (0,1), (0,2), ...")
      .def_readonly("singular_values", &BracketCurvature::singular_values, "Of F, descending.");
  py::class_<ZpmDistance>(m, "ZpmDistance", "A sub-Riemannian distance estimate.")
      .def_readonly("horizontal", &ZpmDistance::horizontal, "``|N N^T (b - a)|`` (rad).")
      .def_readonly("vertical", &ZpmDistance::vertical, "``|S+ S (b - a)|`` (rad).")
      .def_readonly("loop", &ZpmDistance::loop, "Length of a loop closing the vertical gap (rad; inf if unreached).")
      .def_property_readonly("total", &ZpmDistance::total, "horizontal + loop (rad).");

  py::class_<PerturbationMap, std::shared_ptr<PerturbationMap>>(
      m, "PerturbationMap", "What planning needs of a floating-base system: P(q)'s rows that count, of any base.")
      .def_property_readonly("n_joints", &PerturbationMap::n_joints, "Joints.")
      .def_property_readonly("n_rows", &PerturbationMap::n_rows, "Rows of P: the base's dimension (3 or 6).")
      .def_property_readonly("n_selected", &PerturbationMap::n_selected, "Rows that count as perturbation.")
      .def_property_readonly("components", &PerturbationMap::components,
                             "Bit mask of the rows that count: planar 1 x, 2 y, 4 psi; spatial 1 v_x .. 32 omega_z.")
      .def(
          "base_displacement",
          [](const PerturbationMap& map, const py::handle& path_in) {
            const DoubleArray path = as_double_array(path_in, "path");
            const ConstRowMap rows = matrix_arg(path, "path", map.n_joints(), 1);
            py::gil_scoped_release release;
            return map.base_displacement(rows);
          },
          py::arg("path"), "Size of the base's motion along the joint path (k, n): translation in the model's length "
          "scale plus rotation (rad).")
      .def(
          "zpm_basis",
          [](const PerturbationMap& map, const py::handle& q, double rank_tolerance) {
            Eigen::MatrixXd basis;
            null_space_basis(selected_rows_at(map, q, "theta"), rank_tolerance, basis);
            return basis;
          },
          py::arg("theta"), py::arg("rank_tolerance"), "Orthonormal basis of the ZPM at theta (JacobiSVD).")
      .def(
          "zpm_rank",
          [](const PerturbationMap& map, const py::handle& q, double rank_tolerance) {
            Eigen::MatrixXd basis;
            return null_space_basis(selected_rows_at(map, q, "theta"), rank_tolerance, basis);
          },
          py::arg("theta"), py::arg("rank_tolerance"), "Numerical rank of the selected rows of P at theta.")
      .def(
          "isolated_on_zpm",
          [](const PerturbationMap& map, const py::handle& q_in, double rank_tolerance) {
            const DoubleArray q = as_double_array(q_in, "theta");
            return isolated_on_zpm(map, vector_arg(q, "theta", map.n_joints()), rank_tolerance);
          },
          py::arg("theta"), py::arg("rank_tolerance"), "Whether no zero-perturbation motion reaches theta.")
      .def(
          "project_onto_zpm",
          [](const PerturbationMap& map, const py::handle& q, const py::handle& delta_in, double rank_tolerance) {
            const int n = map.n_joints();
            const Eigen::MatrixXd rows = selected_rows_at(map, q, "theta");
            const DoubleArray delta = as_double_array(delta_in, "delta");
            DoubleArray out = new_array({n});
            Eigen::Map<Eigen::VectorXd> projected(out.mutable_data(), n);
            NullSpaceProjector(n, rank_tolerance).project(rows, vector_arg(delta, "delta", n), projected);
            return out;
          },
          py::arg("theta"), py::arg("delta"), py::arg("rank_tolerance"),
          "Orthogonal projection of delta onto the ZPM at theta, shape (n_joints,).")
      .def(
          "bracket_curvature",
          [](const PerturbationMap& map, const py::handle& q_in, double rank_tolerance) {
            const DoubleArray q = as_double_array(q_in, "theta");
            return bracket_curvature(map, vector_arg(q, "theta", map.n_joints()), rank_tolerance);
          },
          py::arg("theta"), py::arg("rank_tolerance"), "The ZPM's first brackets at theta (zpm/manifold/brackets.hpp).")
      .def(
          "zpm_distance",
          [](const PerturbationMap& map, const py::handle& a_in, const py::handle& b_in, double rank_tolerance) {
            const DoubleArray a = as_double_array(a_in, "a"), b = as_double_array(b_in, "b");
            return zpm_distance(map, vector_arg(a, "a", map.n_joints()), vector_arg(b, "b", map.n_joints()),
                                rank_tolerance);
          },
          py::arg("a"), py::arg("b"), py::arg("rank_tolerance"),
          "Sub-Riemannian distance estimate from a to b (zpm/manifold/brackets.hpp).")
      .def(
          "time_selected_rows",
          [](const PerturbationMap& map, const py::handle& q_in, int calls, int batches) {
            const DoubleArray q = as_double_array(q_in, "theta");
            const auto theta = vector_arg(q, "theta", map.n_joints());
            py::gil_scoped_release release;
            return time_selected_rows(map, theta, calls, batches);
          },
          py::arg("theta"), py::arg("calls"), py::arg("batches"),
          "Median seconds per evaluation of P's selected rows at theta, in C++.");

  py::class_<Model, PerturbationMap, ModelPtr>(m, "PerturbationModel",
                              "A chain with its perturbation map P(theta): joint rates to base body velocity.")
      .def_property_readonly("chain", &Model::chain, "The chain.")
      .def_property_readonly(
          "parameters",
          [](const Model& model) {
            const auto* metric = dynamic_cast<const MetricModel*>(&model);
            return metric ? metric->parameters() : std::map<std::string, double>{};
          },
          "The physical constants a metric model was built from, by name (empty otherwise).")
      .def("perturbation_map", &perturbation_map, py::arg("theta"),
           "P(theta), shape (3, n_joints), for theta of shape (n_joints,); for (k, n_joints), shape (k, 3, n_joints).")
      .def(
          "perturbation_map_derivative",
          [](const Model& model, const py::handle& theta_in) {
            const int n = model.chain().n_joints();
            const DoubleArray theta = as_double_array(theta_in, "theta");
            Eigen::MatrixXd d(3, n * n);
            perturbation_map_derivative(model, vector_arg(theta, "theta", n), d);
            return d;
          },
          py::arg("theta"), "dP/dtheta as 3 x n^2: block j (columns j n .. j n + n - 1) is dP/dtheta_j.");

  m.def(
      "viscous_model",
      [](const Chain& chain, double drag_ratio, unsigned components) -> ModelPtr {
        return std::make_shared<MetricModel>(viscous_model(chain, drag_ratio, components));
      },
      py::arg("chain"), py::arg("drag_ratio"), py::arg("components"),
      "Resistive-force theory for slender links, drag ratio k: M = diag(l, k l, k l^3 / 12).");
  m.def(
      "mechanical_model",
      [](const Chain& chain, double link_mass, double base_mass, double base_inertia, unsigned components) -> ModelPtr {
        return std::make_shared<MetricModel>(
            mechanical_model(chain, link_mass, base_mass, base_inertia, components));
      },
      py::arg("chain"), py::arg("link_mass"), py::arg("base_mass"), py::arg("base_inertia"), py::arg("components"),
      "Zero total momentum of uniform rods, M = diag(m, m, m l^2 / 12); the base link's own mass and inertia.");
  m.def(
      "callback_model",
      [](const Chain& chain, py::function function, unsigned components) -> ModelPtr {
        // The callable may be reached from threads that released the GIL.
        auto call = [function = std::move(function)](const Eigen::VectorXd& theta, Eigen::Matrix3Xd& p) {
          py::gil_scoped_acquire gil;
          p = function(theta).cast<Eigen::Matrix3Xd>();
        };
        return std::make_shared<CallbackModel>(chain, std::move(call), components);
      },
      py::arg("chain"), py::arg("function"), py::arg("components"),
      "A map given as a Python callable theta -> (3, n_joints) array, called with the GIL.");

  m.def(
      "integrate_base",
      [](const Model& model, const py::handle& path_in, const Eigen::Vector3d& start, double max_step) {
        const DoubleArray path = as_double_array(path_in, "path");
        const ConstRowMap rows = matrix_arg(path, "path", model.chain().n_joints(), 1);
        py::gil_scoped_release release;
        return zpm::as_rows(integrate_base(model, rows, start, max_step));
      },
      py::arg("model"), py::arg("path"), py::arg("base_pose"), py::arg("max_step"),
      "World poses (x, y, psi) of the base along the piecewise-linear joint path (k, n_joints), shape (k, 3); "
      "fourth-order Magnus steps of at most max_step rad.");
}

}  // namespace zpm::bindings
