#pragma once
/// @file
/// The time response of a law on decoupled modes (decoupled_modes.hpp) from the displacement
/// initial state x_i(0) = sqrt(X_i), x_i'(0) = 0: the two numbers every comparison of
/// controllers states beside J, the 1 % settling time of the energy and the peak effort.

#include <Eigen/Core>

#include "beamlqr/analytic/decoupled_modes.hpp"

namespace beamlqr::analytic {

/// A law v_i = -(k_i x_i + d_i x_i') per mode (one entry per mode).
struct ModalLaw {
  Eigen::VectorXd position_gains;  ///< k_i
  Eigen::VectorXd velocity_gains;  ///< d_i
};

/// The LQR's gains p12_i / c, p22_i / c of every mode.
[[nodiscard]] ModalLaw optimal_modal_law(const DecoupledModes& modes);

/// The same (k, d) on every mode.
[[nodiscard]] ModalLaw uniform_modal_law(const DecoupledModes& modes, double position_gain,
                                         double velocity_gain);

struct DecoupledResponseSummary {
  /// The last time at which E(t) = sum_i (omega_i^2 x_i^2 + x_i'^2) exceeds 1 % of E(0), on
  /// the sampling grid (resolution `time_step`, the coarse step).
  double settling_time = 0.0;
  /// max_t sqrt(sum_i v_i(t)^2): in mass-normalised modes, sqrt(int rho A u^2 dx).
  double peak_effort = 0.0;
  double time_step = 0.0;
  double horizon = 0.0;
};

/// Samples the excited modes (X_i > 0) exactly, x(t_j + h) = e^{A_i h} x(t_j) with e^{A_i h}
/// of each 2x2 closed loop from Eigen's matrix exponential, up to a horizon of
/// 1.5 ln(100) / (2 sigma_min) past which no excited mode's energy can exceed 1 % (sigma_min
/// the slowest excited decay rate): at h = a twentieth of the fastest excited time scale
/// 2 pi / max(sqrt(omega^2 + k), gamma + d) over the first 200 such scales (the initial
/// transient, where the peak effort lies), then at the coarsest step, never finer, that keeps
/// that part within `max_samples` steps (`time_step`: the settling time's resolution).
/// O(excited modes x samples).
/// @throws std::invalid_argument on gains of the wrong size, a law that leaves an excited mode
///   unstable, or max_samples < 100.
[[nodiscard]] DecoupledResponseSummary decoupled_response(const DecoupledModes& modes,
                                                          const ModalLaw& law,
                                                          long max_samples = 2'000'000);

}  // namespace beamlqr::analytic
