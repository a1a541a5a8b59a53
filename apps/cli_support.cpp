#include "cli_support.hpp"

#include <charconv>
#include <cmath>
#include <sstream>

#include "beamlqr/core/error.hpp"

namespace beamlqr::cli {
namespace {

bool parse_double_exactly(const std::string& text, double& value) {
  const char* first = text.data();
  const char* last = first + text.size();
  const std::from_chars_result result = std::from_chars(first, last, value);
  return result.ec == std::errc() && result.ptr == last && std::isfinite(value);
}

std::vector<std::string> split_commas(const std::string& text) {
  std::vector<std::string> parts;
  std::stringstream stream(text);
  std::string part;
  while (std::getline(stream, part, ',')) parts.push_back(part);
  if (!text.empty() && text.back() == ',') parts.emplace_back();
  return parts;
}

}  // namespace

double parse_number(const std::string& text, const std::string& what) {
  const std::size_t slash = text.find('/');
  double value = 0.0;
  if (slash == std::string::npos) {
    if (parse_double_exactly(text, value)) return value;
  } else {
    double numerator = 0.0;
    double denominator = 0.0;
    if (parse_double_exactly(text.substr(0, slash), numerator) &&
        parse_double_exactly(text.substr(slash + 1), denominator) && denominator != 0.0)
      return numerator / denominator;
  }
  throw std::invalid_argument(what + ": '" + text + "' is not a number or a fraction p/q");
}

std::vector<double> parse_number_list(const std::string& text, const std::string& what) {
  const std::vector<std::string> parts = split_commas(text);
  require(!parts.empty(), what + ": empty list");
  std::vector<double> values;
  for (const std::string& part : parts) values.push_back(parse_number(part, what));
  return values;
}

std::vector<int> parse_positive_int_list(const std::string& text, const std::string& what) {
  const std::vector<std::string> parts = split_commas(text);
  require(!parts.empty(), what + ": empty list");
  std::vector<int> values;
  for (const std::string& part : parts) {
    int value = 0;
    const char* last = part.data() + part.size();
    const std::from_chars_result result = std::from_chars(part.data(), last, value);
    require(result.ec == std::errc() && result.ptr == last && !part.empty() && value >= 1,
            what + ": '" + part + "' is not a positive integer");
    values.push_back(value);
  }
  return values;
}

void write_summary(io::AtomicOutputDirectory& out, const nlohmann::json& summary) {
  out.write("summary.json", summary.dump(2) + "\n");
}

}  // namespace beamlqr::cli
