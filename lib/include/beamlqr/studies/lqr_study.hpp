#pragma once
/// @file
/// The control study of the paper's Section 3.4 as a value: a spec (beam, supports,
/// actuators, cost, controller, Riccati options, response) and one run that returns every
/// number the `lqr` subcommand reports.
/// @code
///   beamlqr::studies::LqrStudySpec spec;                       // Section 3.4.1
///   spec.setup.cost = beamlqr::studies::FieldCostSpec{};       // the consistent L2 cost
///   const beamlqr::studies::LqrStudyResult result = beamlqr::studies::run_lqr_study(spec);
///   const double J = result.J;                                 // x0^T P x0
/// @endcode

#include <Eigen/Core>
#include <limits>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "beamlqr/control/care.hpp"
#include "beamlqr/studies/beam_study.hpp"
#include "beamlqr/studies/closed_loop_study.hpp"
#include "beamlqr/studies/collocated_controller.hpp"
#include "beamlqr/studies/gain_maps.hpp"
#include "beamlqr/studies/nodal_gains.hpp"

namespace beamlqr::studies {

/// The optimal state feedback u = -F x.
struct LqrController {};

/// The collocated velocity feedback inheriting the LQR gains (Section 3.4.3), and the best
/// single scale of it on a logarithmic grid refined by golden section.
struct CollocatedController {
  double min_scale = 0.01;
  double max_scale = 100.0;
  int grid_points = 41;
};

/// The LQR with its nodal gains truncated to a band of half width k nodes.
struct BandedLqrController {
  int half_width = 1;
};

using StudyController = std::variant<LqrController, CollocatedController, BandedLqrController>;

/// "lqr", "collocated" or "banded": the controllers' name table (core/name_table.hpp).
[[nodiscard]] const char* to_string(const StudyController& controller) noexcept;

/// Inverse of to_string(StudyController), each controller with its default settings.
/// @throws std::invalid_argument naming the text.
[[nodiscard]] StudyController parse_study_controller(const std::string& text);

/// Everything a control study is.
struct LqrStudySpec {
  BeamStudyOptions setup;  ///< beam, supports, actuator layout, cost
  StudyController controller = LqrController{};
  control::CareOptions care;
  ResponseOptions response;  ///< horizon and samples of the simulated response
  /// Also integrate u = sat(-F x, limit) by GSL over the horizon (infinite: not simulated).
  double saturation_limit = std::numeric_limits<double>::infinity();
  /// Every node's deflection over this first window at this many times (a step that
  /// resolves the fastest excited mode; over the horizon only the envelope is kept).
  double deflection_window_s = 0.05;
  int deflection_window_samples = 1001;
  /// The GSL rk8pd cross-check of the exact propagation over a short window: the shorter of
  /// this length and this many periods of the highest mode (the explicit stepper's steps grow
  /// like omega_max times the window, its cost like N_e^4 for a fixed length).
  double cross_check_window_s = 0.02;
  double cross_check_max_periods = 400.0;
  int cross_check_samples = 21;
  /// Band half widths of the trade-off (LQR only); empty: 0, 1, 2, 4, ..., N_e.
  std::vector<int> band_half_widths;
};

/// The exact propagation against GSL rk8pd over the cross-check window.
struct PropagationCrossCheck {
  std::string method;
  double window_s = 0.0;
  long steps = 0;
  double max_abs_difference = 0.0;
  /// steps * (atol + rtol max|x|) * eigenvector condition of the closed loop.
  double bound = 0.0;
  bool agrees = false;
};

/// The collocated controller's gains and its best single scale.
struct CollocatedOutcome {
  Eigen::VectorXd gains;  ///< inherited g_i, N s/m
  GainScaleSearch scale_search;
};

/// Wall time of each phase of run_lqr_study, s.
struct LqrStudyTimings {
  double care = 0.0;         ///< the Riccati solve with its diagnostics
  double performance = 0.0;  ///< the controller, its cost and poles, and the open loop's
  double responses = 0.0;    ///< the exact closed- and open-loop responses and windows
  double saturated = 0.0;    ///< the saturated simulation (0 when not simulated)
  double cross_check = 0.0;  ///< the GSL rk8pd cross-check
  double bands = 0.0;        ///< the gain maps and the band trade-off
};

/// Every number the study reports.
struct LqrStudyResult {
  BeamStudy study;
  control::CareResult lqr;  ///< the optimal controller and its Riccati diagnostics
  LqrStudyTimings seconds;  ///< where the run's time went
  double J_lqr = 0.0;       ///< x0^T P x0
  NodalGains lqr_nodal;     ///< the LQR gains on the nodal DOFs (eq. 44)
  Eigen::MatrixXd gain;     ///< modal gain of the controller evaluated
  std::optional<CollocatedOutcome> collocated;
  ControllerPerformance performance;  ///< of `gain`
  double J = 0.0;                     ///< J_lqr for the LQR, the Lyapunov cost otherwise
  ControllerPerformance open_loop;
  ClosedLoopResponse closed, open;                ///< over the horizon
  ClosedLoopResponse closed_window, open_window;  ///< over the deflection window
  std::optional<ClosedLoopResponse> saturated;
  PropagationCrossCheck cross_check;
  GainMaps gain_maps;                   ///< of the LQR's nodal gains
  std::vector<BandedGainResult> bands;  ///< LQR controller only
};

/// Builds the study, solves the LQR, derives the controller, and evaluates it: cost, poles,
/// exact closed- and open-loop responses, the GSL cross-check, saturation, gain maps and the
/// band trade-off.
/// @throws std::invalid_argument on an invalid spec (naming the field and value).
/// @throws beamlqr::NumericalError if the Riccati equation has no stabilizing solution, the
///   collocated or banded loop is not stable, or a propagation fails.
[[nodiscard]] LqrStudyResult run_lqr_study(const LqrStudySpec& spec);

/// k = 0, 1, 2, 4, 8, ... below N_e, and N_e.
[[nodiscard]] std::vector<int> default_band_half_widths(int elements);

}  // namespace beamlqr::studies
