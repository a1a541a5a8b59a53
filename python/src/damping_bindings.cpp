// The damping of a beam as a model choice (beamlqr/core/damping_model.hpp): DampingKind, whose
// Python names are the library's text names with '-' as '_', and DampingModel with its text
// form "none", "modal:ZETA", ... (to_string, parse_damping_model).

#include <pybind11/pybind11.h>

#include <string>

#include "beamlqr/core/damping_model.hpp"
#include "bindings.hpp"

namespace py = pybind11;
using namespace pybind11::literals;

namespace beamlqr::python {
namespace {

// The library's name of `kind` ("kelvin-voigt") as a Python identifier ("kelvin_voigt").
std::string identifier(DampingKind kind) {
  std::string name = to_string(kind);
  for (char& c : name) {
    if (c == '-') c = '_';
  }
  return name;
}

constexpr const char* kDampingModelDoc =
    R"doc(A damping model diagonal in the undamped modes: x_i'' + gamma_i x_i' + omega_i^2 x_i = v_i.

gamma(omega) by kind: none 0; modal 2 ratio omega; external alpha; kelvin_voigt beta omega^2;
rayleigh alpha + beta omega^2. Units are those of the modes' time (SI on the FEM beam).
The constructor does not check the coefficients (validate() does); the static constructors
none(), modal(zeta), external(alpha), kelvin_voigt(beta) and rayleigh(alpha, beta) do, and
raise ValueError on a negative or non-finite coefficient. repr() is the text form that
parse_damping_model reads.)doc";

}  // namespace

void bind_damping(py::module_& module) {
  py::enum_<DampingKind> kinds(module, "DampingKind",
                               "Which damping model: none, modal (constant ratio), external "
                               "(alpha M), kelvin_voigt (beta K) or rayleigh (alpha M + beta K); "
                               "to_string gives the library's name ('kelvin-voigt').");
  for (const DampingKind value : kDampingKinds) kinds.value(identifier(value).c_str(), value);

  const DampingModel defaults;
  py::class_<DampingModel>(module, "DampingModel", kDampingModelDoc)
      .def(py::init([](DampingKind kind, double ratio, double alpha, double beta) {
             return DampingModel{kind, ratio, alpha, beta};
           }),
           py::kw_only(), "kind"_a = defaults.kind, "ratio"_a = defaults.ratio,
           "alpha"_a = defaults.alpha, "beta"_a = defaults.beta)
      .def_readwrite("kind", &DampingModel::kind)
      .def_readwrite("ratio", &DampingModel::ratio, "zeta (modal).")
      .def_readwrite("alpha", &DampingModel::alpha,
                     "1/s: the mass-proportional part (external, rayleigh).")
      .def_readwrite("beta", &DampingModel::beta,
                     "s: the stiffness-proportional part (kelvin_voigt, rayleigh).")
      .def_static("none", &DampingModel::none, "No damping.")
      .def_static("modal", &DampingModel::modal, "The constant modal damping ratio zeta.", "zeta"_a)
      .def_static("external", &DampingModel::external, "Viscous damping alpha M.", "alpha"_a)
      .def_static("kelvin_voigt", &DampingModel::kelvin_voigt, "Internal damping beta K.", "beta"_a)
      .def_static("rayleigh", &DampingModel::rayleigh, "alpha M + beta K.", "alpha"_a, "beta"_a)
      .def("validate", &DampingModel::validate,
           "Raises ValueError unless the coefficients the kind uses are finite and >= 0 and "
           "the others are 0.")
      .def("modal_coefficient", &DampingModel::modal_coefficient,
           "gamma(omega) of a mode of frequency omega >= 0: twice its damping ratio times omega.",
           "omega"_a)
      .def("in_time_unit", &DampingModel::in_time_unit,
           "The same model on a time axis t = time_scale tau: alpha T, beta / T, zeta "
           "unchanged (SI damping on the normalised beam with T = L^2 sqrt(rho A / EI)).",
           "time_scale"_a)
      .def("__eq__",
           [](const DampingModel& a, const DampingModel& b) {
             return a.kind == b.kind && a.ratio == b.ratio && a.alpha == b.alpha &&
                    a.beta == b.beta;
           })
      .def("__repr__", [](const DampingModel& model) { return to_string(model); });

  module.def(
      "to_string", [](const DampingModel& model) { return to_string(model); },
      "The text form of a damping model ('none', 'modal:ZETA', 'external:ALPHA', "
      "'kelvin-voigt:BETA', 'rayleigh:ALPHA,BETA', shortest round-trip numbers), or the name "
      "of a DampingKind ('none', 'modal', 'external', 'kelvin-voigt', 'rayleigh').",
      "model"_a);
  module.def(
      "to_string", [](DampingKind kind) { return std::string(to_string(kind)); }, "kind"_a);
  module.def("parse_damping_model", &parse_damping_model,
             "The damping model of a text form of to_string (decimal numbers).\n\nRaises "
             "ValueError naming the text on an unknown kind or a missing, extra, malformed, "
             "non-finite or negative coefficient.",
             "text"_a);
  module.def("parse_damping_kind", &parse_damping_kind,
             "The DampingKind named 'none', 'modal', 'external', 'kelvin-voigt' or "
             "'rayleigh'.\n\nRaises ValueError naming the text otherwise.",
             "text"_a);
}

}  // namespace beamlqr::python
