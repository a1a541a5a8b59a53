// What every control study of the finite element beam is made of (beamlqr/studies/): the
// actuator layout, the cost and the controller as values, the set-up BeamStudyOptions and the
// BeamStudy it builds, and the records the studies report (controller performance, responses,
// nodal gains, gain maps and their locality, the band trade-off).
//
// The layout, cost and controller classes are immutable values, like the C++ variants'
// alternatives: build a new one to change a setting. Wherever a spec takes one, the library's
// name of it ("point", "l2", "collocated") stands for its default.

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "beamlqr/studies/beam_study.hpp"
#include "beamlqr/studies/closed_loop_study.hpp"
#include "beamlqr/studies/gain_maps.hpp"
#include "beamlqr/studies/lqr_study.hpp"
#include "beamlqr/studies/nodal_gains.hpp"
#include "bindings.hpp"
#include "option_names.hpp"
#include "record_table.hpp"
#include "study_bindings_common.hpp"
#include "study_options.hpp"

namespace py = pybind11;
using namespace pybind11::literals;

namespace beamlqr::python {

py::array_t<double> array_of(const std::vector<double>& values) {
  py::array_t<double> array(static_cast<py::ssize_t>(values.size()));
  std::copy(values.begin(), values.end(), array.mutable_data());
  return array;
}

py::dict band_table(const std::vector<studies::BandedGainResult>& bands) {
  using studies::BandedGainResult;
  return RecordTable<BandedGainResult>(bands)
      .integer("half_width", [](const BandedGainResult& b) { return b.half_width; })
      .flag("stabilizing", [](const BandedGainResult& b) { return b.performance.stabilizing; })
      .real("J", [](const BandedGainResult& b) { return b.performance.J; })
      .real("cost_ratio", [](const BandedGainResult& b) { return b.cost_ratio; })
      .real("closed_loop_max_real",
            [](const BandedGainResult& b) { return b.performance.closed_loop_max_real; })
      .real("kept_fraction", [](const BandedGainResult& b) { return b.kept_fraction; })
      .real("displacement_banded_max_real",
            [](const BandedGainResult& b) { return b.displacement_banded_max_real; })
      .real("velocity_banded_max_real",
            [](const BandedGainResult& b) { return b.velocity_banded_max_real; })
      .real("displacement_banded_cost_ratio",
            [](const BandedGainResult& b) { return b.displacement_banded_cost_ratio; })
      .real("velocity_banded_cost_ratio",
            [](const BandedGainResult& b) { return b.velocity_banded_cost_ratio; })
      .dict();
}

namespace {

using studies::ActuatorLayout;
using studies::BandedLqrController;
using studies::BeamStudy;
using studies::BeamStudyOptions;
using studies::ClosedLoopResponse;
using studies::CollocatedController;
using studies::ControlField;
using studies::ControllerPerformance;
using studies::FieldCostSpec;
using studies::LocalitySummary;
using studies::LqrController;
using studies::ModalWeightCost;
using studies::NodalLoads;
using studies::PointForces;
using studies::ResponseOptions;
using studies::StudyController;
using studies::StudyCost;

std::string repr_of(double value) { return py::repr(py::float_(value)).cast<std::string>(); }

std::string repr_of(const std::optional<double>& value) {
  return value ? repr_of(*value) : std::string("None");
}

void bind_layouts(py::module_& module) {
  py::class_<NodalLoads>(module, "NodalLoads",
                         "A force and a torque at every free node (paper Section 3.4.1): one "
                         "input per free DOF, L_u = I, inputs in N and N m. Its name is 'nodal'.")
      .def(py::init<>())
      .def_property_readonly(
          "name", [](const NodalLoads& l) { return std::string(to_string(ActuatorLayout(l))); })
      .def("__eq__", [](const NodalLoads&, const NodalLoads&) { return true; })
      .def("__repr__", [](const NodalLoads&) { return std::string("NodalLoads()"); });

  py::class_<ControlField>(module, "ControlField",
                           "A control field u(x) = sum_j u_j psi_j(x) in the Hermite basis, a "
                           "force per unit mass (m/s^2): nodal load M u. Its name is 'field'.")
      .def(py::init<>())
      .def_property_readonly(
          "name", [](const ControlField& l) { return std::string(to_string(ActuatorLayout(l))); })
      .def("__eq__", [](const ControlField&, const ControlField&) { return true; })
      .def("__repr__", [](const ControlField&) { return std::string("ControlField()"); });

  py::class_<PointForces>(module, "PointForces",
                          "Point forces at fractions of the length (paper Section 3.4.2: L/3, "
                          "L/2, 2L/3 by default), N; each strictly inside (0, 1), checked when a "
                          "study is built. Its name is 'point'.")
      .def(
          py::init([](std::vector<double> fractions) { return PointForces{std::move(fractions)}; }),
          "fractions"_a = PointForces{}.fractions)
      .def_readonly("fractions", &PointForces::fractions, "x / L of each force.")
      .def_property_readonly(
          "name", [](const PointForces& l) { return std::string(to_string(ActuatorLayout(l))); })
      .def("__eq__",
           [](const PointForces& a, const PointForces& b) { return a.fractions == b.fractions; })
      .def("__repr__", [](const PointForces& l) {
        return "PointForces(" + py::repr(py::cast(l.fractions)).cast<std::string>() + ")";
      });
}

void bind_costs(py::module_& module) {
  py::class_<ModalWeightCost>(
      module, "ModalWeightCost",
      "The paper's cost (eqs. 43, 45): Q = diag(I, w I) on the modal coordinates x = (q_m, "
      "q_m') and R = r I. velocity_weight w and input_weight r: None for the layout's (0.01; "
      "point forces 0.1); normalization of the modes: 'mass' or 'unit-max'. "
      "Its name is 'paper'.")
      .def(py::init([](std::optional<double> velocity_weight, std::optional<double> input_weight,
                       const std::string& normalization) {
             return ModalWeightCost{velocity_weight, input_weight,
                                    mode_normalization_argument(normalization)};
           }),
           py::kw_only(), "velocity_weight"_a = py::none(), "input_weight"_a = py::none(),
           "normalization"_a = to_string(ModalWeightCost{}.normalization))
      .def_readonly("velocity_weight", &ModalWeightCost::velocity_weight, "w, or None.")
      .def_readonly("input_weight", &ModalWeightCost::input_weight, "r, or None.")
      .def_property_readonly(
          "normalization",
          [](const ModalWeightCost& c) { return std::string(to_string(c.normalization)); },
          "'mass' or 'unit-max'.")
      .def_property_readonly(
          "name", [](const ModalWeightCost& c) { return std::string(to_string(StudyCost(c))); })
      .def("__eq__",
           [](const ModalWeightCost& a, const ModalWeightCost& b) {
             return a.velocity_weight == b.velocity_weight && a.input_weight == b.input_weight &&
                    a.normalization == b.normalization;
           })
      .def("__repr__", [](const ModalWeightCost& c) {
        return "ModalWeightCost(velocity_weight=" + repr_of(c.velocity_weight) +
               ", input_weight=" + repr_of(c.input_weight) + ", normalization='" +
               to_string(c.normalization) + "')";
      });

  const FieldCostSpec field_defaults;
  py::class_<FieldCostSpec>(
      module, "FieldCostSpec",
      "A cost on the fields w, w_t, u discretised consistently on the Hermite basis: kind 'l2' "
      "(rho A (a w^2 + b w_t^2 + c u^2)) or 'energy' (a EI w_xx^2 + b rho A w_t^2 + c rho A "
      "u^2), weights a = displacement_weight, b = velocity_weight, c = control_weight (the "
      "paper's numbers 1, 0.01, 0.01 by default; checked when a study is built). Its name is "
      "the kind's. Needs nodal loads or a control field (not point forces).")
      .def(py::init([](const std::string& kind, double displacement_weight, double velocity_weight,
                       double control_weight) {
             FieldCostSpec spec;
             spec.kind = parse_field("kind", kind, &fem::parse_field_cost);
             spec.weights = {displacement_weight, velocity_weight, control_weight};
             return spec;
           }),
           py::kw_only(), "kind"_a = fem::to_string(field_defaults.kind),
           "displacement_weight"_a = field_defaults.weights.displacement,
           "velocity_weight"_a = field_defaults.weights.velocity,
           "control_weight"_a = field_defaults.weights.control)
      .def_property_readonly(
          "kind", [](const FieldCostSpec& c) { return std::string(fem::to_string(c.kind)); },
          "'l2' or 'energy'.")
      .def_property_readonly(
          "displacement_weight", [](const FieldCostSpec& c) { return c.weights.displacement; },
          "a.")
      .def_property_readonly(
          "velocity_weight", [](const FieldCostSpec& c) { return c.weights.velocity; }, "b.")
      .def_property_readonly(
          "control_weight", [](const FieldCostSpec& c) { return c.weights.control; }, "c.")
      .def_property_readonly(
          "name", [](const FieldCostSpec& c) { return std::string(to_string(StudyCost(c))); })
      .def("__eq__",
           [](const FieldCostSpec& a, const FieldCostSpec& b) {
             return a.kind == b.kind && a.weights.displacement == b.weights.displacement &&
                    a.weights.velocity == b.weights.velocity &&
                    a.weights.control == b.weights.control;
           })
      .def("__repr__", [](const FieldCostSpec& c) {
        return std::string("FieldCostSpec(kind='") + fem::to_string(c.kind) +
               "', displacement_weight=" + repr_of(c.weights.displacement) +
               ", velocity_weight=" + repr_of(c.weights.velocity) +
               ", control_weight=" + repr_of(c.weights.control) + ")";
      });
}

void bind_controllers(py::module_& module) {
  py::class_<LqrController>(module, "LqrController",
                            "The optimal state feedback u = -F x. Its name is 'lqr'.")
      .def(py::init<>())
      .def_property_readonly(
          "name", [](const LqrController& c) { return std::string(to_string(StudyController(c))); })
      .def("__eq__", [](const LqrController&, const LqrController&) { return true; })
      .def("__repr__", [](const LqrController&) { return std::string("LqrController()"); });

  const CollocatedController collocated;
  py::class_<CollocatedController>(
      module, "CollocatedController",
      "The collocated velocity feedback u_i = -g_i dw/dt(x_i) inheriting the LQR's nodal "
      "velocity gains (paper Section 3.4.3), and the best single scale of it over a "
      "logarithmic grid of grid_points in [min_scale, max_scale] refined by golden section. "
      "Its name is 'collocated'.")
      .def(py::init([](double min_scale, double max_scale, int grid_points) {
             return CollocatedController{min_scale, max_scale, grid_points};
           }),
           py::kw_only(), "min_scale"_a = collocated.min_scale,
           "max_scale"_a = collocated.max_scale, "grid_points"_a = collocated.grid_points)
      .def_readonly("min_scale", &CollocatedController::min_scale)
      .def_readonly("max_scale", &CollocatedController::max_scale)
      .def_readonly("grid_points", &CollocatedController::grid_points)
      .def_property_readonly(
          "name",
          [](const CollocatedController& c) { return std::string(to_string(StudyController(c))); })
      .def("__eq__",
           [](const CollocatedController& a, const CollocatedController& b) {
             return a.min_scale == b.min_scale && a.max_scale == b.max_scale &&
                    a.grid_points == b.grid_points;
           })
      .def("__repr__", [](const CollocatedController& c) {
        return "CollocatedController(min_scale=" + repr_of(c.min_scale) +
               ", max_scale=" + repr_of(c.max_scale) +
               ", grid_points=" + std::to_string(c.grid_points) + ")";
      });

  py::class_<BandedLqrController>(
      module, "BandedLqrController",
      "The LQR with its nodal gains truncated to a band of half_width nodes (>= 0). Its name "
      "is 'banded'.")
      .def(py::init([](int half_width) { return BandedLqrController{half_width}; }),
           "half_width"_a = BandedLqrController{}.half_width)
      .def_readonly("half_width", &BandedLqrController::half_width)
      .def_property_readonly(
          "name",
          [](const BandedLqrController& c) { return std::string(to_string(StudyController(c))); })
      .def("__eq__", [](const BandedLqrController& a,
                        const BandedLqrController& b) { return a.half_width == b.half_width; })
      .def("__repr__", [](const BandedLqrController& c) {
        return "BandedLqrController(" + std::to_string(c.half_width) + ")";
      });
}

constexpr const char* kBeamStudyOptionsDoc =
    R"doc(The set-up of a control study of the finite element beam (defaults: Section 3.4.1).

parameters: the beam (Table 1, 50 elements); boundary_condition: 'clamped-clamped',
'clamped-free' or 'pinned-pinned'; layout: NodalLoads(), ControlField() or PointForces(...)
(or 'nodal', 'field', 'point'); cost: ModalWeightCost(...) or FieldCostSpec(...) (or 'paper',
'l2', 'energy'); damping: None (the parameters' constant modal ratio) or a DampingModel,
which needs parameters.damping_ratio = 0. Checked by make_beam_study and the runs.)doc";

void bind_setup(py::module_& module) {
  const ResponseOptions response;
  py::class_<ResponseOptions>(module, "ResponseOptions",
                              "The simulated response: horizon_s (s), samples uniform on [0, "
                              "horizon], settling_fraction of the initial energy.")
      .def(py::init([](double horizon_s, int samples, double settling_fraction) {
             return ResponseOptions{horizon_s, samples, settling_fraction};
           }),
           py::kw_only(), "horizon_s"_a = response.horizon_s, "samples"_a = response.samples,
           "settling_fraction"_a = response.settling_fraction)
      .def_readwrite("horizon_s", &ResponseOptions::horizon_s)
      .def_readwrite("samples", &ResponseOptions::samples)
      .def_readwrite("settling_fraction", &ResponseOptions::settling_fraction);

  const BeamStudyOptions defaults;
  py::class_<BeamStudyOptions>(module, "BeamStudyOptions", kBeamStudyOptionsDoc)
      .def(py::init([](const fem::BeamParameters& parameters, const std::string& boundary_condition,
                       py::object layout, py::object cost, std::optional<DampingModel> damping) {
             BeamStudyOptions options;
             options.parameters = parameters;
             options.boundary_condition = parse_field("boundary_condition", boundary_condition,
                                                      &fem::parse_boundary_condition);
             options.layout = layout_argument(layout, "layout");
             options.cost = cost_argument(cost, "cost");
             options.damping = std::move(damping);
             return options;
           }),
           py::kw_only(), "parameters"_a = defaults.parameters,
           "boundary_condition"_a = fem::to_string(defaults.boundary_condition),
           "layout"_a = to_string(defaults.layout), "cost"_a = to_string(defaults.cost),
           "damping"_a = py::none())
      .def_readwrite("parameters", &BeamStudyOptions::parameters)
      .def_property(
          "boundary_condition",
          [](const BeamStudyOptions& o) {
            return std::string(fem::to_string(o.boundary_condition));
          },
          [](BeamStudyOptions& o, const std::string& text) {
            o.boundary_condition =
                parse_field("boundary_condition", text, &fem::parse_boundary_condition);
          })
      .def_property(
          "layout", [](const BeamStudyOptions& o) { return o.layout; },
          [](BeamStudyOptions& o, py::object value) {
            o.layout = layout_argument(value, "layout");
          },
          "NodalLoads, ControlField or PointForces (a name sets the default one).")
      .def_property(
          "cost", [](const BeamStudyOptions& o) { return o.cost; },
          [](BeamStudyOptions& o, py::object value) { o.cost = cost_argument(value, "cost"); },
          "ModalWeightCost or FieldCostSpec (a name sets the default one).")
      .def_readwrite("damping", &BeamStudyOptions::damping,
                     "None or a DampingModel (then parameters.damping_ratio must be 0).");

  py::class_<BeamStudy>(module, "BeamStudy",
                        "The beam with its supports, all its modes, L_u of the layout and the "
                        "modal LQR problem: what every analysis of a study reads.")
      .def_readonly("model", &BeamStudy::model)
      .def_readonly("modal", &BeamStudy::modal, "Every mode (Phi square).")
      .def_readonly("layout", &BeamStudy::layout)
      .def_readonly("cost", &BeamStudy::cost)
      .def_readonly("nodal_input", &BeamStudy::nodal_input, "L_u, free DOFs x inputs.")
      .def_readonly("actuator_positions_m", &BeamStudy::actuator_positions_m,
                    "Point force positions, m (empty otherwise).")
      .def_readonly("problem", &BeamStudy::problem, "Modal A, B, Q, R and x0.");

  module.def(
      "make_beam_study",
      [](const BeamStudyOptions& options) {
        const BeamStudyOptions copy = options;
        const py::gil_scoped_release release;
        return studies::make_beam_study(copy);
      },
      "Builds the study: the beam with its supports, all modes, L_u of the layout, the modal "
      "state space, the cost on x = (q_m, q_m') and the inputs (ModalWeightCost: Q = diag(I, "
      "w I), R = r I; FieldCostSpec: the consistent Q, and R = c M on a control field or c "
      "M^-1 on nodal loads), and x0 = first min(15, m) modal displacements 1e-5.\n\nRaises "
      "ValueError on invalid parameters, a damping model beside a nonzero damping_ratio, a "
      "weight that is not finite and positive, a point force not strictly inside the beam, or "
      "a field cost of point forces.",
      "options"_a = defaults);
}

void bind_records(py::module_& module) {
  py::class_<ControllerPerformance>(module, "ControllerPerformance",
                                    "A static gain u = -F x from the study's x0.")
      .def_readonly("stabilizing", &ControllerPerformance::stabilizing)
      .def_readonly("J", &ControllerPerformance::J,
                    "int (x^T Q x + u^T R u) dt by the Lyapunov equation (+inf if unstable).")
      .def_readonly("lyapunov_relative_residual",
                    &ControllerPerformance::lyapunov_relative_residual)
      .def_readonly("closed_loop_max_real", &ControllerPerformance::closed_loop_max_real,
                    "max Re lambda(A - B F), 1/s.")
      .def_readonly("slowest_mode_damping", &ControllerPerformance::slowest_mode_damping,
                    "-Re / |lambda| of the pole with the largest real part.")
      .def_readonly("slowest_mode_frequency", &ControllerPerformance::slowest_mode_frequency,
                    "|lambda| of that pole, rad/s.");

  py::class_<sim::Trajectory>(module, "Trajectory", "States x(t_k) at the output times.")
      .def_readonly("times", &sim::Trajectory::times, "t_k, s.")
      .def_readonly("states", &sim::Trajectory::states, "Column k is x(t_k).")
      .def_property_readonly(
          "info", [](const sim::Trajectory& t) { return std::string(to_string(t.info)); },
          "'success', or why the propagation stopped (message).")
      .def_readonly("method", &sim::Trajectory::method,
                    "'eigendecomposition', 'matrix-exponential', 'gsl-rk8pd', ...")
      .def_readonly("steps", &sim::Trajectory::steps,
                    "Integrator steps, or matrix exponentials formed.")
      .def_readonly("eigenvector_condition", &sim::Trajectory::eigenvector_condition,
                    "Of the balanced closed loop (exact path; NaN elsewhere).")
      .def_readonly("message", &sim::Trajectory::message);

  py::class_<ClosedLoopResponse>(module, "ClosedLoopResponse",
                                 "A sampled response: states, energy, inputs and deflection at "
                                 "the same times.")
      .def_readonly("trajectory", &ClosedLoopResponse::trajectory)
      .def_readonly("energy", &ClosedLoopResponse::energy,
                    "1/2 (q'^T M q' + q^T K q), J, per sample.")
      .def_readonly("inputs", &ClosedLoopResponse::inputs,
                    "Inputs x samples (zero for the open loop).")
      .def_readonly("deflection", &ClosedLoopResponse::deflection,
                    "w at nodes 0..N_e x samples, m.")
      .def_readonly("settling_time_s", &ClosedLoopResponse::settling_time_s,
                    "When the energy falls to the settling fraction; None if not reached.")
      .def_readonly("peak_control_effort", &ClosedLoopResponse::peak_control_effort,
                    "max |u_i(t_k)|, N or N m.");

  py::class_<studies::NodalGains>(module, "NodalGains",
                                  "u = -(F_1 q + F_2 q') on the free DOFs (paper eq. 44).")
      .def_readonly("displacement", &studies::NodalGains::displacement, "F_1, inputs x free DOFs.")
      .def_readonly("velocity", &studies::NodalGains::velocity, "F_2, inputs x free DOFs.");

  py::class_<studies::BandedGainResult>(module, "BandedGainResult",
                                        "One row of the band trade-off: the nodal gains "
                                        "truncated to half_width nodes.")
      .def_readonly("half_width", &studies::BandedGainResult::half_width, "k, nodes.")
      .def_readonly("performance", &studies::BandedGainResult::performance)
      .def_readonly("cost_ratio", &studies::BandedGainResult::cost_ratio,
                    "J(k) / J_LQR (+inf if unstable).")
      .def_readonly("kept_fraction", &studies::BandedGainResult::kept_fraction,
                    "||F_banded||_1 / ||F||_1, entrywise.")
      .def_readonly("displacement_banded_max_real",
                    &studies::BandedGainResult::displacement_banded_max_real,
                    "max Re of the poles with only F_1 banded.")
      .def_readonly("velocity_banded_max_real",
                    &studies::BandedGainResult::velocity_banded_max_real,
                    "max Re of the poles with only F_2 banded.")
      .def_readonly("displacement_banded_cost_ratio",
                    &studies::BandedGainResult::displacement_banded_cost_ratio)
      .def_readonly("velocity_banded_cost_ratio",
                    &studies::BandedGainResult::velocity_banded_cost_ratio);
  module.def("band_table", &band_table,
             "A band trade-off as a dict of 1-D arrays, one entry per half width: "
             "'half_width' (int), 'stabilizing' (bool), 'J', 'cost_ratio', "
             "'closed_loop_max_real', 'kept_fraction', 'displacement_banded_max_real', "
             "'velocity_banded_max_real', 'displacement_banded_cost_ratio', "
             "'velocity_banded_cost_ratio'.",
             "bands"_a);
  module.def("default_band_half_widths", &studies::default_band_half_widths,
             "k = 0, 1, 2, 4, 8, ... below N_e, and N_e: the LQR study's band trade-off.",
             "elements"_a);

  py::class_<LocalitySummary>(module, "LocalitySummary", "How local one gain map is.")
      .def_readonly("name", &LocalitySummary::name, "f_1z, f_2z, tau_1theta, ...")
      .def_property_readonly(
          "decay",
          [](const LocalitySummary& s) -> py::object {
            if (!s.decay) return py::none();
            const analysis::DecayFit& fit = *s.decay;
            return py::dict("rate"_a = fit.rate, "amplitude"_a = fit.amplitude,
                            "first_distance"_a = fit.first_distance,
                            "last_distance"_a = fit.last_distance, "points"_a = fit.points,
                            "rms_log_residual"_a = fit.rms_log_residual);
          },
          "The fit log max|gain| = log amplitude - rate d over node distances d: a dict "
          "(rate per node spacing, amplitude, first_distance, last_distance, points, "
          "rms_log_residual), or None with fewer than two bins above the noise floor.")
      .def_readonly("decay_rate_per_m", &LocalitySummary::decay_rate_per_m,
                    "decay rate / h, 1/m (NaN without a fit).")
      .def_property_readonly(
          "band_fractions",
          [](const LocalitySummary& s) {
            py::list fractions;
            for (const analysis::BandFraction& f : s.band_fractions) {
              fractions.append(py::dict("half_width"_a = f.half_width,
                                        "per_row"_a = py::cast(f.per_row), "minimum"_a = f.minimum,
                                        "mean"_a = f.mean));
            }
            return fractions;
          },
          "Per half width 0, 1, 2, 5 nodes: a dict of half_width, per_row (the fraction of "
          "each row's absolute sum within it), minimum and mean over the rows.")
      .def_readonly("bandwidth_99_nodes", &LocalitySummary::bandwidth_99_nodes,
                    "The smallest half width holding 99 % of every row's absolute sum, nodes.")
      .def_readonly("bandwidth_99_m", &LocalitySummary::bandwidth_99_m, "The same, m.")
      .def_property_readonly(
          "distance_profile",
          [](const LocalitySummary& s) {
            using analysis::DistanceBin;
            return RecordTable<DistanceBin>(s.distance_profile)
                .integer("distance", [](const DistanceBin& b) { return b.distance; })
                .integer("entries", [](const DistanceBin& b) { return b.entries; })
                .real("mean_abs", [](const DistanceBin& b) { return b.mean_abs; })
                .real("max_abs", [](const DistanceBin& b) { return b.max_abs; })
                .dict();
          },
          "|gain| per node distance 0, 1, ...: a dict of 1-D arrays distance, entries, "
          "mean_abs, max_abs.");

  py::class_<studies::DistributedGainBlocks>(
      module, "DistributedGainBlocks",
      "The eight node x node blocks of a gain with one input per free DOF (paper Figure 4): f "
      "= force row, tau = torque row; 1 from the displacements, 2 from their rates; z from w, "
      "theta from dw/dx. Entry (i, j) couples the actuator at nodes[i] to the sensor at "
      "nodes[j].")
      .def_readonly("nodes", &studies::DistributedGainBlocks::nodes, "The interior nodes.")
      .def_readonly("f_1z", &studies::DistributedGainBlocks::f_1z)
      .def_readonly("f_2z", &studies::DistributedGainBlocks::f_2z)
      .def_readonly("f_1theta", &studies::DistributedGainBlocks::f_1theta)
      .def_readonly("f_2theta", &studies::DistributedGainBlocks::f_2theta)
      .def_readonly("tau_1z", &studies::DistributedGainBlocks::tau_1z)
      .def_readonly("tau_2z", &studies::DistributedGainBlocks::tau_2z)
      .def_readonly("tau_1theta", &studies::DistributedGainBlocks::tau_1theta)
      .def_readonly("tau_2theta", &studies::DistributedGainBlocks::tau_2theta)
      .def(
          "named",
          [](py::object self) {
            const auto& blocks = self.cast<const studies::DistributedGainBlocks&>();
            py::dict named;
            for (const auto& [name, block] : blocks.named()) named[name] = self.attr(name);
            return named;
          },
          "The eight blocks by name, in the order f_1z, f_2z, f_1theta, f_2theta, tau_1z, "
          "tau_2z, tau_1theta, tau_2theta.");

  py::class_<studies::DeflectionGainProfiles>(module, "DeflectionGainProfiles",
                                              "Each input's gains on w and w_t at every node "
                                              "with w free (paper Figure 6): row i is input i.")
      .def_readonly("nodes", &studies::DeflectionGainProfiles::nodes)
      .def_readonly("displacement", &studies::DeflectionGainProfiles::displacement, "f_1z.")
      .def_readonly("velocity", &studies::DeflectionGainProfiles::velocity, "f_2z.");

  py::class_<studies::GainMaps>(module, "GainMaps",
                                "The spatial maps of a study's nodal gains and their locality.")
      .def_readonly("blocks", &studies::GainMaps::blocks,
                    "DistributedGainBlocks (nodal loads, control field), else None.")
      .def_readonly("profiles", &studies::GainMaps::profiles,
                    "DeflectionGainProfiles (point forces), else None.")
      .def_readonly("locality", &studies::GainMaps::locality, "One per block or profile kind.");
}

}  // namespace

void bind_study_setup(py::module_& module) {
  bind_layouts(module);
  bind_costs(module);
  bind_controllers(module);
  bind_setup(module);
  bind_records(module);
}

}  // namespace beamlqr::python
