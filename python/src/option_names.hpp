#pragma once
// The library's enumerations as the lower-case names its command line and summary.json use
// ("schur", "clamped-clamped", ...): a Python option is one of these strings.

#include <pybind11/pybind11.h>

#include <initializer_list>
#include <string>
#include <utility>

namespace beamlqr::python {

/// The enumerator whose name is `text`, among `choices`.
/// @throws pybind11::value_error naming the argument, the text and the accepted names.
template <class Enum>
[[nodiscard]] Enum parse_option(const std::string& text, const char* argument,
                                std::initializer_list<std::pair<const char*, Enum>> choices) {
  std::string accepted;
  for (const auto& [name, value] : choices) {
    if (text == name) return value;
    accepted += (accepted.empty() ? "'" : ", '") + std::string(name) + "'";
  }
  throw pybind11::value_error(std::string(argument) + " must be one of " + accepted + ", got '" +
                              text + "'");
}

}  // namespace beamlqr::python
