#pragma once
/// @file
/// Detail interface of the control module (not a stable API; shared with the distributed module):
/// short number text for error messages.

#include <sstream>
#include <string>

namespace beamlqr::control::detail {

/// `value` with four significant digits ("1.234e-05"), for messages only.
inline std::string to_text(double value) {
  std::ostringstream stream;
  stream.precision(4);
  stream << value;
  return stream.str();
}

}  // namespace beamlqr::control::detail
