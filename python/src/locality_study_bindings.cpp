// Is the optimal feedback local, for every defensible cost? The sweep of
// beamlqr/studies/locality_study.hpp over costs, actuator layouts and meshes, spec -> run ->
// rows: what the `beamlqr locality` subcommand runs and writes.

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <string>
#include <utility>
#include <vector>

#include "beamlqr/studies/locality_study.hpp"
#include "bindings.hpp"
#include "study_bindings_common.hpp"

namespace py = pybind11;
using namespace pybind11::literals;

namespace beamlqr::python {
namespace {

using studies::ControllerSpeed;
using studies::DecentralizedDamping;
using studies::LocalityCase;
using studies::LocalityRow;
using studies::LocalityStudySpec;

constexpr const char* kLocalityStudySpecDoc =
    R"doc(What the locality sweep computes; the defaults are the C++ LocalityStudySpec's.

cases: LocalityCase(name, setup) values (default_locality_cases(): the paper's cost with
nodal loads and with point forces, the L2 and energy costs with nodal loads and with a
control field), each run on every mesh of `elements` (its setup's parameters.elements is
replaced); half_widths: of the banded LQR, nodes; care: CareOptions; the decentralized
damping u = -c w_t is searched over [damping_min_scale, damping_max_scale] c_0 on
damping_grid_points, refined to damping_relative_tolerance; response: the responses that
state each controller's settling time and peak effort (10 s, 4001 samples).)doc";

constexpr const char* kRunLocalityStudyDoc =
    R"doc(Runs every case on every mesh: one LocalityRow per case x mesh, case-major.

For each: the LQR, its banded truncations (both gain blocks, only F_1, only F_2), the
locality of its gain rows in metres, and the fully decentralized law u = -c w_t with the
best c. The `beamlqr locality` subcommand writes these rows. Releases the GIL. Raises
ValueError on an empty case or mesh list, a mesh below 2 elements, a negative half width or
an invalid damping range (and as make_beam_study); beamlqr.NumericalError if a Riccati
equation has no stabilizing solution.)doc";

}  // namespace

void bind_locality_study(py::module_& module) {
  py::class_<LocalityCase>(module, "LocalityCase",
                           "One cost and layout of the locality sweep, named for the tables.")
      .def(py::init([](std::string name, const studies::BeamStudyOptions& setup) {
             return LocalityCase{std::move(name), setup};
           }),
           "name"_a, "setup"_a)
      .def_readwrite("name", &LocalityCase::name, "e.g. 'paper/nodal', 'l2/field'.")
      .def_readwrite("setup", &LocalityCase::setup,
                     "BeamStudyOptions; parameters.elements is replaced by each mesh.")
      .def("__repr__", [](const LocalityCase& c) { return "<LocalityCase '" + c.name + "'>"; });

  module.def("default_locality_cases", &studies::default_locality_cases,
             "The paper's cost with nodal loads and with point forces, and the L2 and energy "
             "costs with nodal loads and with a control field: 'paper/nodal', 'paper/point', "
             "'l2/nodal', 'l2/field', 'energy/nodal', 'energy/field'.");

  const LocalityStudySpec defaults;
  py::class_<LocalityStudySpec>(module, "LocalityStudySpec", kLocalityStudySpecDoc)
      .def(
          py::init([](std::vector<LocalityCase> cases, std::vector<int> elements,
                      std::vector<int> half_widths, const control::CareOptions& care,
                      double damping_min_scale, double damping_max_scale, int damping_grid_points,
                      double damping_relative_tolerance, const studies::ResponseOptions& response) {
            LocalityStudySpec spec;
            spec.cases = std::move(cases);
            spec.elements = std::move(elements);
            spec.half_widths = std::move(half_widths);
            spec.care = care;
            spec.damping_min_scale = damping_min_scale;
            spec.damping_max_scale = damping_max_scale;
            spec.damping_grid_points = damping_grid_points;
            spec.damping_relative_tolerance = damping_relative_tolerance;
            spec.response = response;
            return spec;
          }),
          py::kw_only(), "cases"_a = defaults.cases, "elements"_a = defaults.elements,
          "half_widths"_a = defaults.half_widths, "care"_a = defaults.care,
          "damping_min_scale"_a = defaults.damping_min_scale,
          "damping_max_scale"_a = defaults.damping_max_scale,
          "damping_grid_points"_a = defaults.damping_grid_points,
          "damping_relative_tolerance"_a = defaults.damping_relative_tolerance,
          "response"_a = defaults.response)
      .def_readwrite("cases", &LocalityStudySpec::cases)
      .def_readwrite("elements", &LocalityStudySpec::elements)
      .def_readwrite("half_widths", &LocalityStudySpec::half_widths)
      .def_readwrite("care", &LocalityStudySpec::care)
      .def_readwrite("damping_min_scale", &LocalityStudySpec::damping_min_scale)
      .def_readwrite("damping_max_scale", &LocalityStudySpec::damping_max_scale)
      .def_readwrite("damping_grid_points", &LocalityStudySpec::damping_grid_points)
      .def_readwrite("damping_relative_tolerance", &LocalityStudySpec::damping_relative_tolerance)
      .def_readwrite("response", &LocalityStudySpec::response);

  py::class_<ControllerSpeed>(module, "ControllerSpeed",
                              "How fast a controller is and what it asks of the actuators.")
      .def_readonly("slowest_decay_rate", &ControllerSpeed::slowest_decay_rate,
                    "-max Re lambda(A - B F), 1/s.")
      .def_readonly("settling_time_s", &ControllerSpeed::settling_time_s,
                    "1 % of the initial energy; None if not reached within the horizon.")
      .def_readonly("peak_control_effort", &ControllerSpeed::peak_control_effort,
                    "max |u_i(t_k)| on the response's grid.");

  py::class_<DecentralizedDamping>(module, "DecentralizedDamping",
                                   "u = -c w_t alone with the best c: each actuator feeds back "
                                   "only the velocity at itself.")
      .def_readonly("best_damping", &DecentralizedDamping::best_damping,
                    "c: 1/s for nodal loads and a control field, N s/m for point forces.")
      .def_readonly("cost_ratio", &DecentralizedDamping::cost_ratio, "J(c) / J_LQR.")
      .def_readonly("closed_loop_max_real", &DecentralizedDamping::closed_loop_max_real)
      .def_readonly("speed", &DecentralizedDamping::speed);

  py::class_<LocalityRow>(module, "LocalityRow", "The results of one case on one mesh.")
      .def_readonly("case_name", &LocalityRow::case_name)
      .def_readonly("elements", &LocalityRow::elements)
      .def_readonly("node_spacing_m", &LocalityRow::node_spacing_m)
      .def_readonly("care_relative_residual", &LocalityRow::care_relative_residual)
      .def_readonly("J_lqr", &LocalityRow::J_lqr, "x0^T P x0.")
      .def_readonly("lqr_speed", &LocalityRow::lqr_speed)
      .def_readonly("bands", &LocalityRow::bands, "One per half width.")
      .def_readonly("displacement", &LocalityRow::displacement, "Locality of F_1.")
      .def_readonly("velocity", &LocalityRow::velocity, "Locality of F_2.")
      .def_readonly("displacement_asymmetry", &LocalityRow::displacement_asymmetry,
                    "||F_1 - F_1^T|| / ||F_1|| with one input per free DOF (NaN otherwise).")
      .def_readonly("decentralized", &LocalityRow::decentralized)
      .def(
          "bands_table", [](const LocalityRow& row) { return band_table(row.bands); },
          "The bands as a dict of 1-D arrays (band_table).");

  def_study_run(module, "run_locality_study", &studies::run_locality_study, kRunLocalityStudyDoc,
                defaults);

  module.def(
      "decentralized_rate_gain",
      [](const studies::BeamStudy& study) { return studies::decentralized_rate_gain(study); },
      "The nodal rate gain of u = -c w_t for c = 1 (inputs x free DOFs): I for a control "
      "field, M for nodal loads, L_u^T for point forces.",
      "study"_a);
}

}  // namespace beamlqr::python
