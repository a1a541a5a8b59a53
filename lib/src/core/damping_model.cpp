#include "beamlqr/core/damping_model.hpp"

#include <charconv>
#include <cmath>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

#include "beamlqr/core/error.hpp"
#include "beamlqr/core/name_table.hpp"

namespace beamlqr {
namespace {

std::string shortest(double value) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
}

// One coefficient of the text form: a finite decimal >= 0 (no sign, hex, inf or nan).
double parse_coefficient(const std::string& item, const std::string& text) {
  double value = 0.0;
  const char* first = item.data();
  const char* last = first + item.size();
  const auto [ptr, ec] = std::from_chars(first, last, value, std::chars_format::general);
  require(!item.empty() && item.front() != '-' && item.front() != '+' && ec == std::errc() &&
              ptr == last && std::isfinite(value),
          "damping model '" + text + "': '" + item +
              "' is not a finite non-negative decimal coefficient");
  return value;
}

std::vector<std::string> split(const std::string& list) {
  std::vector<std::string> items;
  std::size_t start = 0;
  for (std::size_t comma; (comma = list.find(',', start)) != std::string::npos; start = comma + 1)
    items.push_back(list.substr(start, comma - start));
  items.push_back(list.substr(start));
  return items;
}

std::size_t coefficient_count(DampingKind kind) {
  switch (kind) {
    case DampingKind::None:
      return 0;
    case DampingKind::Modal:
    case DampingKind::External:
    case DampingKind::KelvinVoigt:
      return 1;
    case DampingKind::Rayleigh:
      return 2;
  }
  return 0;
}

}  // namespace

const char* to_string(DampingKind kind) noexcept {
  switch (kind) {
    case DampingKind::None:
      return "none";
    case DampingKind::Modal:
      return "modal";
    case DampingKind::External:
      return "external";
    case DampingKind::KelvinVoigt:
      return "kelvin-voigt";
    case DampingKind::Rayleigh:
      return "rayleigh";
  }
  return "unknown";
}

DampingKind parse_damping_kind(const std::string& text) {
  return parse_name(text, kDampingKinds, "damping model");
}

DampingModel DampingModel::modal(double zeta) {
  DampingModel model{DampingKind::Modal, zeta, 0.0, 0.0};
  model.validate();
  return model;
}

DampingModel DampingModel::external(double alpha) {
  DampingModel model{DampingKind::External, 0.0, alpha, 0.0};
  model.validate();
  return model;
}

DampingModel DampingModel::kelvin_voigt(double beta) {
  DampingModel model{DampingKind::KelvinVoigt, 0.0, 0.0, beta};
  model.validate();
  return model;
}

DampingModel DampingModel::rayleigh(double alpha, double beta) {
  DampingModel model{DampingKind::Rayleigh, 0.0, alpha, beta};
  model.validate();
  return model;
}

void DampingModel::validate() const {
  const auto check = [this](double value, bool used, const char* name) {
    const std::string where = std::string("DampingModel (") + to_string(kind) + "): " + name;
    require(std::isfinite(value) && value >= 0.0,
            where + " must be finite and >= 0, got " + shortest(value));
    require(used || value == 0.0, where + " is not a coefficient of this model, got " +
                                      shortest(value) + " (leave it 0)");
  };
  check(ratio, kind == DampingKind::Modal, "ratio");
  check(alpha, kind == DampingKind::External || kind == DampingKind::Rayleigh, "alpha");
  check(beta, kind == DampingKind::KelvinVoigt || kind == DampingKind::Rayleigh, "beta");
}

double DampingModel::modal_coefficient(double omega) const noexcept {
  switch (kind) {
    case DampingKind::None:
      return 0.0;
    case DampingKind::Modal:
      return 2.0 * ratio * omega;
    case DampingKind::External:
    case DampingKind::KelvinVoigt:
    case DampingKind::Rayleigh:
      return alpha + beta * omega * omega;
  }
  return 0.0;
}

DampingModel DampingModel::in_time_unit(double time_scale) const {
  require(std::isfinite(time_scale) && time_scale > 0.0,
          "DampingModel::in_time_unit: the time scale must be finite and > 0, got " +
              shortest(time_scale));
  DampingModel scaled = *this;
  scaled.alpha = alpha * time_scale;
  scaled.beta = beta / time_scale;
  return scaled;
}

std::string to_string(const DampingModel& model) {
  switch (model.kind) {
    case DampingKind::None:
      return "none";
    case DampingKind::Modal:
      return "modal:" + shortest(model.ratio);
    case DampingKind::External:
      return "external:" + shortest(model.alpha);
    case DampingKind::KelvinVoigt:
      return "kelvin-voigt:" + shortest(model.beta);
    case DampingKind::Rayleigh:
      return "rayleigh:" + shortest(model.alpha) + "," + shortest(model.beta);
  }
  return "unknown";
}

DampingModel parse_damping_model(const std::string& text) {
  const std::size_t colon = text.find(':');
  const DampingKind kind = parse_damping_kind(text.substr(0, colon));
  const std::vector<std::string> items =
      colon == std::string::npos ? std::vector<std::string>{} : split(text.substr(colon + 1));
  const std::size_t expected = coefficient_count(kind);
  require(items.size() == expected, "damping model '" + text + "': " + to_string(kind) + " takes " +
                                        std::to_string(expected) +
                                        " coefficient(s) (none, modal:ZETA, external:ALPHA, "
                                        "kelvin-voigt:BETA, rayleigh:ALPHA,BETA), got " +
                                        std::to_string(items.size()));
  std::vector<double> values;
  for (const std::string& item : items) values.push_back(parse_coefficient(item, text));
  switch (kind) {
    case DampingKind::None:
      return DampingModel::none();
    case DampingKind::Modal:
      return DampingModel::modal(values[0]);
    case DampingKind::External:
      return DampingModel::external(values[0]);
    case DampingKind::KelvinVoigt:
      return DampingModel::kelvin_voigt(values[0]);
    case DampingKind::Rayleigh:
      return DampingModel::rayleigh(values[0], values[1]);
  }
  throw std::logic_error("parse_damping_model: unhandled kind");
}

}  // namespace beamlqr
