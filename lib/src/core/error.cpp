#include "beamlqr/core/error.hpp"

namespace beamlqr {

const char* to_string(ComputationInfo info) noexcept {
  switch (info) {
    case ComputationInfo::Success:
      return "success";
    case ComputationInfo::NoConvergence:
      return "no-convergence";
    case ComputationInfo::NumericalIssue:
      return "numerical-issue";
  }
  return "unknown";
}

}  // namespace beamlqr
