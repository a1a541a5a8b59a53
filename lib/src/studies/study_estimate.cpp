#include "beamlqr/studies/study_estimate.hpp"

#include <algorithm>
#include <boost/math/constants/constants.hpp>
#include <cmath>

#include "beamlqr/core/overloaded.hpp"

namespace beamlqr::studies {
namespace {

// Rates fitted on the reference machine, one core, rounded up: seconds per unit of work.
constexpr double kLqrStudyPerStateCubed = 5.0e-8;
// rk8pd's products stream the dense closed loop from memory: the rate of ~4000 states (a
// loop that fits the cache runs several times faster).
constexpr double kCrossCheckPerPeriodStateSquared = 2.2e-8;
constexpr double kResponsePerSampleStateSquared = 3.0e-9;
constexpr double kSaturatedPerElementCubedPerSecond = 1.1e-5;
constexpr double kSaturatedPerElementFourthPerSecond = 5.9e-7;
constexpr double kLocalityPerStateCubedPerSolve = 1.5e-8;
// The study's time relative to the nodal loads' LQR: point forces add the gain profiles
// between nodes, the collocated controller its gain-scale sweep.
constexpr double kPointLayoutTime = 1.4;
constexpr double kCollocatedControllerTime = 2.2;
// Dense matrices of order 2n alive at the Riccati solve's peak: the Hamiltonian, its Schur
// form, basis, reordering and refinement workspaces.
constexpr double kHamiltonianWorkspaces = 12.0;

double cube(double value) { return value * value * value; }
double fourth(double value) { return cube(value) * value; }
// Rates fitted per 4 N_e states (w, w' at the free nodes and their rates).
double fitted_states(double elements) { return 4.0 * elements; }

double layout_time(const ActuatorLayout& layout) {
  return std::visit(
      Overloaded{[](const NodalLoads&) { return 1.0; }, [](const ControlField&) { return 1.0; },
                 [](const PointForces&) { return kPointLayoutTime; }},
      layout);
}

double controller_time(const StudyController& controller) {
  return std::visit(
      Overloaded{[](const LqrController&) { return 1.0; },
                 [](const CollocatedController&) { return kCollocatedControllerTime; },
                 [](const BandedLqrController&) { return 1.0; }},
      controller);
}

// Periods of the highest mode in the cross-check window (lqr_study.hpp): the shorter of the
// window and its maximum number of periods.
double cross_check_periods(const LqrStudySpec& spec) {
  const double periods = spec.cross_check_window_s * highest_mode_frequency(spec.setup.parameters) /
                         boost::math::constants::two_pi<double>();
  return std::min(periods, spec.cross_check_max_periods);
}

}  // namespace

double dense_lqr_bytes(double elements) {
  const double states = 4.0 * (elements + 1.0);  // whatever the supports
  return kHamiltonianWorkspaces * sizeof(double) * (2.0 * states) * (2.0 * states);
}

double dense_lqr_solves_seconds(double elements, double solves) {
  return kLocalityPerStateCubedPerSolve * solves * cube(fitted_states(elements));
}

double highest_mode_frequency(const fem::BeamParameters& parameters) {
  const double h = parameters.element_length();
  return std::sqrt(2520.0 * parameters.bending_stiffness() / parameters.mass_per_length()) /
         (h * h);
}

StudyEstimate estimate(const LqrStudySpec& spec) {
  const double elements = spec.setup.parameters.elements;
  const double samples = spec.response.samples;
  const double states = 4.0 * (elements + 1.0);
  const double nodes = elements + 1.0;
  constexpr double kResponses = 3.0;  // closed, open and saturated loops
  StudyEstimate need;
  need.bytes =
      dense_lqr_bytes(elements) + sizeof(double) * kResponses * samples * (2.0 * states + nodes);
  const double n = fitted_states(elements);
  need.seconds = layout_time(spec.setup.layout) * controller_time(spec.controller) *
                     kLqrStudyPerStateCubed * cube(n) +
                 kCrossCheckPerPeriodStateSquared * cross_check_periods(spec) * n * n +
                 kResponsePerSampleStateSquared * samples * n * n;
  if (std::isfinite(spec.saturation_limit)) {
    need.seconds +=
        spec.response.horizon_s * (kSaturatedPerElementCubedPerSecond * cube(elements) +
                                   kSaturatedPerElementFourthPerSecond * fourth(elements));
  }
  return need;
}

StudyEstimate estimate(const LocalityStudySpec& spec) {
  StudyEstimate need;
  if (spec.elements.empty()) return need;
  need.bytes = dense_lqr_bytes(*std::max_element(spec.elements.begin(), spec.elements.end()));
  // Each run: its Riccati equation, and per band plus one for the two responses, solves.
  const double solves = 2.0 + static_cast<double>(spec.half_widths.size());
  for (const int elements : spec.elements)
    need.seconds += dense_lqr_solves_seconds(elements, solves);
  need.seconds *= static_cast<double>(spec.cases.size());
  return need;
}

}  // namespace beamlqr::studies
