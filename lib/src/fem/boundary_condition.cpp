#include "beamlqr/fem/boundary_condition.hpp"

#include "beamlqr/core/error.hpp"

namespace beamlqr::fem {

EndConstraints end_constraints(EndSupport support) noexcept {
  switch (support) {
    case EndSupport::Clamped:
      return {true, true};
    case EndSupport::Pinned:
      return {true, false};
    case EndSupport::Free:
      break;
  }
  return {false, false};
}

EndSupports end_supports(BoundaryCondition condition) noexcept {
  switch (condition) {
    case BoundaryCondition::ClampedFree:
      return {EndSupport::Clamped, EndSupport::Free};
    case BoundaryCondition::PinnedPinned:
      return {EndSupport::Pinned, EndSupport::Pinned};
    case BoundaryCondition::ClampedClamped:
      break;
  }
  return {EndSupport::Clamped, EndSupport::Clamped};
}

const char* to_string(BoundaryCondition condition) noexcept {
  switch (condition) {
    case BoundaryCondition::ClampedFree:
      return "clamped-free";
    case BoundaryCondition::PinnedPinned:
      return "pinned-pinned";
    case BoundaryCondition::ClampedClamped:
      break;
  }
  return "clamped-clamped";
}

BoundaryCondition parse_boundary_condition(const std::string& name) {
  for (const BoundaryCondition condition :
       {BoundaryCondition::ClampedClamped, BoundaryCondition::ClampedFree,
        BoundaryCondition::PinnedPinned})
    if (name == to_string(condition)) return condition;
  throw std::invalid_argument("parse_boundary_condition: unknown boundary condition '" + name +
                              "' (expected clamped-clamped, clamped-free or pinned-pinned)");
}

}  // namespace beamlqr::fem
