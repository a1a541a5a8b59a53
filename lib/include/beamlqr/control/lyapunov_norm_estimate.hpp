#pragma once
/// @file
/// ||Omega^-1|| = 1/sep(A^T, -A) of a Lyapunov operator by the power method on
/// Omega^-* Omega^-1: the condition estimates of the Lyapunov and Riccati solvers.

#include <Eigen/Dense>

#include "beamlqr/control/quasi_triangular_lyapunov.hpp"

namespace beamlqr::control {

/// Estimate (a lower bound) of ||Omega^-1||_F for a Lyapunov operator Omega on symmetric
/// n x n matrices, by `iterations` steps of the power method on Omega^-* Omega^-1, given
/// `solve(X)` that overwrites X by +-Omega^-1(X) and `solve_adjoint(X)` by +-Omega^-*(X)
/// (the sign does not change a norm). 2 iterations - Omega^-1, Omega^-*, Omega^-1: three
/// solves - come within 15% of the converged value on the beam models; the first Omega^-1
/// alone, from a generic start, can be 50x low.
template <class Matrix, class Solve, class SolveAdjoint>
[[nodiscard]] typename Matrix::Scalar lyapunov_operator_inverse_norm_estimate(
    Eigen::Index n, const Solve& solve, const SolveAdjoint& solve_adjoint, int iterations = 2) {
  using Scalar = typename Matrix::Scalar;
  Matrix X = Matrix::Ones(n, n) + Matrix::Identity(n, n);
  X /= X.norm();
  Scalar estimate(0);
  for (int k = 0; k < iterations; ++k) {
    Matrix Y = X;
    solve(Y);
    const Scalar y_norm = Y.norm();
    if (y_norm > estimate) estimate = y_norm;
    if (k + 1 == iterations) break;  // the adjoint step would only start another iteration
    X = Y / y_norm;
    solve_adjoint(X);
    X /= X.norm();
  }
  return estimate;
}

/// Estimate (a lower bound) of ||Omega^-1|| = 1/sep(A^T, -A) for Omega(X) = A^T X + X A on
/// symmetric matrices in the Frobenius norm, from the real Schur form T of A alone (the norm
/// is the same in Schur coordinates, U being orthogonal).
template <class Scalar>
[[nodiscard]] Scalar lyapunov_inverse_norm_estimate(
    const Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>& schur_form, int iterations = 2) {
  using Matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
  return lyapunov_operator_inverse_norm_estimate<Matrix>(
      schur_form.rows(),
      [&schur_form](Matrix& X) { solve_quasi_triangular_lyapunov<Scalar>(schur_form, X); },
      [&schur_form](Matrix& X) { solve_quasi_triangular_lyapunov_adjoint<Scalar>(schur_form, X); },
      iterations);
}
}  // namespace beamlqr::control
