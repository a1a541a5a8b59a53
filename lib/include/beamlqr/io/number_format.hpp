#pragma once
/// @file
/// Text form of doubles that reads back to the same double.

#include <string>

namespace beamlqr::io {

/// Shortest decimal text that round-trips to `value` (std::to_chars); "nan", "inf" and
/// "-inf" for non-finite values, so that a CSV never hides them.
[[nodiscard]] std::string format_double(double value);

}  // namespace beamlqr::io
