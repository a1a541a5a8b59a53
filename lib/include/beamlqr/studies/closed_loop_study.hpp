#pragma once
/// @file
/// What the Section 3.4 studies report for a static modal gain u = -F x: its exact cost, the
/// closed-loop poles, and the simulated response (exact propagation, GSL cross-check,
/// saturated actuators), plus the locality/performance trade-off of banded nodal gains.

#include <Eigen/Dense>
#include <optional>
#include <vector>

#include "beamlqr/sim/trajectory.hpp"
#include "beamlqr/studies/beam_study.hpp"

namespace beamlqr::studies {

/// Performance of one controller from the study's x0.
struct ControllerPerformance {
  bool stabilizing = false;
  double J = 0.0;  ///< int (x^T Q x + u^T R u) dt, by the Lyapunov equation (+inf if unstable)
  double lyapunov_relative_residual = 0.0;
  double closed_loop_max_real = 0.0;  ///< max Re lambda(A - B F), 1/s
  /// The pole with the largest real part: its damping ratio -Re/|lambda| and |lambda|.
  double slowest_mode_damping = 0.0;
  double slowest_mode_frequency = 0.0;  ///< rad/s
};

/// J by control::static_gain_cost and the pole data of A - B F.
/// @throws std::invalid_argument on a gain that is not inputs x states.
[[nodiscard]] ControllerPerformance controller_performance(
    const LqrProblem& problem, const Eigen::Ref<const Eigen::MatrixXd>& gain);

struct ResponseOptions {
  double horizon_s = 2.0;  ///< simulated time, s
  int samples = 2001;      ///< output times, uniform on [0, horizon]
  double settling_fraction = 0.01;
};

/// A sampled response: states, energy and inputs at the same times.
struct ClosedLoopResponse {
  sim::Trajectory trajectory;
  Eigen::VectorXd energy;      ///< total mechanical energy 1/2 (q'^T M q' + q^T K q), J
  Eigen::MatrixXd inputs;      ///< inputs x samples (zero rows for the open loop)
  Eigen::MatrixXd deflection;  ///< w at every node (0..N_e, supports included) x samples, m
  std::optional<double> settling_time_s;  ///< 1% of the initial energy; empty if not reached
  double peak_control_effort = 0.0;       ///< max_{i,k} |u_i(t_k)|, N or N m
};

/// Exact closed-loop response x' = (A - B F) x (sim::propagate_linear); F = 0 gives the open
/// loop. Energy from the modal coordinates with the shapes' modal masses (any normalisation).
/// @throws std::invalid_argument on bad options (horizon <= 0, samples < 2) or sizes.
/// @throws beamlqr::NumericalError if the propagation fails.
[[nodiscard]] ClosedLoopResponse simulate_linear_response(
    const BeamStudy& study, const Eigen::Ref<const Eigen::MatrixXd>& gain,
    const ResponseOptions& options = {});

/// The exact responses of one loop over several output grids (e.g. a horizon and a short
/// window): A - B F is balanced and factored once for all of them.
/// @throws as simulate_linear_response, for any of the grids.
[[nodiscard]] std::vector<ClosedLoopResponse> simulate_linear_responses(
    const BeamStudy& study, const Eigen::Ref<const Eigen::MatrixXd>& gain,
    const std::vector<ResponseOptions>& grids);

/// The same loop integrated by GSL rk8pd with u = -F x (or u = sat(-F x, limit) when
/// saturation_limit is finite), for the cross-check and the saturated actuators.
/// @throws std::invalid_argument as simulate_linear_response, or saturation_limit <= 0.
/// @throws beamlqr::NumericalError if the integrator stops before the horizon.
[[nodiscard]] ClosedLoopResponse simulate_ode_response(
    const BeamStudy& study, const Eigen::Ref<const Eigen::MatrixXd>& gain,
    const ResponseOptions& options,
    double saturation_limit = std::numeric_limits<double>::infinity(),
    double absolute_tolerance = 1e-14, double relative_tolerance = 1e-11);

/// One row of the band trade-off.
struct BandedGainResult {
  int half_width = 0;  ///< k: nodal gain entries farther than k nodes are zeroed
  ControllerPerformance performance;
  double cost_ratio = 0.0;     ///< J(k) / J_LQR (+inf if unstable)
  double kept_fraction = 0.0;  ///< ||F_banded||_1,entrywise / ||F||_1,entrywise
  /// Which truncation breaks the loop: max Re of the poles with only the displacement gains
  /// F_1 banded (F_2 kept whole), and with only the velocity gains F_2 banded.
  double displacement_banded_max_real = 0.0;
  double velocity_banded_max_real = 0.0;
  /// J / J_LQR with only F_1, or only F_2, banded (+inf if unstable).
  double displacement_banded_cost_ratio = 0.0;
  double velocity_banded_cost_ratio = 0.0;
};

/// Truncates the nodal gains (eq. 44) of `modal_gain` to half width k in node spacings
/// (analysis::GainLocality::banded on F_1 and F_2, DOFs at their node), maps them back to
/// modal coordinates and evaluates them, for every k in half_widths; and the poles with
/// either F_1 or F_2 banded alone, which tell stiffness-like from damping-like truncation.
/// @throws std::invalid_argument if a half width is negative or the gain does not conform.
[[nodiscard]] std::vector<BandedGainResult> band_tradeoff(
    const BeamStudy& study, const Eigen::Ref<const Eigen::MatrixXd>& modal_gain, double lqr_cost,
    const std::vector<int>& half_widths);

}  // namespace beamlqr::studies
