#include "beamlqr/core/mode_normalization.hpp"

#include "beamlqr/core/name_table.hpp"

namespace beamlqr {

const char* to_string(ModeNormalization normalization) noexcept {
  switch (normalization) {
    case ModeNormalization::MassNormalized:
      return "mass";
    case ModeNormalization::UnitMaximum:
      return "unit-max";
    case ModeNormalization::Paper:
      return "paper";
  }
  return "unknown";
}

ModeNormalization parse_mode_normalization(const std::string& text) {
  return parse_name(text, kModeNormalizations, "mode normalization");
}

}  // namespace beamlqr
