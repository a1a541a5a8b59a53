#pragma once
/// @file
/// The quadratic cost of a control study, as a type: the paper's weights on modal
/// coordinates, or a consistent discretisation of a cost on the beam's fields.

#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "beamlqr/fem/consistent_cost.hpp"
#include "beamlqr/fem/modal_model.hpp"

namespace beamlqr::studies {

/// The paper's cost (eqs. 43, 45): Q = diag(I, w I) on the modal coordinates x = (q_m, q_m')
/// and R = r I on the inputs. It depends on the modes' normalisation, and R weighs newtons
/// against newton-metres in the nodal layout: a choice of the paper, not of the beam.
struct ModalWeightCost {
  std::optional<double> velocity_weight;  ///< w; empty: the layout's (0.01, point: 0.1)
  std::optional<double> input_weight;     ///< r; empty: the layout's (0.01, point: 0.1)
  fem::ModeNormalization normalization = fem::ModeNormalization::MassNormalized;
};

/// A cost on the fields w, w_t, u discretised consistently on the Hermite basis
/// (papers/lqr-decentralization/derivations/consistent-cost.md). The defaults a = 1,
/// b = 0.01, c = 0.01 are the paper's numbers with every term made a field integral.
struct FieldCostSpec {
  fem::FieldCost kind = fem::FieldCost::L2;
  fem::FieldCostWeights weights{1.0, 0.01, 0.01};
};

using StudyCost = std::variant<ModalWeightCost, FieldCostSpec>;

/// "paper", "l2" or "energy".
[[nodiscard]] const char* to_string(const StudyCost& cost) noexcept;

/// The name table of the costs: "paper" and the field costs' names (fem::kFieldCosts).
[[nodiscard]] std::vector<std::string> study_cost_names();

/// Parses "paper", "l2" or "energy" with the default weights of each.
/// @throws std::invalid_argument naming the text.
[[nodiscard]] StudyCost parse_study_cost(const std::string& text);

}  // namespace beamlqr::studies
