#pragma once
/// @file
/// The scaling of a beam's mode shapes, one choice for the analytic and the finite element
/// beam, with its name table (core/name_table.hpp).

#include <array>
#include <string>

namespace beamlqr {

/// Which scaling of each mode phi_i (every one solves the same eigenproblem).
enum class ModeNormalization {
  /// phi_i^T M phi_i = 1 (Phi^T M Phi = I). On the analytic beam, normalised to rho A = 1 on
  /// unit length, this is ||h_n||_2 = 1 on [0, 1] (the textbook form of paper eq. 7).
  MassNormalized,
  /// max |w| over the nodes = 1 (deflection DOFs only; finite element beam).
  UnitMaximum,
  /// ||h_n||_2^2 = k_n^4 / (1 + k_n^4) (paper Appendix A.2): the state-space eigenfunctions
  /// phi_n = (h_n, lambda_n h_n) are then orthonormal (analytic beam).
  Paper,
};

/// Every ModeNormalization in declaration order: the one list its names are built from.
inline constexpr std::array<ModeNormalization, 3> kModeNormalizations = {
    ModeNormalization::MassNormalized, ModeNormalization::UnitMaximum, ModeNormalization::Paper};

/// "mass", "unit-max" or "paper".
[[nodiscard]] const char* to_string(ModeNormalization normalization) noexcept;

/// Inverse of to_string(ModeNormalization). @throws std::invalid_argument naming the text.
[[nodiscard]] ModeNormalization parse_mode_normalization(const std::string& text);

}  // namespace beamlqr
