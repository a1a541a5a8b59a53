#pragma once
/// @file
/// Test and benchmark support: the stabilizing solution of a CARE in IEEE binary128, as a
/// reference for forward errors where no exact solution is known.

#include <Eigen/Dense>
#include <optional>

namespace beamlqr::testing {

/// A reference solution, rounded to double, and the binary128 relative residual it met.
struct QuadCareReference {
  Eigen::MatrixXd X;
  double relative_residual = 0.0;
};

/// 0 = Q + A^T X + X A - X B R^-1 B^T X solved in binary128 (Boost.Multiprecision float128,
/// unit roundoff 9.6e-35): the generic sign-function kernel (care_sign_function), then
/// Newton-Kleinman steps with the generic Lyapunov solver until the relative residual is
/// below `residual_target` (at most `max_newton_steps`). Its forward error is then about
/// condition * residual_target, far below what a double solver can reach.
/// @returns nothing when the sign iteration does not converge or the target is not met.
[[nodiscard]] std::optional<QuadCareReference> quad_care_reference(
    const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
    const Eigen::MatrixXd& R, double residual_target = 1e-28, int max_newton_steps = 4);

}  // namespace beamlqr::testing
