#include "beamlqr/io/number_format.hpp"

#include <array>
#include <charconv>
#include <cmath>

namespace beamlqr::io {

std::string format_double(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  std::array<char, 32> buffer{};  // 24 characters suffice for any shortest double
  const std::to_chars_result result =
      std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
  return std::string(buffer.data(), result.ptr);
}

}  // namespace beamlqr::io
