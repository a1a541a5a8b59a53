#include "beamlqr/studies/lqr_study.hpp"

#include <algorithm>
#include <boost/math/constants/constants.hpp>
#include <chrono>
#include <cmath>
#include <string>
#include <utility>

#include "beamlqr/analysis/gain_locality.hpp"
#include "beamlqr/control/lqr.hpp"
#include "beamlqr/core/error.hpp"
#include "beamlqr/core/name_table.hpp"
#include "beamlqr/core/overloaded.hpp"
#include "proven_solution.hpp"

namespace beamlqr::studies {
namespace {

// Per-step tolerances of the GSL rk8pd cross-check (sim::OdeOptions).
constexpr double kCrossCheckAbsolute = 1e-14;
constexpr double kCrossCheckRelative = 1e-11;

void validate(const LqrStudySpec& spec) {
  const auto positive = [](double value) { return std::isfinite(value) && value > 0.0; };
  require(spec.saturation_limit > 0.0, "run_lqr_study: saturation limit must be positive, got " +
                                           std::to_string(spec.saturation_limit));
  require(positive(spec.deflection_window_s) && spec.deflection_window_samples >= 2,
          "run_lqr_study: the deflection window needs a positive length and >= 2 samples, got " +
              std::to_string(spec.deflection_window_s) + " s and " +
              std::to_string(spec.deflection_window_samples));
  require(positive(spec.cross_check_window_s) && positive(spec.cross_check_max_periods) &&
              spec.cross_check_samples >= 2,
          "run_lqr_study: the cross-check window needs a positive length, a positive number of "
          "periods and >= 2 samples, got " +
              std::to_string(spec.cross_check_window_s) + " s, " +
              std::to_string(spec.cross_check_max_periods) + " periods and " +
              std::to_string(spec.cross_check_samples) + " samples");
  for (const int k : spec.band_half_widths)
    require(k >= 0, "run_lqr_study: band half width must be >= 0, got " + std::to_string(k));
  if (const auto* banded = std::get_if<BandedLqrController>(&spec.controller)) {
    require(banded->half_width >= 0,
            "run_lqr_study: banded controller half width must be >= 0, got " +
                std::to_string(banded->half_width));
  }
}

// The modal gain of the LQR truncated to a band of k nodes (closed_loop_study.hpp).
Eigen::MatrixXd banded_modal_gain(const BeamStudy& study, const NodalGains& nodal, int k) {
  const Eigen::VectorXd rows = input_node_positions(study);
  const Eigen::VectorXd columns = free_dof_node_positions(study.model);
  const NodalGains banded{analysis::GainLocality(nodal.displacement, rows, columns).banded(k),
                          analysis::GainLocality(nodal.velocity, rows, columns).banded(k)};
  return modal_gain_from_nodal(banded, study.modal);
}

ResponseOptions window_of(const ResponseOptions& response, double window_s, int samples) {
  ResponseOptions window = response;
  window.horizon_s = std::min(window_s, response.horizon_s);
  window.samples = samples;
  return window;
}

// The shorter of the spec's window and its number of periods of the highest mode.
double cross_check_window_s(const LqrStudySpec& spec, const BeamStudy& study) {
  const double fastest_period =
      2.0 * boost::math::constants::pi<double>() / study.modal.frequencies.maxCoeff();
  return std::min(spec.cross_check_window_s, spec.cross_check_max_periods * fastest_period);
}

PropagationCrossCheck cross_check(const BeamStudy& study, const Eigen::MatrixXd& gain,
                                  const ClosedLoopResponse& exact, const ResponseOptions& window) {
  const ClosedLoopResponse ode =
      simulate_ode_response(study, gain, window, std::numeric_limits<double>::infinity(),
                            kCrossCheckAbsolute, kCrossCheckRelative);
  PropagationCrossCheck check;
  check.method = ode.trajectory.method;
  check.window_s = window.horizon_s;
  check.steps = ode.trajectory.steps;
  check.max_abs_difference =
      (ode.trajectory.states - exact.trajectory.states).cwiseAbs().maxCoeff();
  // Global error <= steps * (local tolerance) * sup ||e^{A_cl t}||, the last bounded by the
  // eigenvector condition of the balanced closed loop.
  check.bound =
      static_cast<double>(ode.trajectory.steps) *
      (kCrossCheckAbsolute + kCrossCheckRelative * exact.trajectory.states.cwiseAbs().maxCoeff()) *
      exact.trajectory.eigenvector_condition;
  check.agrees = check.max_abs_difference <= check.bound;
  return check;
}

}  // namespace

const char* to_string(const StudyController& controller) noexcept {
  return std::visit(Overloaded{[](const LqrController&) { return "lqr"; },
                               [](const CollocatedController&) { return "collocated"; },
                               [](const BandedLqrController&) { return "banded"; }},
                    controller);
}

StudyController parse_study_controller(const std::string& text) {
  return parse_alternative<StudyController>(text, "controller");
}

std::vector<int> default_band_half_widths(int elements) {
  std::vector<int> widths{0};
  for (int k = 1; k < elements; k *= 2) widths.push_back(k);
  widths.push_back(elements);
  return widths;
}

LqrStudyResult run_lqr_study(const LqrStudySpec& spec) {
  validate(spec);
  LqrStudyResult result;
  result.study = make_beam_study(spec.setup);
  const BeamStudy& study = result.study;
  const LqrProblem& problem = study.problem;

  // Each phase's wall time goes to result.seconds.
  auto phase_start = std::chrono::steady_clock::now();
  const auto lap = [&phase_start](double& seconds) {
    const auto now = std::chrono::steady_clock::now();
    seconds = std::chrono::duration<double>(now - phase_start).count();
    phase_start = now;
  };

  // The optimal controller (paper eqs. 41-42) and its nodal gains (eq. 44).
  result.lqr = control::lqr(problem.A, problem.B, problem.Q, problem.R, spec.care);
  detail::require_proven(result.lqr, "lqr study");
  lap(result.seconds.care);
  result.J_lqr = problem.x0.dot(result.lqr.P * problem.x0);
  result.lqr_nodal = nodal_gains(result.lqr.gain, study.modal, study.model.mass());

  // The controller evaluated.
  result.gain = std::visit(
      Overloaded{[&](const LqrController&) -> Eigen::MatrixXd { return result.lqr.gain; },
                 [&](const CollocatedController& collocated) -> Eigen::MatrixXd {
                   CollocatedOutcome& outcome = result.collocated.emplace();
                   outcome.gains =
                       inherited_collocated_gains(result.lqr_nodal.velocity, study.nodal_input);
                   Eigen::MatrixXd gain =
                       collocated_modal_gain(outcome.gains, study.nodal_input, study.modal);
                   outcome.scale_search = gain_scale_search(
                       problem.A, problem.B, problem.Q, problem.R, gain, problem.x0,
                       collocated.min_scale, collocated.max_scale, collocated.grid_points);
                   return gain;
                 },
                 [&](const BandedLqrController& banded) -> Eigen::MatrixXd {
                   return banded_modal_gain(study, result.lqr_nodal, banded.half_width);
                 }},
      spec.controller);
  result.performance = controller_performance(problem, result.gain);
  const bool optimal = std::holds_alternative<LqrController>(spec.controller);
  if (!optimal && !result.performance.stabilizing) {
    throw NumericalError(std::string("run_lqr_study: the ") + to_string(spec.controller) +
                         " loop is not stable (max Re lambda = " +
                         std::to_string(result.performance.closed_loop_max_real) + " 1/s)");
  }
  result.J = optimal ? result.J_lqr : result.performance.J;
  const Eigen::MatrixXd no_gain = Eigen::MatrixXd::Zero(result.gain.rows(), result.gain.cols());
  result.open_loop = controller_performance(problem, no_gain);
  lap(result.seconds.performance);

  // Responses: exact closed and open loop over the horizon and the deflection window (one
  // factorization per loop, the cross-check window's exact states included), saturation.
  const ResponseOptions deflection =
      window_of(spec.response, spec.deflection_window_s, spec.deflection_window_samples);
  const ResponseOptions check_window =
      window_of(spec.response, cross_check_window_s(spec, study), spec.cross_check_samples);
  std::vector<ClosedLoopResponse> closed =
      simulate_linear_responses(study, result.gain, {spec.response, deflection, check_window});
  std::vector<ClosedLoopResponse> open =
      simulate_linear_responses(study, no_gain, {spec.response, deflection});
  result.closed = std::move(closed[0]);
  result.closed_window = std::move(closed[1]);
  result.open = std::move(open[0]);
  result.open_window = std::move(open[1]);
  lap(result.seconds.responses);
  if (std::isfinite(spec.saturation_limit)) {
    result.saturated =
        simulate_ode_response(study, result.gain, spec.response, spec.saturation_limit);
    lap(result.seconds.saturated);
  }
  result.cross_check = cross_check(study, result.gain, closed[2], check_window);
  lap(result.seconds.cross_check);

  result.gain_maps = gain_maps(study, result.lqr_nodal);
  if (optimal) {
    const std::vector<int> widths =
        spec.band_half_widths.empty() ? default_band_half_widths(study.model.parameters().elements)
                                      : spec.band_half_widths;
    result.bands = band_tradeoff(study, result.lqr.gain, result.J_lqr, widths);
  }
  lap(result.seconds.bands);
  return result;
}

}  // namespace beamlqr::studies
