#pragma once
/// @file
/// The feedback kernel of a finite element control law on a control field: the object the
/// analytic module computes for the PDE (analytic/feedback_kernel.hpp), as a function of
/// (x, xi) on the FEM space. Derivation: papers/lqr-decentralization/derivations/fem-kernel.md.

#include <Eigen/Core>
#include <vector>

#include "beamlqr/fem/beam_model.hpp"

namespace beamlqr::fem {

/// K_h(x, xi) = psi(x)^T C psi(xi) for one gain block F of a control field u_h = psi^T u,
/// u = -F q: since w_h = psi^T q gives rho A int psi w_h = M q, the law is
/// u_h(x) = -int K_h(x, xi) w_h(xi) dxi with C = rho A F M^-1.
struct FemFeedbackKernel {
  Eigen::MatrixXd coefficients;  ///< C, free DOFs x free DOFs
  /// w_h = tr(C K) / tr(D K), D = rho A M^-1 the discrete identity: the stiffness-weighted
  /// mean of the block's modal gains, dominated by the finest modes of the mesh, where the
  /// kernel acts as w_inf times the identity. In M-orthonormal modes
  /// w_h = sum_n w_n omega_n^2 / sum_n omega_n^2.
  double fitted_delta_weight = 0.0;
};

/// The discrete identity D = rho A M^-1: psi(x)^T D psi(xi) is the kernel of the L2
/// projection onto the FEM space, the FEM's delta(x - xi). By a Cholesky factorization of
/// the dense M (backward stable whatever its DOF scaling).
/// @throws beamlqr::NumericalError if M is not numerically positive definite.
[[nodiscard]] Eigen::MatrixXd discrete_identity_coefficients(const BeamModel& model);

/// The kernel of the gain block `gain` (free DOFs x free DOFs: control coefficients by
/// deflection or velocity DOFs).
/// @throws std::invalid_argument unless `gain` is square of the model's free DOFs and finite.
/// @throws beamlqr::NumericalError as discrete_identity_coefficients.
[[nodiscard]] FemFeedbackKernel fem_feedback_kernel(const BeamModel& model,
                                                    const Eigen::Ref<const Eigen::MatrixXd>& gain);

/// The coefficients of the regular part K_h - w D_h of the kernel of `gain`:
/// rho A (F - w I) M^-1. The identity is subtracted from F before the solve with M, so the
/// O(1) regular part is not the difference of two O(1/h) kernels each carrying the solve's
/// rounding.
/// @throws as fem_feedback_kernel, and std::invalid_argument unless w is finite.
[[nodiscard]] Eigen::MatrixXd regular_kernel_coefficients(
    const BeamModel& model, const Eigen::Ref<const Eigen::MatrixXd>& gain, double delta_weight);

/// K(x_i, xi_j) = psi(x_i)^T C psi(xi_j) for coefficients C (e.g.
/// FemFeedbackKernel::coefficients, or discrete_identity_coefficients for D_h).
/// @throws std::invalid_argument as deflection_basis_matrix (loads.hpp), or unless C is
///         square of the model's free DOFs.
[[nodiscard]] Eigen::MatrixXd evaluate_fem_kernel(
    const BeamModel& model, const Eigen::Ref<const Eigen::MatrixXd>& coefficients,
    const std::vector<double>& rows_m, const std::vector<double>& columns_m);

}  // namespace beamlqr::fem
