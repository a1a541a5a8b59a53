#pragma once
// The small finite element beams the study tests run on: five or six elements keep each
// test fast and exercise the same code as the paper's 50-element beam.
#include <limits>
#include <utility>
#include <variant>
#include <vector>

#include "beamlqr/control/lqr.hpp"
#include "beamlqr/studies/beam_study.hpp"

namespace beamlqr::test {

/// The Section 3.4 set-up with `layout` on a beam of `elements` elements; point actuators at
/// `actuator_fractions` of the length when given (the paper's 1/3, 1/2, 2/3 otherwise).
inline studies::BeamStudy small_study(
    const studies::ActuatorLayout& layout, int elements,
    fem::ModeNormalization normalization = fem::ModeNormalization::MassNormalized,
    std::vector<double> actuator_fractions = {}) {
  studies::BeamStudyOptions options = studies::paper_study_options(layout);
  options.parameters.elements = elements;
  std::get<studies::ModalWeightCost>(options.cost).normalization = normalization;
  if (!actuator_fractions.empty())
    options.layout = studies::PointForces{std::move(actuator_fractions)};
  return studies::make_beam_study(options);
}

/// The LQR of the study's problem (the control module's default CARE method).
inline control::CareResult lqr_of(const studies::BeamStudy& study) {
  return control::lqr(study.problem.A, study.problem.B, study.problem.Q, study.problem.R);
}

/// Relative tolerance between J = x0^T P x0 of the LQR and the same cost by a Lyapunov
/// solve of its gain (the tolerance of tests/control/lqr_test.cpp): the CARE forward error
/// estimate plus the Lyapunov solve's own rounding on `states` states.
inline double cost_tolerance(const control::CareResult& lqr, Eigen::Index states) {
  return 10 * lqr.forward_error_estimate +
         64 * static_cast<double>(states) * std::numeric_limits<double>::epsilon();
}

}  // namespace beamlqr::test
