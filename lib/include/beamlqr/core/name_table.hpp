#pragma once
/// @file
/// One name table per enum: a constexpr list of its enumerators beside the enum and a
/// `to_string` for each; parse_name inverts it, so that every front end (the command line,
/// the Python module and its type stub) reads the names from the library.

#include <array>
#include <cstddef>
#include <stdexcept>
#include <string>

namespace beamlqr {

/// The enumerator of `values` whose to_string is `text`.
/// @throws std::invalid_argument "unknown <what> '<text>' (expected 'a', 'b' or 'c')".
template <class Enum, std::size_t N>
[[nodiscard]] Enum parse_name(const std::string& text, const std::array<Enum, N>& values,
                              const std::string& what) {
  std::string names;
  for (std::size_t i = 0; i < N; ++i) {
    if (text == to_string(values[i])) return values[i];
    names += (i == 0       ? "'"
              : i + 1 == N ? " or '"
                           : ", '") +
             std::string(to_string(values[i])) + "'";
  }
  throw std::invalid_argument("unknown " + what + " '" + text + "' (expected " + names + ")");
}

}  // namespace beamlqr
