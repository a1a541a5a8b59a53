#pragma once
/// @file
/// Boundary conditions of the beam, built from a support at each end.

#include <array>
#include <string>

namespace beamlqr::fem {

/// The support at one end of the beam: which of its two nodal DOFs (deflection w, slope
/// dw/dx) are held at zero. A new support is a new value here and a line in
/// end_constraints(); the element code never sees boundary conditions.
enum class EndSupport {
  Clamped,  ///< w = 0 and dw/dx = 0
  Pinned,   ///< w = 0 (the moment vanishes naturally)
  Free      ///< nothing held (moment and shear vanish naturally)
};

/// The DOFs a support removes at its node.
struct EndConstraints {
  bool deflection = false;  ///< w held at zero
  bool slope = false;       ///< dw/dx held at zero
};

/// The DOFs `support` removes.
[[nodiscard]] EndConstraints end_constraints(EndSupport support) noexcept;

/// The named boundary conditions of the studies (left end at x = 0 first).
enum class BoundaryCondition {
  ClampedClamped,  ///< the seed paper's beam
  ClampedFree,     ///< cantilever, clamped at x = 0
  PinnedPinned     ///< simply supported
};

/// Every BoundaryCondition in declaration order: the one list its names are built from.
inline constexpr std::array<BoundaryCondition, 3> kBoundaryConditions = {
    BoundaryCondition::ClampedClamped, BoundaryCondition::ClampedFree,
    BoundaryCondition::PinnedPinned};

/// The supports at x = 0 and at x = L.
struct EndSupports {
  EndSupport left;
  EndSupport right;
};

/// The two end supports of `condition`.
[[nodiscard]] EndSupports end_supports(BoundaryCondition condition) noexcept;

/// Parses "clamped-clamped", "clamped-free" or "pinned-pinned".
/// @throws std::invalid_argument on any other text, listing the accepted names.
[[nodiscard]] BoundaryCondition parse_boundary_condition(const std::string& name);

/// The name parse_boundary_condition() accepts for `condition`.
[[nodiscard]] const char* to_string(BoundaryCondition condition) noexcept;

}  // namespace beamlqr::fem
