#include "analytic_options.hpp"

#include "option_names.hpp"

namespace beamlqr::python {

analytic::CostWeighting parse_cost_weighting(const std::string& name) {
  return parse_named(name, "cost", analytic::kCostWeightings);
}

analytic::FeedbackKernel parse_feedback_kernel(const std::string& name) {
  return parse_named(name, "kernel", analytic::kFeedbackKernels);
}

}  // namespace beamlqr::python
