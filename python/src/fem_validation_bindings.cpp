// The finite element beam validated against the analytic spectra and modes, spec -> run ->
// result (beamlqr/studies/fem_validation_study.hpp): what the `beamlqr fem` subcommand runs
// and writes. SI units.

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <string>
#include <utility>
#include <vector>

#include "beamlqr/studies/fem_validation_study.hpp"
#include "bindings.hpp"
#include "option_names.hpp"
#include "record_table.hpp"
#include "study_bindings_common.hpp"

namespace py = pybind11;
using namespace pybind11::literals;

namespace beamlqr::python {
namespace {

using studies::FemConvergenceSample;
using studies::FemValidationResult;
using studies::FemValidationSpec;

constexpr const char* kFemValidationSpecDoc =
    R"doc(What the FEM validation study computes; the defaults are the paper's beam.

parameters: the beam of the frequency table and the shapes; boundary_condition:
'clamped-clamped', 'clamped-free' or 'pinned-pinned'; modes: kept on the main mesh (-1: all);
convergence_elements: the meshes of the convergence study (the other parameters as
`parameters`), each 1..2000; convergence_modes: the modes whose order is fitted, >= 1.)doc";

constexpr const char* kRunFemValidationDoc =
    R"doc(Runs the FEM validation: the FEM beam's frequencies and shapes against the analytic ones.

The main mesh's modal model against the analytic spectrum omega_n = k_n^2 sqrt(EI / (rho A))
/ L^2, each convergence mesh's lowest modes, their fitted order (Hermite cubics: 4), and the
MAC and shape overlay of the clamped-clamped beam. Dense O(N_e^3) per mesh. Releases the
GIL. Raises ValueError when spec.validate() does, when spec.modes exceeds the main mesh's
free DOFs or a convergence mesh has fewer than convergence_modes modes;
beamlqr.NumericalError if a modal solve fails.)doc";

py::dict convergence_table(const FemValidationResult& result) {
  return RecordTable<FemConvergenceSample>(result.convergence)
      .integer("elements", [](const FemConvergenceSample& s) { return s.elements; })
      .real("element_length_m", [](const FemConvergenceSample& s) { return s.element_length_m; })
      .integer("mode", [](const FemConvergenceSample& s) { return s.mode; })
      .real("omega_fem", [](const FemConvergenceSample& s) { return s.omega_fem; })
      .real("omega_analytic", [](const FemConvergenceSample& s) { return s.omega_analytic; })
      .real("relative_error", [](const FemConvergenceSample& s) { return s.relative_error; })
      .real("rounding_bound", [](const FemConvergenceSample& s) { return s.rounding_bound; })
      .flag("in_fit", [](const FemConvergenceSample& s) { return s.in_fit; })
      .dict();
}

}  // namespace

void bind_fem_validation(py::module_& module) {
  const FemValidationSpec defaults;
  py::class_<FemValidationSpec>(module, "FemValidationSpec", kFemValidationSpecDoc)
      .def(py::init([](const fem::BeamParameters& parameters, const std::string& boundary_condition,
                       int modes, std::vector<int> convergence_elements, int convergence_modes) {
             FemValidationSpec spec;
             spec.parameters = parameters;
             spec.boundary_condition = parse_field("boundary_condition", boundary_condition,
                                                   &fem::parse_boundary_condition);
             spec.modes = modes;
             spec.convergence_elements = std::move(convergence_elements);
             spec.convergence_modes = convergence_modes;
             return spec;
           }),
           py::kw_only(), "parameters"_a = defaults.parameters,
           "boundary_condition"_a = fem::to_string(defaults.boundary_condition),
           "modes"_a = defaults.modes, "convergence_elements"_a = defaults.convergence_elements,
           "convergence_modes"_a = defaults.convergence_modes)
      .def_readwrite("parameters", &FemValidationSpec::parameters)
      .def_property(
          "boundary_condition",
          [](const FemValidationSpec& spec) {
            return std::string(fem::to_string(spec.boundary_condition));
          },
          [](FemValidationSpec& spec, const std::string& text) {
            spec.boundary_condition =
                parse_field("boundary_condition", text, &fem::parse_boundary_condition);
          })
      .def_readwrite("modes", &FemValidationSpec::modes, "-1 for all, else 1..free DOFs.")
      .def_readwrite("convergence_elements", &FemValidationSpec::convergence_elements)
      .def_readwrite("convergence_modes", &FemValidationSpec::convergence_modes)
      .def("validate", &FemValidationSpec::validate,
           "Raises ValueError naming the first bad field and its value (counts above a mesh's "
           "free DOFs are reported by run_fem_validation_study).");

  py::class_<FemConvergenceSample>(module, "FemConvergenceSample",
                                   "One (mesh, mode) pair of the convergence study.")
      .def_readonly("elements", &FemConvergenceSample::elements)
      .def_readonly("element_length_m", &FemConvergenceSample::element_length_m)
      .def_readonly("mode", &FemConvergenceSample::mode, "n, from 1.")
      .def_readonly("omega_fem", &FemConvergenceSample::omega_fem, "rad/s.")
      .def_readonly("omega_analytic", &FemConvergenceSample::omega_analytic, "rad/s.")
      .def_readonly("relative_error", &FemConvergenceSample::relative_error,
                    "|omega_fem / omega_analytic - 1|.")
      .def_readonly("rounding_bound", &FemConvergenceSample::rounding_bound,
                    "frequency_rounding_bound of the mode.")
      .def_readonly("in_fit", &FemConvergenceSample::in_fit,
                    "Used by the order fit: k_n h / L <= 1 and the error at least ten times "
                    "the rounding bound.");

  py::class_<FemValidationResult>(module, "FemValidationResult",
                                  "Every number the FEM validation reports (SI; shapes "
                                  "mass-normalised, 1/sqrt(kg)).")
      .def_readonly("spec", &FemValidationResult::spec)
      .def_readonly("omega_fem", &FemValidationResult::omega_fem,
                    "Every kept mode of the main mesh, rad/s.")
      .def_readonly("omega_analytic", &FemValidationResult::omega_analytic,
                    "k_n^2 sqrt(EI / (rho A)) / L^2, rad/s.")
      .def_readonly("relative_error", &FemValidationResult::relative_error,
                    "omega_fem / omega_analytic - 1, signed.")
      .def_readonly("rounding_bound", &FemValidationResult::rounding_bound)
      .def_readonly("convergence", &FemValidationResult::convergence,
                    "Mesh by mesh (spec order), modes 1..convergence_modes within each.")
      .def_readonly("convergence_order", &FemValidationResult::convergence_order,
                    "Fitted p of error ~ C h^p per mode on the in_fit samples (NaN with fewer "
                    "than two element lengths).")
      .def_readonly("mac", &FemValidationResult::mac,
                    "MAC of the first min(10, kept) shapes with the analytic ones "
                    "(clamped-clamped only, else empty).")
      .def_readonly("overlay_positions_m", &FemValidationResult::overlay_positions_m)
      .def_readonly("overlay_fem", &FemValidationResult::overlay_fem,
                    "Hermite-interpolated deflection of the first min(4, kept) modes.")
      .def_readonly("overlay_analytic", &FemValidationResult::overlay_analytic,
                    "h_n(x/L) / sqrt(rho A L) signed like the FEM shape (clamped-clamped only, "
                    "else no columns).")
      .def("has_analytic_shapes", &FemValidationResult::has_analytic_shapes,
           "True when the boundary condition has analytic shapes (mac and overlay_analytic).")
      .def("convergence_table", &convergence_table,
           "The convergence rows as a dict of 1-D arrays: 'elements', 'mode' (int), "
           "'element_length_m', 'omega_fem', 'omega_analytic', 'relative_error', "
           "'rounding_bound', 'in_fit' (bool).");

  def_study_run(module, "run_fem_validation_study", &studies::run_fem_validation_study,
                kRunFemValidationDoc, defaults);
}

}  // namespace beamlqr::python
