// The control study of the paper's Section 3.4 as a value, spec -> run -> result
// (beamlqr/studies/lqr_study.hpp): what the `beamlqr lqr` subcommand runs and writes.

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "beamlqr/studies/lqr_study.hpp"
#include "bindings.hpp"
#include "study_bindings_common.hpp"
#include "study_options.hpp"

namespace py = pybind11;
using namespace pybind11::literals;

namespace beamlqr::python {
namespace {

using studies::LqrStudyResult;
using studies::LqrStudySpec;

constexpr const char* kLqrStudySpecDoc =
    R"doc(Everything a control study is; the defaults are the paper's Section 3.4.1.

setup: BeamStudyOptions (beam, supports, layout, cost, damping); controller: LqrController(),
CollocatedController(...) or BandedLqrController(k) (or 'lqr', 'collocated', 'banded');
care: CareOptions of the Riccati solve; response: ResponseOptions of the simulated
response (2 s, 2001 samples); saturation_limit: also integrate u = sat(-F x, limit) by GSL
(inf: not simulated); deflection_window_s, deflection_window_samples: every node's
deflection over this first window; cross_check_window_s, cross_check_max_periods,
cross_check_samples: the GSL rk8pd cross-check of the exact propagation over the shorter of
the window and that many periods of the highest mode; band_half_widths: of the trade-off
(LQR only; empty: default_band_half_widths(N_e)).)doc";

constexpr const char* kRunLqrStudyDoc =
    R"doc(Runs the control study: the beam study, the LQR, the controller and its evaluation.

Cost and poles, the exact closed- and open-loop responses (horizon and deflection window),
the GSL cross-check, the saturated simulation, the gain maps and the band trade-off. The
`beamlqr lqr` subcommand writes this result. Releases the GIL. Raises ValueError on an
invalid spec (naming the field and value); beamlqr.NumericalError if the Riccati equation
has no stabilizing solution, the collocated or banded loop is not stable, or a propagation
fails.)doc";

py::dict timings_dict(const studies::LqrStudyTimings& t) {
  return py::dict("care"_a = t.care, "performance"_a = t.performance, "responses"_a = t.responses,
                  "saturated"_a = t.saturated, "cross_check"_a = t.cross_check,
                  "bands"_a = t.bands);
}

py::dict cross_check_dict(const studies::PropagationCrossCheck& c) {
  return py::dict("method"_a = c.method, "window_s"_a = c.window_s, "steps"_a = c.steps,
                  "max_abs_difference"_a = c.max_abs_difference, "bound"_a = c.bound,
                  "agrees"_a = c.agrees);
}

}  // namespace

void bind_lqr_study(py::module_& module) {
  const LqrStudySpec defaults;
  py::class_<LqrStudySpec>(module, "LqrStudySpec", kLqrStudySpecDoc)
      .def(py::init([](const studies::BeamStudyOptions& setup, py::object controller,
                       const control::CareOptions& care, const studies::ResponseOptions& response,
                       double saturation_limit, double deflection_window_s,
                       int deflection_window_samples, double cross_check_window_s,
                       double cross_check_max_periods, int cross_check_samples,
                       std::vector<int> band_half_widths) {
             LqrStudySpec spec;
             spec.setup = setup;
             spec.controller = controller_argument(controller, "controller");
             spec.care = care;
             spec.response = response;
             spec.saturation_limit = saturation_limit;
             spec.deflection_window_s = deflection_window_s;
             spec.deflection_window_samples = deflection_window_samples;
             spec.cross_check_window_s = cross_check_window_s;
             spec.cross_check_max_periods = cross_check_max_periods;
             spec.cross_check_samples = cross_check_samples;
             spec.band_half_widths = std::move(band_half_widths);
             return spec;
           }),
           py::kw_only(), "setup"_a = defaults.setup,
           "controller"_a = studies::to_string(defaults.controller), "care"_a = defaults.care,
           "response"_a = defaults.response, "saturation_limit"_a = defaults.saturation_limit,
           "deflection_window_s"_a = defaults.deflection_window_s,
           "deflection_window_samples"_a = defaults.deflection_window_samples,
           "cross_check_window_s"_a = defaults.cross_check_window_s,
           "cross_check_max_periods"_a = defaults.cross_check_max_periods,
           "cross_check_samples"_a = defaults.cross_check_samples,
           "band_half_widths"_a = defaults.band_half_widths)
      .def_readwrite("setup", &LqrStudySpec::setup)
      .def_property(
          "controller", [](const LqrStudySpec& spec) { return spec.controller; },
          [](LqrStudySpec& spec, py::object value) {
            spec.controller = controller_argument(value, "controller");
          },
          "LqrController, CollocatedController or BandedLqrController (a name sets the "
          "default one).")
      .def_readwrite("care", &LqrStudySpec::care)
      .def_readwrite("response", &LqrStudySpec::response)
      .def_readwrite("saturation_limit", &LqrStudySpec::saturation_limit)
      .def_readwrite("deflection_window_s", &LqrStudySpec::deflection_window_s)
      .def_readwrite("deflection_window_samples", &LqrStudySpec::deflection_window_samples)
      .def_readwrite("cross_check_window_s", &LqrStudySpec::cross_check_window_s)
      .def_readwrite("cross_check_max_periods", &LqrStudySpec::cross_check_max_periods)
      .def_readwrite("cross_check_samples", &LqrStudySpec::cross_check_samples)
      .def_readwrite("band_half_widths", &LqrStudySpec::band_half_widths);

  py::class_<studies::GainScaleSearch>(module, "GainScaleSearch",
                                       "J(s) of u = -s F x on a logarithmic grid and its "
                                       "refined minimum.")
      .def_property_readonly(
          "scales", [](const studies::GainScaleSearch& s) { return array_of(s.scales); },
          "The grid.")
      .def_property_readonly(
          "costs", [](const studies::GainScaleSearch& s) { return array_of(s.costs); },
          "J(s) on the grid (+inf where s F does not stabilize).")
      .def_readonly("best_scale", &studies::GainScaleSearch::best_scale)
      .def_readonly("best_cost", &studies::GainScaleSearch::best_cost)
      .def_readonly("evaluations", &studies::GainScaleSearch::evaluations,
                    "Lyapunov solves, grid and refinement.");

  py::class_<studies::CollocatedOutcome>(module, "CollocatedOutcome",
                                         "The collocated controller's gains and its best "
                                         "single scale.")
      .def_readonly("gains", &studies::CollocatedOutcome::gains, "Inherited g_i, N s/m.")
      .def_readonly("scale_search", &studies::CollocatedOutcome::scale_search);

  py::class_<LqrStudyResult>(module, "LqrStudyResult", "Every number the control study reports.")
      .def_readonly("study", &LqrStudyResult::study)
      .def_readonly("lqr", &LqrStudyResult::lqr,
                    "The optimal controller and its Riccati diagnostics.")
      .def_property_readonly(
          "seconds", [](const LqrStudyResult& r) { return timings_dict(r.seconds); },
          "Wall time of each phase, s: a dict of care, performance, responses, saturated, "
          "cross_check, bands.")
      .def_readonly("J_lqr", &LqrStudyResult::J_lqr, "x0^T P x0.")
      .def_readonly("lqr_nodal", &LqrStudyResult::lqr_nodal,
                    "The LQR gains on the nodal DOFs (eq. 44).")
      .def_readonly("gain", &LqrStudyResult::gain, "Modal gain of the controller evaluated.")
      .def_readonly("collocated", &LqrStudyResult::collocated,
                    "CollocatedOutcome for the collocated controller, else None.")
      .def_readonly("performance", &LqrStudyResult::performance, "Of `gain`.")
      .def_readonly("J", &LqrStudyResult::J,
                    "J_lqr for the LQR, the Lyapunov cost of `gain` otherwise.")
      .def_readonly("open_loop", &LqrStudyResult::open_loop)
      .def_readonly("closed", &LqrStudyResult::closed, "Over the horizon.")
      .def_readonly("open", &LqrStudyResult::open, "Over the horizon.")
      .def_readonly("closed_window", &LqrStudyResult::closed_window, "Over the deflection window.")
      .def_readonly("open_window", &LqrStudyResult::open_window)
      .def_readonly("saturated", &LqrStudyResult::saturated,
                    "The saturated response, or None (infinite limit).")
      .def_property_readonly(
          "cross_check", [](const LqrStudyResult& r) { return cross_check_dict(r.cross_check); },
          "The exact propagation against GSL rk8pd: a dict of method, window_s, steps, "
          "max_abs_difference, bound (steps x tolerance x eigenvector condition), agrees.")
      .def_readonly("gain_maps", &LqrStudyResult::gain_maps, "Of the LQR's nodal gains.")
      .def_readonly("bands", &LqrStudyResult::bands, "The band trade-off (LQR controller only).")
      .def(
          "bands_table", [](const LqrStudyResult& r) { return band_table(r.bands); },
          "The band trade-off as a dict of 1-D arrays (band_table).");

  def_study_run(module, "run_lqr_study", &studies::run_lqr_study, kRunLqrStudyDoc, defaults);
}

}  // namespace beamlqr::python
