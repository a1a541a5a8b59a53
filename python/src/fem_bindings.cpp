// The finite element beam in SI units (beamlqr/fem/): parameters, boundary conditions, the
// sparse M and K (scipy.sparse.csc_matrix) and the modal model.

#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <string>
#include <vector>

#include "array_arguments.hpp"
#include "beamlqr/fem/beam_model.hpp"
#include "beamlqr/fem/beam_parameters.hpp"
#include "beamlqr/fem/boundary_condition.hpp"
#include "beamlqr/fem/convergence.hpp"
#include "beamlqr/fem/modal_model.hpp"
#include "bindings.hpp"
#include "study_options.hpp"

namespace py = pybind11;
using namespace pybind11::literals;

namespace beamlqr::python {
namespace {

using fem::BeamModel;
using fem::BeamParameters;
using fem::ModalModel;

std::string parameters_repr(const BeamParameters& p) {
  return "BeamParameters(length=" + py::repr(py::float_(p.length)).cast<std::string>() +
         ", width=" + py::repr(py::float_(p.width)).cast<std::string>() +
         ", thickness=" + py::repr(py::float_(p.thickness)).cast<std::string>() +
         ", density=" + py::repr(py::float_(p.density)).cast<std::string>() +
         ", youngs_modulus=" + py::repr(py::float_(p.youngs_modulus)).cast<std::string>() +
         ", damping_ratio=" + py::repr(py::float_(p.damping_ratio)).cast<std::string>() +
         ", elements=" + std::to_string(p.elements) + ")";
}

constexpr const char* kBeamModelDoc =
    R"doc(Mass M and stiffness K of the Hermite finite element beam on its free DOFs (paper eq. 33).

Global DOF 2i is the deflection w at node i, 2i+1 the slope dw/dx (nodes 0..N_e at
x_i = i L / N_e); the DOFs the end supports hold at zero are removed, the rest keep their
global order. boundary_condition: 'clamped-clamped', 'clamped-free' or 'pinned-pinned'.
Raises ValueError if the parameters fail BeamParameters.validate().)doc";

constexpr const char* kModalModelDoc =
    R"doc(Solves (K - omega^2 M) phi = 0 (paper eq. 33) for the lowest `modes` modes (-1: all).

Solved as M phi = mu K phi, mu = 1/omega^2 (Cholesky factor of K, dense symmetric
eigensolver), so that the lowest modes keep full relative accuracy. Each shape is signed so
that its largest |w| is positive. normalization: 'mass' (Phi^T M Phi = I) or 'unit-max'
(max |w| over the nodes = 1).
Raises ValueError unless modes is -1 or in 1..free DOFs, or for normalization 'paper' (the
analytic modes' only); beamlqr.NumericalError if K is not
positive definite or the eigensolver fails.)doc";

}  // namespace

void bind_fem(py::module_& module) {
  const BeamParameters defaults;
  py::class_<BeamParameters>(
      module, "BeamParameters",
      "Geometry, material and mesh of a homogeneous rectangular beam (SI units); the "
      "defaults are the seed paper's Table 1 (1 m x 0.1 m x 1 mm strip, 10 kg/m^3, 0.1 GPa, "
      "modal damping 5e-5) with 50 elements.")
      .def(py::init([](double length, double width, double thickness, double density,
                       double youngs_modulus, double damping_ratio, int elements) {
             return BeamParameters{length,         width,         thickness, density,
                                   youngs_modulus, damping_ratio, elements};
           }),
           py::kw_only(), "length"_a = defaults.length, "width"_a = defaults.width,
           "thickness"_a = defaults.thickness, "density"_a = defaults.density,
           "youngs_modulus"_a = defaults.youngs_modulus, "damping_ratio"_a = defaults.damping_ratio,
           "elements"_a = defaults.elements)
      .def_readwrite("length", &BeamParameters::length, "L, m.")
      .def_readwrite("width", &BeamParameters::width, "b, m.")
      .def_readwrite("thickness", &BeamParameters::thickness, "h, m.")
      .def_readwrite("density", &BeamParameters::density, "rho, kg/m^3.")
      .def_readwrite("youngs_modulus", &BeamParameters::youngs_modulus, "E, Pa.")
      .def_readwrite("damping_ratio", &BeamParameters::damping_ratio,
                     "zeta, the same modal damping ratio for every mode.")
      .def_readwrite("elements", &BeamParameters::elements, "N_e, number of equal elements.")
      .def("validate", &BeamParameters::validate,
           "Checks every field: finite and positive (damping ratio: >= 0), at least one "
           "element.\n\nRaises ValueError naming the first bad field and its value.")
      .def_property_readonly("area", &BeamParameters::area, "A = b h, m^2.")
      .def_property_readonly("second_moment", &BeamParameters::second_moment,
                             "I = b h^3 / 12, m^4.")
      .def_property_readonly("bending_stiffness", &BeamParameters::bending_stiffness, "EI, N m^2.")
      .def_property_readonly("mass_per_length", &BeamParameters::mass_per_length, "rho A, kg/m.")
      .def_property_readonly("element_length", &BeamParameters::element_length, "L / N_e, m.")
      .def("__repr__", &parameters_repr);

  py::class_<BeamModel>(module, "BeamModel", kBeamModelDoc)
      .def(py::init([](const BeamParameters& parameters, const std::string& boundary_condition) {
             return BeamModel(parameters, fem::parse_boundary_condition(boundary_condition));
           }),
           "parameters"_a = BeamParameters{}, "boundary_condition"_a = "clamped-clamped")
      .def("mass", &BeamModel::mass,
           "M on the free DOFs, symmetric positive definite (scipy.sparse.csc_matrix, a copy).")
      .def("stiffness", &BeamModel::stiffness,
           "K on the free DOFs, symmetric positive definite (scipy.sparse.csc_matrix, a copy).")
      .def_property_readonly("free_dofs", &BeamModel::free_dofs, "Number of free DOFs.")
      .def_property_readonly("free_dof_indices", &BeamModel::free_dof_indices,
                             "Global index of each free DOF, ascending.")
      .def("free_index", &BeamModel::free_index,
           "Position in the free DOFs of global DOF `global_dof`, or -1 if a support removed "
           "it.\n\nRaises ValueError unless 0 <= global_dof < 2 (N_e + 1).",
           "global_dof"_a)
      .def("node_position", &BeamModel::node_position,
           "x_i = i L / N_e, m.\n\nRaises ValueError unless 0 <= node <= N_e.", "node"_a)
      // A copy: writing to a view of the model's parameters would not reassemble M and K.
      .def_property_readonly(
          "parameters", [](const BeamModel& model) { return model.parameters(); },
          "The parameters the model was built from (a copy).")
      .def_property_readonly("boundary_condition", [](const BeamModel& model) {
        return std::string(fem::to_string(model.boundary_condition()));
      });

  py::class_<ModalModel>(module, "ModalModel", "The modal model of paper eqs. 33-35.")
      .def_readonly("frequencies", &ModalModel::frequencies, "omega_i, rad/s, ascending.")
      .def_readonly("shapes", &ModalModel::shapes, "Phi, free DOFs x modes.")
      .def_readonly("modal_mass", &ModalModel::modal_mass,
                    "diag(Phi^T M Phi): ones when mass-normalized.")
      .def_readonly("damping_ratios", &ModalModel::damping_ratios, "zeta_i.");

  module.def(
      "compute_modal_model",
      [](const BeamModel& model, int modes, const std::string& normalization) {
        const fem::ModalOptions options{modes, mode_normalization_argument(normalization)};
        const py::gil_scoped_release release;
        return fem::compute_modal_model(model, options);
      },
      kModalModelDoc, "model"_a, "modes"_a = -1,
      "normalization"_a = to_string(fem::ModeNormalization::MassNormalized));

  module.def(
      "fitted_convergence_order",
      [](py::object element_lengths, py::object errors) {
        const Eigen::VectorXd h = vector_argument(element_lengths, "element_lengths");
        const Eigen::VectorXd e = vector_argument(errors, "errors");
        return fem::fitted_convergence_order(std::vector<double>(h.data(), h.data() + h.size()),
                                             std::vector<double>(e.data(), e.data() + e.size()));
      },
      "Least-squares slope p of log(error) against log(element length), error ~ C h^p: the "
      "observed order of convergence (Roache 1998, ch. 5); Hermite elements give p = 4 for "
      "the frequencies.\n\nRaises ValueError on fewer than two points, sizes that differ, a "
      "non-positive or non-finite value, or all element lengths equal.",
      "element_lengths"_a, "errors"_a);

  module.def("frequency_rounding_bound", &fem::frequency_rounding_bound,
             "Worst-case relative frequency change when every stiffness entry is perturbed by "
             "one unit roundoff (first-order perturbation, Wilkinson 1965): the level below "
             "which a discretisation error cannot be measured.",
             "model"_a, "modal"_a);

  module.def(
      "modal_assurance_criterion",
      [](py::object a, py::object b) {
        return fem::modal_assurance_criterion(vector_argument(a, "a"), vector_argument(b, "b"));
      },
      "MAC(a, b) = (a^T b)^2 / ((a^T a)(b^T b)) in [0, 1] (Allemang & Brown 1982).\n\nRaises "
      "ValueError on different sizes, empty or zero vectors.",
      "a"_a, "b"_a);
}

}  // namespace beamlqr::python
