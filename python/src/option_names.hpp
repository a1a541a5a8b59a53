#pragma once
// The library's enumerations as the lower-case names its command line and summary.json use
// ("schur", "clamped-clamped", ...): a Python option is one of these strings.

#include <pybind11/pybind11.h>

#include <array>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

namespace beamlqr::python {

/// The enumerator among `values` whose library name, to_string(value) (found by argument-
/// dependent lookup), is `text`: the names come from the library, never from this module.
/// @throws pybind11::value_error naming the argument, the text and the accepted names.
template <class Enum, std::size_t N>
[[nodiscard]] Enum parse_named(const std::string& text, const char* argument,
                               const std::array<Enum, N>& values) {
  std::string accepted;
  for (const Enum value : values) {
    const std::string name = to_string(value);
    if (text == name) return value;
    accepted += (accepted.empty() ? "'" : ", '") + name + "'";
  }
  throw pybind11::value_error(std::string(argument) + " must be one of " + accepted + ", got '" +
                              text + "'");
}

/// The result of `parse(text)`, a library parser, with its std::invalid_argument turned into a
/// ValueError that starts with the Python field it came from ("costs: unknown field cost ...").
template <class Parse>
[[nodiscard]] auto parse_field(const char* field, const std::string& text, const Parse& parse) {
  try {
    return parse(text);
  } catch (const std::invalid_argument& error) {
    throw pybind11::value_error(std::string(field) + ": " + error.what());
  }
}

/// parse_field over a list of names.
template <class Parse>
[[nodiscard]] auto parse_field_list(const char* field, const std::vector<std::string>& texts,
                                    const Parse& parse) {
  std::vector<decltype(parse(std::string()))> values;
  for (const std::string& text : texts) values.push_back(parse_field(field, text, parse));
  return values;
}

/// The library names of `values` (to_string of each).
template <class Value>
[[nodiscard]] std::vector<std::string> names_of(const std::vector<Value>& values) {
  std::vector<std::string> names;
  for (const Value& value : values) names.emplace_back(to_string(value));
  return names;
}

}  // namespace beamlqr::python
