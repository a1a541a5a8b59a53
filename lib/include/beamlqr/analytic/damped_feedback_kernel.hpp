#pragma once
/// @file
/// The exact LQR feedback kernels K_v (on w_t) and K_p (on w) of the normalised clamped-clamped
/// beam with damping diagonal in its modes (core/damping_model.hpp), a control field and a
/// consistent cost, split into their delta and regular parts:
///
///   w_tt + D w_t + w_xxxx = u,   J = int ( a ||w||^2 (State) or a ||w_xx||^2 (Energy)
///                                          + b ||w_t||^2 + c ||u||^2 ) dt,
///
/// whose mode n (unit-norm h^_n, omega_n^2 = k_n^4, gamma_n = damping.modal_coefficient(k_n^2))
/// is the damped mode of damped_mode_lqr.hpp with q_n = a (State) or a k_n^4 (Energy).
/// Derivation: papers/lqr-decentralization/derivations/locality-law.md, Sections 1 and 4.

#include "beamlqr/analytic/feedback_kernel.hpp"
#include "beamlqr/analytic/modal_riccati_gains.hpp"
#include "beamlqr/core/damping_model.hpp"

namespace beamlqr::analytic {

/// The modal weights of K_v (FeedbackKernel::Velocity: w_n = p22_n / c) or K_p
/// (FeedbackKernel::Position: w_n = p12_n / c), n = 1..ntr, in the unit-norm modes, with
/// w_n = damped_mode_lqr({k_n^4, gamma_n, q_n, b, c}).velocity_gain (position_gain).
///
/// Limits (locality-law.md Section 4; R_inf = lim (b + 2 p12_n) = b (State) or a + b (Energy),
/// alpha, beta, zeta the coefficients of `damping`):
/// * Position, every damping model (p12 does not depend on gamma): State: delta_weight 0,
///   green_coefficient a / (2c); Energy: delta_weight a / (2c), green_coefficient
///   -a^2 / (8 c^2) ("Position gain").
/// * Velocity, bounded damping (none; external; and the degenerate modal with zeta = 0,
///   Kelvin-Voigt with beta = 0, Rayleigh with beta = 0: gamma_n = alpha for every n, alpha = 0
///   for none): delta_weight sqrt(alpha^2 + R_inf / c) - alpha (sqrt(R_inf / c) without
///   damping), evaluated as (R_inf / c) / (alpha + sqrt(alpha^2 + R_inf / c));
///   green_coefficient lim k_n^4 (b + 2 p12_n - R_inf) / (2 c sqrt(alpha^2 + R_inf / c)), i.e.
///   a / (2 c S) (State) or -a^2 / (8 c^2 S) (Energy), S = sqrt(alpha^2 + R_inf / c). The State
///   cost with b = 0 and no damping has S = 0: delta_weight 0 and w_n ~ sqrt(a / c) / k_n^2
///   decays like A0^(-1/2), so k_n^4 r_n diverges and green_coefficient is set to 0.
/// * Velocity, modal damping with zeta > 0 (gamma_n = 2 zeta k_n^2 -> infinity): delta_weight 0,
///   w_n ~ R_inf / (4 c zeta k_n^2), a smoothing kernel like A0^(-1/2), not a multiple of the
///   Green's function: k_n^4 r_n diverges for R_inf > 0 (and tends to 0 for R_inf = 0), and
///   green_coefficient is set to 0 in both cases.
/// * Velocity, Kelvin-Voigt or Rayleigh with beta > 0 (gamma_n = alpha + beta k_n^4):
///   delta_weight 0, green_coefficient R_inf / (2 c beta) (w_n ~ R_inf / (2 c beta k_n^4)).
///
/// green_coefficient is lim gamma_n r_n of ModalKernelWeights with gamma_n the modal
/// *stiffness* k_n^4 of feedback_kernel.hpp (not the damping coefficient): K_reg,N -> c G.
/// regular_weights r_n = w_n - delta_weight are evaluated without cancellation (the
/// differences rewritten as quotients), to a few eps relative to r_n itself.
/// With DampingModel::none() and a = b = 1 the result is feedback_kernel_weights(kernel, ntr,
/// cost, ModeNormalization::MassNormalized, c) up to rounding.
/// @throws std::invalid_argument naming the value unless kernel is Velocity or Position,
///   ntr >= 1, a and b are finite and >= 0, c is finite and > 0, and damping.validate() passes.
/// @throws beamlqr::NumericalError if no stabilizing solution exists (no damping and
///   a = b = 0, damped_mode_lqr).
[[nodiscard]] ModalKernelWeights damped_feedback_kernel_weights(
    FeedbackKernel kernel, CostWeighting cost, double displacement_weight, double velocity_weight,
    double control_weight, const DampingModel& damping, int ntr);

}  // namespace beamlqr::analytic
