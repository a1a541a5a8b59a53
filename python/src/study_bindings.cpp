// The studies as values, spec -> run -> result (beamlqr/studies/): the paper's LQR problems
// on the finite element beam and the feedback kernel study of Figure 2.

#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <string>

#include "analytic_options.hpp"
#include "beamlqr/studies/beam_study.hpp"
#include "beamlqr/studies/kernel_study.hpp"
#include "bindings.hpp"
#include "study_options.hpp"

namespace py = pybind11;
using namespace pybind11::literals;

namespace beamlqr::python {
namespace {

using studies::KernelMeasurement;
using studies::KernelProfiles;
using studies::KernelStudyResult;
using studies::KernelStudySpec;
using studies::KernelTruncation;
using studies::LqrProblem;

constexpr const char* kMakeLqrProblemDoc =
    R"doc(The paper's LQR problem on the finite element beam, all modes kept, in modal coordinates x = (q, q').

layout: an actuator layout (NodalLoads(), ControlField(), PointForces([...])) or its name:
'nodal' (Section 3.4.1: a force and a torque at every free node, Q = diag(I, 0.01 I),
R = 0.01 I), 'field', or 'point' (Section 3.4.2: point forces at L/3, L/2, 2L/3,
Q = diag(I, 0.1 I), R = 0.1 I), with the paper's modal weights; parameters: the beam
(BeamParameters(), Table 1 with 50 elements, by default). Stiff: the modal frequencies span 20
to 1.1e5 rad/s at 50 elements. Raises ValueError on invalid parameters or an unknown layout
name, TypeError on another object.)doc";

constexpr const char* kRunKernelStudyDoc =
    R"doc(Runs the feedback kernel study of the normalised clamped-clamped beam (paper Section 2, Figure 2).

For each x0 one mode table (points x max N_tr, unit-norm modes), then for each N_tr the
paper's kernel (eq. 30) and the exact velocity and position kernels, K(x0, .) and its
regular part, with their localization metrics. The `beamlqr kernel` subcommand writes this
result. Raises ValueError when spec.validate() does.)doc";

}  // namespace

void bind_studies(py::module_& module) {
  py::class_<LqrProblem>(module, "LqrProblem",
                         "x' = A x + B u in modal coordinates x = (q_m, q_m'), with the study's "
                         "weights Q, R and the paper's initial condition x0.")
      .def_readonly("A", &LqrProblem::A, "2m x 2m.")
      .def_readonly("B", &LqrProblem::B, "2m x inputs.")
      .def_readonly("Q", &LqrProblem::Q, "State weight.")
      .def_readonly("R", &LqrProblem::R, "Input weight.")
      .def_readonly("x0", &LqrProblem::x0, "First min(15, m) modal displacements 1e-5.");

  module.def(
      "make_lqr_problem",
      [](const py::object& layout, const fem::BeamParameters& parameters) {
        const studies::ActuatorLayout parsed = layout_argument(layout, "layout");
        const py::gil_scoped_release release;
        return studies::make_lqr_problem(parsed, parameters);
      },
      kMakeLqrProblemDoc, "layout"_a = "point", "parameters"_a = fem::BeamParameters{});

  const KernelStudySpec defaults;
  py::class_<KernelStudySpec>(module, "KernelStudySpec",
                              "What the kernel study computes; the defaults are the paper's "
                              "Figure 2.")
      .def(py::init([](std::vector<int> truncation_orders, std::vector<double> diagonal_points,
                       int grid_points, const std::string& cost) {
             KernelStudySpec spec;
             spec.truncation_orders = std::move(truncation_orders);
             spec.diagonal_points = std::move(diagonal_points);
             spec.grid_points = grid_points;
             spec.cost = parse_cost_weighting(cost);
             return spec;
           }),
           py::kw_only(), "truncation_orders"_a = defaults.truncation_orders,
           "diagonal_points"_a = defaults.diagonal_points, "grid_points"_a = defaults.grid_points,
           "cost"_a = "state")
      .def_readwrite("truncation_orders", &KernelStudySpec::truncation_orders,
                     "N_tr, each in 1..10^6.")
      .def_readwrite("diagonal_points", &KernelStudySpec::diagonal_points,
                     "x0, each in (0, 1), no two equal.")
      .def_readwrite("grid_points", &KernelStudySpec::grid_points,
                     "Uniform grid i / (grid_points - 1) on [0, 1], >= 3.")
      .def_property(
          "cost", [](const KernelStudySpec& spec) { return std::string(to_string(spec.cost)); },
          [](KernelStudySpec& spec, const std::string& cost) {
            spec.cost = parse_cost_weighting(cost);
          },
          "'state' or 'energy'.")
      .def("validate", &KernelStudySpec::validate,
           "Raises ValueError naming the first bad field and its value.");

  py::class_<analysis::KernelProfileMetrics>(module, "KernelProfileMetrics",
                                             "Localization of a kernel profile K(x0, .).")
      .def_readonly("peak", &analysis::KernelProfileMetrics::peak, "K(x0, x0).")
      .def_readonly("peak_offset", &analysis::KernelProfileMetrics::peak_offset,
                    "xi* - x0 where |K(x0, xi*)| is largest.")
      .def_readonly("fwhm", &analysis::KernelProfileMetrics::fwhm,
                    "Width of the interval around x0 on which K >= peak/2.")
      .def_readonly("main_lobe_width", &analysis::KernelProfileMetrics::main_lobe_width,
                    "Width of the interval around x0 on which K > 0.")
      .def_readonly("mass_fraction", &analysis::KernelProfileMetrics::mass_fraction,
                    "int_{|xi-x0|<=0.05} |K| / int |K|.")
      .def_readonly("side_lobe_ratio", &analysis::KernelProfileMetrics::side_lobe_ratio,
                    "max |K| outside the main lobe / peak.")
      .def_readonly("far_ratio", &analysis::KernelProfileMetrics::far_ratio,
                    "max |K| at |xi - x0| > 0.05 / peak.");

  py::class_<KernelMeasurement>(module, "KernelMeasurement",
                                "One kernel K(x0, .) truncated at N_tr, its regular part and "
                                "their metrics.")
      .def_property_readonly(
          "kernel", [](const KernelMeasurement& k) { return std::string(to_string(k.kernel)); },
          "'paper', 'velocity' or 'position'.")
      .def_readonly("metrics", &KernelMeasurement::metrics)
      .def_readonly("delta_weight", &KernelMeasurement::delta_weight, "w_inf.")
      .def_readonly("green_coefficient", &KernelMeasurement::green_coefficient,
                    "c: K_reg -> c G as N_tr -> infinity.")
      .def_readonly("regular_max", &KernelMeasurement::regular_max, "max |K_reg(x0, .)|.")
      .def_readonly("regular_green_distance", &KernelMeasurement::regular_green_distance,
                    "max |K_reg(x0, .) - c G(x0, .)|.")
      .def_readonly("green_scale", &KernelMeasurement::green_scale, "|c| max |G(x0, .)|.")
      .def_readonly("profile", &KernelMeasurement::profile, "K(x0, points).")
      .def_readonly("regular_profile", &KernelMeasurement::regular_profile, "K_reg(x0, points).");

  py::class_<KernelTruncation>(module, "KernelTruncation",
                               "The three kernels at one truncation order and one x0.")
      .def_readonly("truncation_order", &KernelTruncation::truncation_order, "N_tr.")
      .def_readonly("shortest_half_wavelength", &KernelTruncation::shortest_half_wavelength,
                    "pi / k_{N_tr}.")
      .def_readonly("kernels", &KernelTruncation::kernels,
                    "Paper, velocity and position, in that order.")
      .def(
          "of",
          [](const KernelTruncation& t, const std::string& kernel) -> const KernelMeasurement& {
            return t.of(parse_feedback_kernel(kernel));
          },
          py::return_value_policy::reference_internal,
          "The measurement of 'paper', 'velocity' or 'position'.", "kernel"_a);

  py::class_<KernelProfiles>(module, "KernelProfiles", "The profiles through one x0.")
      .def_readonly("x0", &KernelProfiles::x0)
      .def_readonly("points", &KernelProfiles::points,
                    "The uniform grid with x0 inserted when not a node.")
      .def_readonly("diagonal_index", &KernelProfiles::diagonal_index, "points[i] == x0.")
      .def_readonly("green", &KernelProfiles::green, "G(x0, points).")
      .def_readonly("truncations", &KernelProfiles::truncations,
                    "In the order of spec.truncation_orders.");

  py::class_<KernelStudyResult>(module, "KernelStudyResult",
                                "Every number the kernel study reports.")
      .def_property_readonly(
          "spec", [](const KernelStudyResult& result) { return result.spec; },
          "The spec the study ran (a copy).")
      .def_readonly("grid_spacing", &KernelStudyResult::grid_spacing)
      .def_readonly("profiles", &KernelStudyResult::profiles,
                    "In the order of spec.diagonal_points.");

  module.def(
      "run_kernel_study",
      [](const KernelStudySpec& spec) {
        const py::gil_scoped_release release;
        return studies::run_kernel_study(spec);
      },
      kRunKernelStudyDoc, "spec"_a = KernelStudySpec{});
}

}  // namespace beamlqr::python
