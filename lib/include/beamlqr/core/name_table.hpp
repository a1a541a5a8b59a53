#pragma once
/// @file
/// One name table per enum: a constexpr list of its enumerators beside the enum and a
/// `to_string` for each; parse_name inverts it, so that every front end (the command line,
/// the Python module and its type stub) reads the names from the library. A variant of value
/// types (studies' layouts, controllers) is named by its alternatives' defaults the same way.

#include <array>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <utility>
#include <variant>
#include <vector>

namespace beamlqr {

/// "'a', 'b' or 'c'".
[[nodiscard]] inline std::string quoted_names(const std::vector<std::string>& names) {
  std::string text;
  for (std::size_t i = 0; i < names.size(); ++i) {
    text += (i == 0 ? "'" : i + 1 == names.size() ? " or '" : ", '") + names[i] + "'";
  }
  return text;
}

/// to_string of each of `values`, in order.
template <class Enum, std::size_t N>
[[nodiscard]] std::vector<std::string> names_of(const std::array<Enum, N>& values) {
  std::vector<std::string> names;
  for (const Enum value : values) names.emplace_back(to_string(value));
  return names;
}

/// The enumerator of `values` whose to_string is `text`.
/// @throws std::invalid_argument "unknown <what> '<text>' (expected 'a', 'b' or 'c')".
template <class Enum, std::size_t N>
[[nodiscard]] Enum parse_name(const std::string& text, const std::array<Enum, N>& values,
                              const std::string& what) {
  for (const Enum value : values)
    if (text == to_string(value)) return value;
  throw std::invalid_argument("unknown " + what + " '" + text + "' (expected " +
                              quoted_names(names_of(values)) + ")");
}

namespace detail {

template <class Variant, std::size_t... I>
std::vector<std::string> alternative_names(std::index_sequence<I...>) {
  return {std::string(to_string(Variant(std::in_place_index<I>)))...};
}

// Alternative `index` of `Variant` with its default settings.
template <class Variant, std::size_t... I>
Variant default_alternative(std::size_t index, std::index_sequence<I...>) {
  Variant value;
  ((index == I ? void(value.template emplace<I>()) : void()), ...);
  return value;
}

}  // namespace detail

/// to_string of each alternative of `Variant` with its default settings, in order.
template <class Variant>
[[nodiscard]] std::vector<std::string> alternative_names() {
  return detail::alternative_names<Variant>(
      std::make_index_sequence<std::variant_size_v<Variant>>());
}

/// The alternative of `Variant`, with its default settings, whose to_string is `text`.
/// @throws std::invalid_argument as parse_name.
template <class Variant>
[[nodiscard]] Variant parse_alternative(const std::string& text, const std::string& what) {
  const std::vector<std::string> names = alternative_names<Variant>();
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (text == names[i]) {
      return detail::default_alternative<Variant>(
          i, std::make_index_sequence<std::variant_size_v<Variant>>());
    }
  }
  throw std::invalid_argument("unknown " + what + " '" + text + "' (expected " +
                              quoted_names(names) + ")");
}

}  // namespace beamlqr
