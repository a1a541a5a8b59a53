#pragma once
/// @file
/// The untruncated (N_tr -> infinity) feedback kernels of the normalised clamped-clamped beam
/// through one point, by subtracting their Green's function asymptote in closed form.

#include <Eigen/Core>

#include "beamlqr/analytic/feedback_kernel.hpp"

namespace beamlqr::analytic {

/// K(x0, xi) = w_inf delta(xi - x0) + K_reg(x0, xi), the limit of the truncated kernels of
/// feedback_kernel.hpp.
struct FeedbackKernelLimit {
  double delta_weight = 0.0;  ///< w_inf
  Eigen::VectorXd regular;    ///< K_reg(x0, points)
};

/// K_reg(x0, .) = c G(x0, .) + sum_{n <= N} (r_n - c / gamma_n) h^_n(x0) h^_n(.), with
/// c = lim gamma_n r_n and G the closed-form Green's function (sum_n h^_n h^_n / gamma_n = G):
/// the remaining weights are O(gamma_n^-2), so the neglected modes contribute O(N^-7) instead
/// of the O(N^-3) of the plain truncation. `kernel` is Velocity or Position, in unit-norm
/// modes; `control_weight` as feedback_kernel_weights.
/// @throws std::invalid_argument for another kernel, ntr < 1, x0 or a point outside [0, 1],
///         or a control weight that is not finite and positive.
/// @throws beamlqr::AllocationError if the mode table (points x ntr doubles) and the modal
///         vectors exceed beamlqr::allocation_limit().
[[nodiscard]] FeedbackKernelLimit feedback_kernel_limit(
    FeedbackKernel kernel, CostWeighting cost, double control_weight, double x0,
    const Eigen::Ref<const Eigen::VectorXd>& points, int ntr);

}  // namespace beamlqr::analytic
