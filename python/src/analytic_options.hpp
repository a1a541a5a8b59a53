#pragma once
// The analytic module's options by name, shared by the analytic and the study bindings.

#include <string>

#include "beamlqr/analytic/feedback_kernel.hpp"
#include "beamlqr/analytic/modal_riccati_gains.hpp"

namespace beamlqr::python {

/// "state" or "energy". @throws pybind11::value_error naming `cost` and the accepted names.
[[nodiscard]] analytic::CostWeighting parse_cost_weighting(const std::string& name);

/// "paper", "velocity", "position" or "green".
/// @throws pybind11::value_error naming `kernel` and the accepted names.
[[nodiscard]] analytic::FeedbackKernel parse_feedback_kernel(const std::string& name);

}  // namespace beamlqr::python
