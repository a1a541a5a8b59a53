#pragma once
/// @file
/// Private: a study reports numbers only from a Riccati solution that is proven.

#include <string>

#include "beamlqr/control/care.hpp"
#include "beamlqr/core/error.hpp"

namespace beamlqr::studies::detail {

/// Returns when `result`'s info is Success (refined, proven stable, forward error within the
/// bound: CareResult::info); otherwise throws NumericalError naming `study`, the status and
/// its reason, so that no J or gain of an unverified solution is written.
inline void require_proven(const control::CareResult& result, const std::string& study) {
  if (result.info != ComputationInfo::Success) {
    throw NumericalError(study + ": the Riccati solution is not proven (" + to_string(result.info) +
                         (result.info_detail.empty() ? std::string() : ": " + result.info_detail) +
                         "; " + result.report() + "), so no result is reported");
  }
}

}  // namespace beamlqr::studies::detail
