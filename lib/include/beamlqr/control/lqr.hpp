#pragma once
/// @file
/// Linear-quadratic regulator and the cost of any static state feedback.

#include <Eigen/Dense>

#include "beamlqr/control/care.hpp"
#include "beamlqr/control/state_space.hpp"

namespace beamlqr::control {

/// Optimal state feedback u = -F x minimising J = int_0^inf (x^T Q x + u^T R u) dt for
/// x' = A x + B u: F = R^-1 B^T P with P the stabilizing CARE solution (Kalman 1960; paper
/// eqs. 41-42). The result holds F (`gain`), P, the closed-loop poles and the solver
/// diagnostics; the optimal cost from x0 is x0^T P x0.
/// @throws as solve_care.
[[nodiscard]] CareResult lqr(const Eigen::Ref<const Eigen::MatrixXd>& A,
                             const Eigen::Ref<const Eigen::MatrixXd>& B,
                             const Eigen::Ref<const Eigen::MatrixXd>& Q,
                             const Eigen::Ref<const Eigen::MatrixXd>& R,
                             const CareOptions& options = {});

/// lqr for a StateSpace model (its A and B; C and D are not used).
[[nodiscard]] CareResult lqr(const StateSpace& model, const Eigen::Ref<const Eigen::MatrixXd>& Q,
                             const Eigen::Ref<const Eigen::MatrixXd>& R,
                             const CareOptions& options = {});

/// Cost of a static state feedback u = -F x.
struct StaticGainCost {
  bool stabilizing = false;  ///< A - B F Hurwitz; otherwise the cost is infinite
  double J = std::numeric_limits<double>::infinity();  ///< x0^T X x0
  Eigen::MatrixXd X;                                   ///< cost matrix (empty when not stabilizing)
  Eigen::VectorXcd closed_loop_poles;                  ///< eigenvalues of A - B F
  double relative_residual = std::numeric_limits<double>::quiet_NaN();  ///< of the Lyapunov eq.
};

/// J = x0^T X x0 = int_0^inf (x^T Q x + u^T R u) dt for u = -F x from x(0) = x0, where
/// (A - B F)^T X + X (A - B F) + Q + F^T R F = 0 (Bartels-Stewart). Any gain F (m x n),
/// e.g. a decentralized one; for the LQR gain, X = P. A gain that does not stabilize
/// A - B F has infinite cost: stabilizing = false, J = +inf.
/// @throws std::invalid_argument on non-conforming sizes, non-finite entries, Q or R not
///         symmetric.
[[nodiscard]] StaticGainCost static_gain_cost(const Eigen::Ref<const Eigen::MatrixXd>& A,
                                              const Eigen::Ref<const Eigen::MatrixXd>& B,
                                              const Eigen::Ref<const Eigen::MatrixXd>& Q,
                                              const Eigen::Ref<const Eigen::MatrixXd>& R,
                                              const Eigen::Ref<const Eigen::MatrixXd>& F,
                                              const Eigen::Ref<const Eigen::VectorXd>& x0);

}  // namespace beamlqr::control
