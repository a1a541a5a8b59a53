#pragma once
/// @file
/// The steady-state Kalman filter (Kalman-Bucy): the filter Riccati equation
///   A P + P A^T - (P C^T + G N) V^-1 (C P + N^T G^T) + G W G^T = 0
/// for the stabilizing error covariance P, and the filter gain L.
///
/// Model: x' = A x + G w, y = C x + v, with white noises of intensities
/// E[w(t) w(s)^T] = W delta(t - s), E[v(t) v(s)^T] = V delta(t - s) and cross-intensity
/// E[w(t) v(s)^T] = N delta(t - s). The estimator x^' = A x^ + L (y - C x^) with
/// L = (P C^T + G N) V^-1 minimises the steady-state error covariance P = E[e e^T],
/// e = x - x^ (Kalman & Bucy 1961; Anderson & Moore 1979, ch. 3).
///
/// Duality (Kalman 1960): transposing the filter equation gives the regulator equation
///   A_d^T P + P A_d - (P B_d + N_d) R_d^-1 (B_d^T P + N_d^T) + Q_d = 0
/// of the dual data A_d = A^T, B_d = C^T, Q_d = G W G^T, R_d = V, N_d = G N, whose gain is
/// F_d = L^T and whose closed loop A_d - B_d F_d = (A - L C)^T has the estimator's poles.
/// kalman_filter solves exactly that regulator with solve_care: it inherits its scaling,
/// balancing, methods, refinement, stability proof and estimates, and its relative residual
/// is the filter equation's (the norms of a matrix and of its transpose agree).

#include <Eigen/Dense>
#include <string>

#include "beamlqr/control/care.hpp"

namespace beamlqr::control {

/// The steady-state filter and its diagnostics, in python-control's lqe order (L, P, E).
struct KalmanResult {
  Eigen::MatrixXd L;   ///< filter gain (P C^T + G N) V^-1, n x p
  Eigen::MatrixXd P;   ///< stabilizing error covariance, n x n, exactly symmetric
  Eigen::VectorXcd E;  ///< estimator poles: eigenvalues of A - L C, all with Re < 0
  /// The dual regulator's result (CareResult): dual.P equals P, dual.gain equals L^T,
  /// dual.closed_loop_poles equals E. Its relative_residual (of the filter equation; with N,
  /// of the equivalent equation with A - G N V^-1 C and G (W - N V^-1 N^T) G^T),
  /// stability_margin (of A - L C), condition_estimate and forward_error_estimate (of P), info
  /// and info_detail are the filter's diagnostics.
  CareResult dual;

  /// One line: "kalman filter: " and the dual's report.
  [[nodiscard]] std::string report() const;
};

/// Stabilizing solution of the filter Riccati equation above (no cross-intensity) and the
/// Kalman gain L = P C^T V^-1, by solve_care on the dual data (A^T, C^T, G W G^T, V). W need
/// not be semidefinite (as solve_care's Q), but must be symmetric; V must be symmetric
/// positive definite. A stabilizing P exists when (A, C) is detectable and (A, G W^1/2)
/// has no uncontrollable mode on the imaginary axis (W >= 0). Cost: forming G W G^T,
/// 2 n^2 q + 2 n q^2 flops, then solve_care on n states and p inputs.
/// @param A n x n, G n x q (the noise input), C p x n, W q x q, V p x p.
/// @throws std::invalid_argument (naming kalman_filter and the filter's arguments A, G, C, W,
///         V, N) on non-conforming or empty sizes, non-finite entries, W or V not symmetric,
///         V not positive definite, or invalid options.
/// @throws beamlqr::NumericalError as solve_care, when no stabilizing solution exists.
[[nodiscard]] KalmanResult kalman_filter(const Eigen::Ref<const Eigen::MatrixXd>& A,
                                         const Eigen::Ref<const Eigen::MatrixXd>& G,
                                         const Eigen::Ref<const Eigen::MatrixXd>& C,
                                         const Eigen::Ref<const Eigen::MatrixXd>& W,
                                         const Eigen::Ref<const Eigen::MatrixXd>& V,
                                         const CareOptions& options = {});

/// As above with the cross-intensity N (q x p) of the process and the sensor noise:
/// L = (P C^T + G N) V^-1, by solve_care on (A^T, C^T, G W G^T, V, G N). [W, N; N^T, V]
/// need not be semidefinite.
/// @throws as above; also if N is not q x p or has non-finite entries.
[[nodiscard]] KalmanResult kalman_filter(const Eigen::Ref<const Eigen::MatrixXd>& A,
                                         const Eigen::Ref<const Eigen::MatrixXd>& G,
                                         const Eigen::Ref<const Eigen::MatrixXd>& C,
                                         const Eigen::Ref<const Eigen::MatrixXd>& W,
                                         const Eigen::Ref<const Eigen::MatrixXd>& V,
                                         const Eigen::Ref<const Eigen::MatrixXd>& N,
                                         const CareOptions& options);

}  // namespace beamlqr::control
