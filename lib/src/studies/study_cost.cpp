#include "beamlqr/studies/study_cost.hpp"

#include <stdexcept>

#include "beamlqr/core/name_table.hpp"
#include "beamlqr/core/overloaded.hpp"

namespace beamlqr::studies {

const char* to_string(const StudyCost& cost) noexcept {
  return std::visit(
      Overloaded{[](const ModalWeightCost&) { return "paper"; },
                 [](const FieldCostSpec& field) { return fem::to_string(field.kind); }},
      cost);
}

std::vector<std::string> study_cost_names() {
  std::vector<std::string> names{to_string(StudyCost(ModalWeightCost{}))};
  for (const fem::FieldCost kind : fem::kFieldCosts) names.emplace_back(fem::to_string(kind));
  return names;
}

StudyCost parse_study_cost(const std::string& text) {
  if (text == to_string(StudyCost(ModalWeightCost{}))) return ModalWeightCost{};
  for (const fem::FieldCost kind : fem::kFieldCosts) {
    if (text != fem::to_string(kind)) continue;
    FieldCostSpec spec;
    spec.kind = kind;
    return spec;
  }
  throw std::invalid_argument("unknown cost '" + text + "' (expected " +
                              quoted_names(study_cost_names()) + ")");
}

}  // namespace beamlqr::studies
