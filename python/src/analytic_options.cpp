#include "analytic_options.hpp"

#include "option_names.hpp"

namespace beamlqr::python {

analytic::CostWeighting parse_cost_weighting(const std::string& name) {
  return parse_option<analytic::CostWeighting>(
      name, "cost",
      {{"state", analytic::CostWeighting::State}, {"energy", analytic::CostWeighting::Energy}});
}

analytic::FeedbackKernel parse_feedback_kernel(const std::string& name) {
  return parse_option<analytic::FeedbackKernel>(name, "kernel",
                                                {{"paper", analytic::FeedbackKernel::Paper},
                                                 {"velocity", analytic::FeedbackKernel::Velocity},
                                                 {"position", analytic::FeedbackKernel::Position},
                                                 {"green", analytic::FeedbackKernel::Green}});
}

}  // namespace beamlqr::python
