// The FEM controller against the PDE kernels, spec -> run -> result: the mesh convergence of
// the feedback kernels (beamlqr/studies/kernel_convergence_study.hpp) and the width of the
// optimal feedback over the control weight (kernel_width_study.hpp), the two halves of the
// `beamlqr convergence` subcommand. The normalised beam: unit length, EI = rho A = 1.

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <string>
#include <utility>
#include <vector>

#include "beamlqr/studies/kernel_convergence_study.hpp"
#include "beamlqr/studies/kernel_width_study.hpp"
#include "bindings.hpp"
#include "option_names.hpp"
#include "record_table.hpp"
#include "study_bindings_common.hpp"

namespace py = pybind11;
using namespace pybind11::literals;

namespace beamlqr::python {
namespace {

using studies::KernelConvergenceResult;
using studies::KernelConvergenceSeries;
using studies::KernelConvergenceSpec;
using studies::KernelErrorSample;
using studies::KernelShape;
using studies::KernelWidthResult;
using studies::KernelWidthSample;
using studies::KernelWidthSpec;

std::vector<fem::FieldCost> parse_costs(const std::vector<std::string>& names) {
  return parse_field_list("costs", names, &fem::parse_field_cost);
}

py::dict samples_table(const KernelConvergenceSeries& series) {
  return RecordTable<KernelErrorSample>(series.samples)
      .integer("elements", [](const KernelErrorSample& e) { return e.elements; })
      .real("element_length", [](const KernelErrorSample& e) { return e.element_length; })
      .real("max_error", [](const KernelErrorSample& e) { return e.max_error; })
      .real("l2_error", [](const KernelErrorSample& e) { return e.l2_error; })
      .real("max_error_offset", [](const KernelErrorSample& e) { return e.max_error_offset; })
      .real("rounding_level", [](const KernelErrorSample& e) { return e.rounding_level; })
      .real("fitted_delta_weight", [](const KernelErrorSample& e) { return e.fitted_delta_weight; })
      .real("delta_weight_error", [](const KernelErrorSample& e) { return e.delta_weight_error; })
      .flag("in_fit", [](const KernelErrorSample& e) { return e.in_fit; })
      .dict();
}

constexpr const char* kKernelConvergenceSpecDoc =
    R"doc(What the kernel convergence study computes; the defaults are the report's.

elements: meshes N_e, strictly increasing in [2, 4000]; positions: diagonal points x0 in
(0, 1) (1/2 is a node of every even mesh, 1/3 of none); costs: 'l2' and/or 'energy' (unit
weights); truncation: N_tr of the analytic limit (its change from N_tr / 2 is reported);
quadrature_points: Gauss-Legendre points per cell of the error quadrature; profile_points:
the uniform grid of the profiles; memory_limit_bytes: the run is refused above it
(estimated_bytes()).)doc";

constexpr const char* kRunKernelConvergenceDoc =
    R"doc(Runs the kernel convergence study: the FEM feedback kernels against the PDE kernels.

Per cost and mesh one structural LQR of the control field with the consistent cost, its
position and velocity kernels, their regular parts K_h - w_inf D_h against the untruncated
PDE kernels, and the fitted orders. Off the nodes the maximum error converges as h^3 and
the L2 error as h^3.5; the fitted delta weight as h^4. Releases the GIL. Raises ValueError
when spec.validate() does; beamlqr.NumericalError if an LQR or a factorization fails.)doc";

constexpr const char* kKernelWidthSpecDoc =
    R"doc(What the kernel width study computes; the defaults are the C++ KernelWidthSpec's.

control_weights: c of the L2 cost int int (w^2 + w_t^2 + c u^2), each finite and > 0 (24
decades by default, lambda = c^(-1/8) from 1000 to 1); x0 in (0, 1); fem_elements: the FEM
mesh, 2..4000; grid_points: the uniform profile grid on [0, 1] (x0 inserted), >= 3;
memory_limit_bytes: the run is refused above it.)doc";

constexpr const char* kRunKernelWidthDoc =
    R"doc(Runs the width study: the optimal position kernel against the infinite beam's.

The position kernel of the L2 LQR at each control weight c, from the analytic modes and
from the FEM, measured (peak, FWHM, tail decay and oscillation) beside the infinite beam's
prediction. Releases the GIL. Raises ValueError when spec.validate() does;
beamlqr.NumericalError if an LQR or a quadrature fails.)doc";

py::dict tail_dict(const analysis::KernelTail& tail) {
  return py::dict("extrema"_a = tail.extrema, "decay_rate"_a = tail.decay_rate,
                  "wavenumber"_a = tail.wavenumber, "fit_residual"_a = tail.fit_residual);
}

py::dict predicted_dict(const analytic::InfiniteBeamKernelScales& s) {
  return py::dict("control_weight"_a = s.control_weight, "lambda"_a = s.lambda,
                  "decay_rate"_a = s.decay_rate, "wavenumber"_a = s.wavenumber, "peak"_a = s.peak,
                  "fwhm"_a = s.fwhm);
}

void bind_kernel_convergence(py::module_& module) {
  const KernelConvergenceSpec defaults;
  py::class_<KernelConvergenceSpec>(module, "KernelConvergenceSpec", kKernelConvergenceSpecDoc)
      .def(py::init([](std::vector<int> elements, std::vector<double> positions,
                       const std::vector<std::string>& costs, int truncation, int quadrature_points,
                       int profile_points, double memory_limit_bytes) {
             KernelConvergenceSpec spec;
             spec.elements = std::move(elements);
             spec.positions = std::move(positions);
             spec.costs = parse_costs(costs);
             spec.truncation = truncation;
             spec.quadrature_points = quadrature_points;
             spec.profile_points = profile_points;
             spec.memory_limit_bytes = memory_limit_bytes;
             return spec;
           }),
           py::kw_only(), "elements"_a = defaults.elements, "positions"_a = defaults.positions,
           "costs"_a = names_of(defaults.costs), "truncation"_a = defaults.truncation,
           "quadrature_points"_a = defaults.quadrature_points,
           "profile_points"_a = defaults.profile_points,
           "memory_limit_bytes"_a = defaults.memory_limit_bytes)
      .def_readwrite("elements", &KernelConvergenceSpec::elements)
      .def_readwrite("positions", &KernelConvergenceSpec::positions)
      .def_property(
          "costs", [](const KernelConvergenceSpec& spec) { return names_of(spec.costs); },
          [](KernelConvergenceSpec& spec, const std::vector<std::string>& costs) {
            spec.costs = parse_costs(costs);
          },
          "'l2' and/or 'energy'.")
      .def_readwrite("truncation", &KernelConvergenceSpec::truncation)
      .def_readwrite("quadrature_points", &KernelConvergenceSpec::quadrature_points)
      .def_readwrite("profile_points", &KernelConvergenceSpec::profile_points)
      .def_readwrite("memory_limit_bytes", &KernelConvergenceSpec::memory_limit_bytes)
      .def("estimated_bytes", &KernelConvergenceSpec::estimated_bytes,
           "Bytes the run needs at its peak.")
      .def("validate", &KernelConvergenceSpec::validate,
           "Raises ValueError naming the first bad field and its value.");

  py::class_<KernelErrorSample>(module, "KernelErrorSample", "One mesh of one series.")
      .def_readonly("elements", &KernelErrorSample::elements)
      .def_readonly("element_length", &KernelErrorSample::element_length, "h = 1 / N_e.")
      .def_readonly("max_error", &KernelErrorSample::max_error,
                    "max over the quadrature points of |K_reg,h - K_reg|.")
      .def_readonly("l2_error", &KernelErrorSample::l2_error,
                    "(int |K_reg,h(x0, xi) - K_reg(x0, xi)|^2 dxi)^(1/2).")
      .def_readonly("max_error_offset", &KernelErrorSample::max_error_offset,
                    "xi* - x0 at the largest error, in units of h.")
      .def_readonly("rounding_level", &KernelErrorSample::rounding_level,
                    "The error rounding alone leaves.")
      .def_readonly("fitted_delta_weight", &KernelErrorSample::fitted_delta_weight)
      .def_readonly("delta_weight_error", &KernelErrorSample::delta_weight_error,
                    "|fitted - w_inf|.")
      .def_readonly("in_fit", &KernelErrorSample::in_fit,
                    "max_error > rounding_level: used by the order fits.");

  py::class_<KernelConvergenceSeries>(module, "KernelConvergenceSeries",
                                      "One kernel, cost and x0 over every mesh.")
      .def_property_readonly(
          "cost", [](const KernelConvergenceSeries& s) { return std::string(to_string(s.cost)); },
          "'l2' or 'energy'.")
      .def_property_readonly(
          "kernel",
          [](const KernelConvergenceSeries& s) { return std::string(to_string(s.kernel)); },
          "'position' or 'velocity'.")
      .def_readonly("x0", &KernelConvergenceSeries::x0)
      .def_readonly("delta_weight", &KernelConvergenceSeries::delta_weight,
                    "w_inf, exact: K_reg = K - w_inf delta.")
      .def_readonly("reference_scale", &KernelConvergenceSeries::reference_scale,
                    "max |K_reg(x0, .)| over the quadrature points.")
      .def_readonly("limit_change", &KernelConvergenceSeries::limit_change,
                    "max |K_reg at N_tr - K_reg at N_tr / 2|.")
      .def_readonly("samples", &KernelConvergenceSeries::samples, "In the order of spec.elements.")
      .def_readonly("max_error_order", &KernelConvergenceSeries::max_error_order,
                    "Fitted order of max_error (NaN with fewer than two samples in the fit).")
      .def_readonly("l2_error_order", &KernelConvergenceSeries::l2_error_order)
      .def_readonly("delta_weight_order", &KernelConvergenceSeries::delta_weight_order,
                    "Fitted order of delta_weight_error over every mesh.")
      .def_readonly("profile_points", &KernelConvergenceSeries::profile_points,
                    "The uniform profile grid with x0 inserted.")
      .def_readonly("reference_profile", &KernelConvergenceSeries::reference_profile,
                    "K_reg(x0, profile points).")
      .def_readonly("fem_profiles", &KernelConvergenceSeries::fem_profiles,
                    "K_reg,h(x0, profile points), one column per mesh.")
      .def("samples_table", &samples_table,
           "The samples as a dict of 1-D arrays: 'elements' (int), 'element_length', "
           "'max_error', 'l2_error', 'max_error_offset', 'rounding_level', "
           "'fitted_delta_weight', 'delta_weight_error', 'in_fit' (bool).");

  py::class_<KernelConvergenceResult>(module, "KernelConvergenceResult",
                                      "Every number the kernel convergence study reports.")
      .def_readonly("spec", &KernelConvergenceResult::spec)
      .def_readonly("series", &KernelConvergenceResult::series,
                    "Cost-major, then x0, then position and velocity.")
      .def_property_readonly(
          "timings",
          [](const KernelConvergenceResult& r) {
            using studies::MeshTiming;
            return RecordTable<MeshTiming>(r.timings)
                .integer("elements", [](const MeshTiming& t) { return t.elements; })
                .real("lqr_seconds", [](const MeshTiming& t) { return t.lqr_seconds; })
                .real("kernel_seconds", [](const MeshTiming& t) { return t.kernel_seconds; })
                .dict();
          },
          "Process CPU seconds per mesh: a dict of 1-D arrays elements, lqr_seconds, "
          "kernel_seconds.")
      .def_readonly("analytic_seconds", &KernelConvergenceResult::analytic_seconds)
      .def_readonly("max_relative_residual", &KernelConvergenceResult::max_relative_residual,
                    "The worst structural LQR residual of the run.");

  def_study_run(module, "run_kernel_convergence_study", &studies::run_kernel_convergence_study,
                kRunKernelConvergenceDoc, defaults);
}

void bind_kernel_width(py::module_& module) {
  const KernelWidthSpec defaults;
  py::class_<KernelWidthSpec>(module, "KernelWidthSpec", kKernelWidthSpecDoc)
      .def(py::init([](std::vector<double> control_weights, double x0, int fem_elements,
                       int grid_points, double memory_limit_bytes) {
             KernelWidthSpec spec;
             spec.control_weights = std::move(control_weights);
             spec.x0 = x0;
             spec.fem_elements = fem_elements;
             spec.grid_points = grid_points;
             spec.memory_limit_bytes = memory_limit_bytes;
             return spec;
           }),
           py::kw_only(), "control_weights"_a = defaults.control_weights, "x0"_a = defaults.x0,
           "fem_elements"_a = defaults.fem_elements, "grid_points"_a = defaults.grid_points,
           "memory_limit_bytes"_a = defaults.memory_limit_bytes)
      .def_readwrite("control_weights", &KernelWidthSpec::control_weights)
      .def_readwrite("x0", &KernelWidthSpec::x0)
      .def_readwrite("fem_elements", &KernelWidthSpec::fem_elements)
      .def_readwrite("grid_points", &KernelWidthSpec::grid_points)
      .def_readwrite("memory_limit_bytes", &KernelWidthSpec::memory_limit_bytes)
      .def_static("truncation", &KernelWidthSpec::truncation,
                  "N_tr of the analytic kernel for c: ceil(4 lambda) + 40 modes.",
                  "control_weight"_a)
      .def("estimated_bytes", &KernelWidthSpec::estimated_bytes, "Bytes at the peak.")
      .def("validate", &KernelWidthSpec::validate,
           "Raises ValueError naming the first bad field and its value.");

  py::class_<KernelShape>(module, "KernelShape", "A measured position kernel K_p(x0, .).")
      .def_readonly("peak", &KernelShape::peak, "K_p(x0, x0).")
      .def_readonly("fwhm", &KernelShape::fwhm, "Full width at half maximum.")
      .def_property_readonly(
          "tail", [](const KernelShape& s) { return tail_dict(s.tail); },
          "The tail right of x0: a dict of extrema (used by the fit), decay_rate, wavenumber, "
          "fit_residual (NaN where there is no tail to fit).");

  py::class_<KernelWidthSample>(module, "KernelWidthSample", "One control weight.")
      .def_readonly("control_weight", &KernelWidthSample::control_weight, "c.")
      .def_property_readonly(
          "predicted", [](const KernelWidthSample& s) { return predicted_dict(s.predicted); },
          "The infinite beam's kernel: a dict of control_weight, lambda = c^(-1/8), "
          "decay_rate = lambda sin(pi/8), wavenumber = lambda cos(pi/8), peak, fwhm.")
      .def_readonly("truncation", &KernelWidthSample::truncation, "N_tr of the analytic kernel.")
      .def_readonly("analytic", &KernelWidthSample::analytic)
      .def_readonly("fem", &KernelWidthSample::fem);

  py::class_<KernelWidthResult>(module, "KernelWidthResult",
                                "Every number the width study reports.")
      .def_readonly("spec", &KernelWidthResult::spec)
      .def_readonly("samples", &KernelWidthResult::samples, "In the order of spec.control_weights.")
      .def_readonly("points", &KernelWidthResult::points, "The grid.")
      .def_readonly("analytic_profiles", &KernelWidthResult::analytic_profiles,
                    "K_p(x0, points), one column per c.")
      .def_readonly("fem_profiles", &KernelWidthResult::fem_profiles)
      .def_readonly("analytic_seconds", &KernelWidthResult::analytic_seconds, "Process CPU s.")
      .def_readonly("fem_seconds", &KernelWidthResult::fem_seconds);

  def_study_run(module, "run_kernel_width_study", &studies::run_kernel_width_study,
                kRunKernelWidthDoc, defaults);
}

}  // namespace

void bind_convergence(py::module_& module) {
  bind_kernel_convergence(module);
  bind_kernel_width(module);
}

}  // namespace beamlqr::python
