#pragma once
/// @file
/// The LQ problem of one damped mode in closed form, the building block of every decoupled
/// model: a control field with a consistent cost on a beam whose damping is diagonal in the
/// undamped modes (core/damping_model.hpp), in any time unit.
///
///   x'' + gamma x' + omega^2 x = v,   J = int (q x^2 + b x'^2 + c v^2) dt.
///
/// Derivation: papers/lqr-decentralization/derivations/locality-law.md, Sections 1-2.

namespace beamlqr::analytic {

/// One mode's data; q, b >= 0, c > 0, omega^2 > 0, gamma >= 0 (mode_lqr checks).
struct DampedMode {
  double stiffness = 1.0;            ///< omega^2
  double damping = 0.0;              ///< gamma
  double displacement_weight = 1.0;  ///< q
  double velocity_weight = 1.0;      ///< b
  double control_weight = 1.0;       ///< c
};

/// The stabilizing ARE solution P = [[p11, p12], [p12, p22]] on (x, x') and the optimal
/// feedback v = -(position_gain x + velocity_gain x').
struct DampedModeRiccati {
  double p11 = 0.0;
  double p12 = 0.0;
  double p22 = 0.0;
  double position_gain = 0.0;  ///< p12 / c
  double velocity_gain = 0.0;  ///< p22 / c
};

/// Closed form of the 2x2 ARE (entries (1,1), (2,2), (1,2) in that order):
///   p12 = q / (omega^2 + hypot(omega^2, sqrt(q/c))),
///   p22 = (b + 2 p12) / (gamma + hypot(gamma, sqrt((b + 2 p12) / c))),
///   p11 = gamma p12 + omega^2 p22 + p12 p22 / c,
/// each the root of c(-x + sqrt(x^2 + y)) written without cancellation, 10 flops and 2 square
/// roots.
/// @throws std::invalid_argument on a non-finite entry, omega^2 <= 0, gamma, q or b < 0 or
///   c <= 0, naming the value.
/// @throws beamlqr::NumericalError if no stabilizing solution exists (gamma = q = b = 0: an
///   undamped mode the cost does not see).
[[nodiscard]] DampedModeRiccati damped_mode_lqr(const DampedMode& mode);

/// The cost matrix S = [[s11, s12], [s12, s22]] of the law v = -(k x + d x'):
/// x0^T S x0 = J from the initial state x0.
struct ModeCostMatrix {
  double s11 = 0.0;
  double s12 = 0.0;
  double s22 = 0.0;
};

/// Closed form of the closed loop's Lyapunov equation A_k^T S + S A_k + Q_k = 0 with
/// A_k = [[0, 1], [-w, -g]], w = omega^2 + k, g = gamma + d, and
/// Q_k = [[q + c k^2, c k d], [c k d, b + c d^2]]:
///   s12 = Q_11 / (2 w),  s22 = (2 s12 + Q_22) / (2 g),  s11 = w s22 + g s12 - Q_12.
/// For the optimal gains it returns P (damped_mode_lqr).
/// @throws std::invalid_argument unless k, d are finite and the closed loop is
///   asymptotically stable (w > 0 and g > 0), naming the values.
[[nodiscard]] ModeCostMatrix mode_feedback_cost(const DampedMode& mode, double position_gain,
                                                double velocity_gain);

/// The decay rate -max Re s of s^2 + damping s + stiffness = 0 (stiffness > 0, damping >= 0):
/// damping / 2 when underdamped, else the slow root 2 stiffness / (damping + sqrt(damping^2 -
/// 4 stiffness)), with the discriminant as (damping - 2 sqrt(stiffness)) (damping + 2
/// sqrt(stiffness)), so neither cancels nor overflows.
[[nodiscard]] double oscillator_decay_rate(double stiffness, double damping) noexcept;

}  // namespace beamlqr::analytic
