#pragma once
/// @file
/// The linear-quadratic-Gaussian (LQG) controller assembled from the regulator and the
/// Kalman filter, its closed loop and its exact cost.
///
/// Plant x' = A x + B u + G w, y = C x + v (intensities W, V); cost
/// J = lim E[x^T Q x + u^T R u]. The optimal output feedback is u = -K x^ with K the LQR gain
/// of (A, B, Q, R) and x^ the Kalman estimate (gain L): the controller
///   x^' = (A - B K - L C) x^ + L y,   u = -K x^
/// (the separation principle: Wonham 1968; Anderson & Moore 1990, ch. 8). In the coordinates
/// (x, e = x - x^) the closed loop is block triangular, [A - B K, B K; 0, A - L C], so its
/// poles are those of the regulator and of the estimator, and
/// J = tr(P_c G W G^T) + tr(P_f K^T R K) with P_c, P_f the two Riccati solutions.

#include <Eigen/Dense>
#include <limits>

#include "beamlqr/control/care.hpp"
#include "beamlqr/control/kalman_filter.hpp"
#include "beamlqr/control/state_space.hpp"

namespace beamlqr::control {

/// The LQG controller, its closed loop and its cost.
struct LqgResult {
  CareResult regulator;  ///< solve_care(A, B, Q, R): K = regulator.gain, P_c = regulator.P
  KalmanResult filter;   ///< kalman_filter(A, G, C, W, V): L = filter.L, P_f = filter.P
  /// The controller (A - B K - L C, L, -K, 0): input y, output u, n states.
  Eigen::MatrixXd controller_A, controller_B, controller_C;
  /// The closed loop on (x, x^): [A, -B K; L C, A - B K - L C] (2n x 2n).
  Eigen::MatrixXd closed_loop;
  /// Eigenvalues of closed_loop (LAPACK dgees on its balanced form).
  Eigen::VectorXcd closed_loop_poles;
  /// max over closed_loop_poles of the distance to the nearest pole of the regulator or of
  /// the estimator (regulator.closed_loop_poles, filter.E): zero in exact arithmetic.
  double separation_defect = std::numeric_limits<double>::quiet_NaN();
  /// J from the closed loop's Lyapunov equation Acl X + X Acl^T + Bcl Wcl Bcl^T = 0 in the
  /// coordinates (x, e): J = tr(Qcl X), Qcl the cost of x^T Q x + u^T R u, u = -K (x - e).
  double cost = std::numeric_limits<double>::quiet_NaN();
  /// tr(P_c G W G^T) + tr(P_f K^T R K): the same J from the two Riccati solutions.
  double cost_from_riccati = std::numeric_limits<double>::quiet_NaN();
  /// Relative residual of that Lyapunov equation (lyapunov_relative_residual).
  double cost_lyapunov_residual = std::numeric_limits<double>::quiet_NaN();
  /// First-order estimate of |cost - J| / J from the Lyapunov solve: ||Omega^-1|| (estimated
  /// on the Schur form, balanced coordinates) times the residual and its rounding, times the
  /// weight's norm. cost and cost_from_riccati agree to this plus the two Riccati solutions'
  /// forward_error_estimate.
  double cost_error_estimate = std::numeric_limits<double>::quiet_NaN();

  /// The controller as a StateSpace (D = 0).
  [[nodiscard]] StateSpace controller() const;
};

/// The LQG controller of the plant above: the regulator by solve_care(A, B, Q, R, options),
/// the filter by kalman_filter(A, G, C, W, V, options), then the closed loop, its poles and
/// J by one Lyapunov solve of order 2n (Bartels-Stewart, balanced, one refinement step). Cost: the
/// two Riccati solves, then ~ 25 (2n)^3 flops for the closed loop's Schur forms and the Lyapunov
/// equation.
/// @throws std::invalid_argument as solve_care (on A, B, Q, R) and kalman_filter (on G, C, W,
///         V), whose messages name the argument.
/// @throws beamlqr::NumericalError as solve_care and kalman_filter, or if the regulator or
///         the filter is not proved stabilizing (info other than Success).
[[nodiscard]] LqgResult lqg(
    const Eigen::Ref<const Eigen::MatrixXd>& A, const Eigen::Ref<const Eigen::MatrixXd>& B,
    const Eigen::Ref<const Eigen::MatrixXd>& G, const Eigen::Ref<const Eigen::MatrixXd>& C,
    const Eigen::Ref<const Eigen::MatrixXd>& Q, const Eigen::Ref<const Eigen::MatrixXd>& R,
    const Eigen::Ref<const Eigen::MatrixXd>& W, const Eigen::Ref<const Eigen::MatrixXd>& V,
    const CareOptions& options = {});

}  // namespace beamlqr::control
