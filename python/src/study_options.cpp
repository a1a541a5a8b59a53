#include "study_options.hpp"

#include <pybind11/stl.h>

#include <cstddef>
#include <utility>
#include <variant>
#include <vector>

#include "option_names.hpp"

namespace py = pybind11;

namespace beamlqr::python {
namespace {

// Alternative I of `Variant` with its default settings.
template <class Variant, std::size_t I>
Variant default_alternative() {
  return Variant(std::in_place_index<I>);
}

// "NodalLoads, ControlField or PointForces" and "'nodal', 'field', 'point'": the Python
// classes of the alternatives and their library names (to_string of each default).
template <class Variant, std::size_t... I>
std::pair<std::string, std::string> alternatives_text(std::index_sequence<I...>) {
  constexpr std::size_t n = sizeof...(I);
  std::string classes, names;
  const auto add = [&](std::size_t index, const std::string& class_name, const char* name) {
    classes += (index == 0 ? "" : index + 1 == n ? " or " : ", ") + class_name;
    names += (index == 0 ? "'" : ", '") + std::string(name) + "'";
  };
  (add(I, py::str(py::type::of<std::variant_alternative_t<I, Variant>>().attr("__name__")),
       to_string(default_alternative<Variant, I>())),
   ...);
  return {classes, names};
}

template <class Variant>
std::pair<std::string, std::string> alternatives_text() {
  return alternatives_text<Variant>(std::make_index_sequence<std::variant_size_v<Variant>>());
}

// "'a', 'b', 'c'".
std::string quoted_list(const std::vector<std::string>& names) {
  std::string text;
  for (const std::string& name : names) text += (text.empty() ? "'" : ", '") + name + "'";
  return text;
}

// `value` as a Variant: a str through `parse` (a library parser that throws
// std::invalid_argument), else an object of one of the alternatives' classes; `names` lists
// the names `parse` accepts, for the message.
template <class Variant, class Parse>
Variant variant_argument(py::handle value, const char* field, const Parse& parse,
                         const std::string& names) {
  if (py::isinstance<py::str>(value)) return parse_field(field, value.cast<std::string>(), parse);
  try {
    return value.cast<Variant>();
  } catch (const py::cast_error&) {
    throw py::type_error(std::string(field) + " must be a " + alternatives_text<Variant>().first +
                         ", or one of " + names + "; got an object of type " +
                         py::str(value.get_type().attr("__name__")).cast<std::string>());
  }
}

}  // namespace

control::CareMethod parse_care_method(const std::string& text) {
  return parse_named(text, "method", control::kCareMethods);
}

ModeNormalization mode_normalization_argument(const std::string& text) {
  return parse_named(text, "normalization", kModeNormalizations);
}

studies::ActuatorLayout layout_argument(py::handle value, const char* field) {
  using Layout = studies::ActuatorLayout;
  return variant_argument<Layout>(value, field, &studies::parse_actuator_layout,
                                  alternatives_text<Layout>().second);
}

studies::StudyCost cost_argument(py::handle value, const char* field) {
  // The field costs share one alternative: the library's table names each kind.
  return variant_argument<studies::StudyCost>(value, field, &studies::parse_study_cost,
                                              quoted_list(studies::study_cost_names()));
}

studies::StudyController controller_argument(py::handle value, const char* field) {
  using Controller = studies::StudyController;
  return variant_argument<Controller>(value, field, &studies::parse_study_controller,
                                      alternatives_text<Controller>().second);
}

}  // namespace beamlqr::python
