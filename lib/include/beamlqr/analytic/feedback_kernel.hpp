#pragma once
/// @file
/// Truncated LQR feedback kernels of the normalised clamped-clamped beam, K(x, xi) =
/// sum_{n <= N_tr} w_n h^_n(x) h^_n(xi) in the unit-norm modes h^_n, assembled on grids as a
/// product of mode tables (paper Section 2, eqs. 26-30).

#include <Eigen/Core>
#include <array>
#include <string>

#include "beamlqr/analytic/modal_riccati_gains.hpp"
#include "beamlqr/analytic/modes.hpp"

namespace beamlqr::analytic {

/// Which modal weights w_n (unit-norm modes; gamma_n = k_n^4). The exact optimal control is
/// u(x) = -int K_p(x, xi) w(xi) dxi - int K_v(x, xi) w_t(xi) dxi; the paper keeps only a
/// velocity kernel.
enum class FeedbackKernel {
  Paper,     ///< beta_n = sqrt(1 + 1/gamma_n) (paper eq. 26; eq. 30 with alpha_n, eq. 27)
  Velocity,  ///< exact velocity gain p22(gamma_n) (modal_riccati_gains.hpp): K_v
  Position,  ///< exact position gain p12(gamma_n): K_p
  Green      ///< 1 / gamma_n: the truncated Green's function G of d^4/dx^4 (no gain)
};

/// Every FeedbackKernel in declaration order: the one list its names are built from.
inline constexpr std::array<FeedbackKernel, 4> kFeedbackKernels = {
    FeedbackKernel::Paper, FeedbackKernel::Velocity, FeedbackKernel::Position,
    FeedbackKernel::Green};

/// Short name of a FeedbackKernel: "paper", "velocity", "position", "green".
[[nodiscard]] const char* to_string(FeedbackKernel kernel) noexcept;

/// Inverse of to_string(FeedbackKernel). @throws std::invalid_argument naming the text.
[[nodiscard]] FeedbackKernel parse_feedback_kernel(const std::string& text);

/// The modal weights of one kernel, split as w_n = w_inf + r_n: the distributional delta part
/// w_inf = lim w_n (beta_inf = 1 for Paper; 1 | sqrt 2 for Velocity and 0 | 1/2 for Position
/// with State | Energy cost and c = 1; 0 for Green) and the regular part r_n = w_n - w_inf =
/// O(1/gamma_n), evaluated without cancellation. The truncated kernel is w_inf D_N + K_reg,N with
/// the truncated delta D_N = sum_{n <= N} h^_n h^_n and K_reg,N = sum_{n <= N} r_n h^_n h^_n, which
/// converges uniformly.
struct ModalKernelWeights {
  double delta_weight = 0.0;        ///< w_inf: the kernel is w_inf delta(x - xi) + K_reg
  Eigen::VectorXd weights;          ///< w_1..w_N
  Eigen::VectorXd regular_weights;  ///< r_n = w_n - w_inf, the modal weights of K_reg
  double green_coefficient = 0.0;   ///< c = lim gamma_n r_n: K_reg,N -> c G + O(sum gamma_n^-2)
};

/// The weights w_n, n = 1..ntr, of `kernel` for a table of modes scaled as `normalization`:
/// for MassNormalized the w_n above; for Paper w_n / ||h_n||^2 (so that Paper weights with the
/// Paper normalisation are alpha_n of eq. 27 and give eq. 30 as written); regular_weights are
/// scaled likewise, delta_weight is not.
/// `cost` and `control_weight` c (the cost's u^2 term is c u^2, modal_riccati_gains) matter
/// for Velocity and Position only; with alpha = beta = 1/c the delta weights are sqrt(beta)
/// and 0 (State), sqrt(alpha + beta) and alpha/2 (Energy).
/// @throws std::invalid_argument if ntr < 1, c is not finite and positive, or `normalization`
///         is UnitMaximum (no analytic meaning).
/// @throws beamlqr::AllocationError if the 3 ntr doubles (weights, regular weights, roots)
///         exceed beamlqr::allocation_limit().
[[nodiscard]] ModalKernelWeights feedback_kernel_weights(
    FeedbackKernel kernel, int ntr, CostWeighting cost = CostWeighting::State,
    ModeNormalization normalization = ModeNormalization::MassNormalized,
    double control_weight = 1.0);

/// Mode table T(i, n - 1) = h_n(points_i), n = 1..ntr, with the stable modes of modes.hpp
/// (accurate for n up to 10^6).
/// @throws std::invalid_argument if ntr < 1, a point lies outside [0, 1] or `normalization` is
///         UnitMaximum.
/// @throws beamlqr::AllocationError if the points.size() x ntr doubles exceed
///         beamlqr::allocation_limit().
[[nodiscard]] Eigen::MatrixXd clamped_clamped_mode_table(
    const Eigen::Ref<const Eigen::VectorXd>& points, int ntr,
    ModeNormalization normalization = ModeNormalization::MassNormalized);

/// K(x_i, xi_j) = sum_n w_n T_x(i, n) T_xi(j, n) = T_x diag(w) T_xi^T, one matrix product
/// (use a one-row T_x for the profile K(x0, .)).
/// @throws std::invalid_argument unless both tables have weights.size() columns.
/// @throws beamlqr::AllocationError if the result (rows of T_x x rows of T_xi) and Eigen's
///         temporary T_x diag(w) exceed beamlqr::allocation_limit().
[[nodiscard]] Eigen::MatrixXd modal_kernel_matrix(
    const Eigen::Ref<const Eigen::MatrixXd>& row_modes,
    const Eigen::Ref<const Eigen::MatrixXd>& column_modes,
    const Eigen::Ref<const Eigen::VectorXd>& weights);

}  // namespace beamlqr::analytic
