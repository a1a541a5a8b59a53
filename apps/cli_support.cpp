#include "cli_support.hpp"

#include <charconv>
#include <cmath>
#include <limits>
#include <sstream>

#include "beamlqr/core/error.hpp"
#include "beamlqr/io/number_format.hpp"
#include "time_estimate.hpp"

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

// What is wrong with `text` as a decimal int (empty if nothing), and its value.
std::string decimal_int_problem(const std::string& text, int& value) {
  const char* last = text.data() + text.size();
  const std::from_chars_result result = std::from_chars(text.data(), last, value, 10);
  if (text.empty() || result.ptr != last || result.ec == std::errc::invalid_argument)
    return "'" + text + "' is not a decimal integer";
  if (result.ec != std::errc()) return text + " is out of range";
  return {};
}

// The option `name` of `sub` read by parse_number, then checked by `check` (if any).
template <typename Value>
CLI::Option* add_parsed_real(CLI::App* sub, const std::string& name, Value& value,
                             const std::string& description,
                             void (*check)(double, const std::string&, const std::string&)) {
  const std::string what = sub->get_name() + " " + name;
  return sub
      ->add_option_function<std::string>(
          name,
          [&value, what, check](const std::string& text) {
            const double parsed = parse_number(text, what);
            if (check != nullptr) check(parsed, text, what);
            value = parsed;
          },
          description)
      ->type_name("REAL");
}

void require_positive(double value, const std::string& text, const std::string& what) {
  require(value > 0.0, what + ": '" + text + "' is not positive");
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
        parse_double_exactly(text.substr(slash + 1), denominator) && denominator != 0.0) {
      // As a decimal beyond the range is refused, so is a quotient that leaves it.
      const double quotient = numerator / denominator;
      require(std::isfinite(quotient), what + ": '" + text + "' overflows the double range");
      require(quotient != 0.0 || numerator == 0.0,
              what + ": '" + text + "' underflows the double range to 0");
      return quotient;
    }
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

CLI::Option* add_real_option(CLI::App* sub, const std::string& name, double& value,
                             const std::string& description) {
  CLI::Option* option = add_parsed_real(sub, name, value, description, nullptr);
  // An infinite default ("no limit") cannot be typed: the help shows none.
  if (std::isfinite(value)) option->default_str(io::format_double(value));
  return option;
}

CLI::Option* add_real_option(CLI::App* sub, const std::string& name, std::optional<double>& value,
                             const std::string& description) {
  return add_parsed_real(sub, name, value, description, nullptr);
}

int parse_decimal_int(const std::string& text, const std::string& what) {
  int value = 0;
  const std::string problem = decimal_int_problem(text, value);
  require(problem.empty(), what + ": " + problem);
  return value;
}

CLI::Validator decimal_integer() {
  return CLI::Validator(
      [](std::string& text) {
        int value = 0;
        std::string problem = decimal_int_problem(text, value);
        if (problem.empty()) text = std::to_string(value);
        return problem;
      },
      "", "decimal integer");
}

std::vector<int> parse_int_list(const std::string& text, const std::string& what, int minimum,
                                int maximum) {
  const std::vector<std::string> parts = split_commas(text);
  require(!parts.empty(), what + ": empty list");
  std::string range =
      "an integer in [" + std::to_string(minimum) + ", " + std::to_string(maximum) + "]";
  if (maximum == std::numeric_limits<int>::max())
    range = minimum == 1 ? "a positive integer" : "an integer >= " + std::to_string(minimum);
  std::vector<int> values;
  for (const std::string& part : parts) {
    const int value = parse_decimal_int(part, what);
    require(value >= minimum && value <= maximum, what + ": '" + part + "' is not " + range);
    values.push_back(value);
  }
  return values;
}

std::vector<int> parse_positive_int_list(const std::string& text, const std::string& what) {
  return parse_int_list(text, what, 1, std::numeric_limits<int>::max());
}

void add_max_memory_option(CLI::App* sub, double& limit_gib) {
  limit_gib = kDefaultMaxMemoryGib;
  add_parsed_real(sub, "--max-memory", limit_gib,
                  "refuse a run whose estimated memory exceeds this many GiB", require_positive)
      ->default_str(io::format_double(limit_gib));
}

void require_memory(double estimate_bytes, double limit_gib, const std::string& what) {
  constexpr double kGib = 1024.0 * 1024.0 * 1024.0;
  std::ostringstream message;
  message.precision(3);
  message << what << ": needs an estimated " << estimate_bytes / kGib
          << " GiB of memory, above the limit of " << limit_gib
          << " GiB (--max-memory GIB raises it)";
  require(estimate_bytes <= limit_gib * kGib, message.str());
}

void add_max_time_option(CLI::App* sub, double& limit_seconds) {
  limit_seconds = kDefaultMaxTimeSeconds;
  add_parsed_real(sub, "--max-time", limit_seconds,
                  "refuse a run whose estimated time on one core exceeds this many seconds",
                  require_positive)
      ->default_str(io::format_double(limit_seconds));
}

void require_time(double estimate_seconds, double limit_seconds, const std::string& what) {
  require(estimate_seconds <= limit_seconds,
          what + ": estimated to take about " + format_duration(estimate_seconds) +
              " on one core, above the limit of " + io::format_double(limit_seconds) + " s" +
              " (--max-time SECONDS raises it)");
}

void write_summary(io::AtomicOutputDirectory& out, nlohmann::json summary,
                   const ResourceEstimate& estimate) {
  summary["estimate"] = {{"memory_bytes", estimate.memory_bytes}, {"seconds", estimate.seconds}};
  out.write_summary(summary.dump(2) + "\n");
}

CLI::Option* add_damping_option(CLI::App* sub, std::string& model) {
  return sub->add_option("--damping", model,
                         "damping model in place of Table 1's modal ratio 5e-5: none, modal:ZETA, "
                         "external:ALPHA, kelvin-voigt:BETA, rayleigh:ALPHA,BETA (SI)");
}

void apply_damping_option(const std::string& model, studies::BeamStudyOptions& setup) {
  if (model.empty()) return;
  setup.damping = parse_damping_model(model);
  setup.parameters.damping_ratio = 0.0;
}

std::string damping_text(const studies::BeamStudyOptions& setup) {
  return setup.damping ? to_string(*setup.damping)
                       : to_string(DampingModel::modal(setup.parameters.damping_ratio));
}

std::string names_text(const std::vector<std::string>& names) {
  std::string text;
  for (const std::string& name : names) text += (text.empty() ? "" : " | ") + name;
  return text;
}

}  // namespace beamlqr::cli
