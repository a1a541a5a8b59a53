#pragma once
/// @file
/// Continuous-time Lyapunov equations A^T X + X A + Q = 0 by the Bartels-Stewart method on
/// the real Schur form (Bartels & Stewart 1972): a solver that keeps the form for many
/// right-hand sides, generic in the scalar type (its kernel: quasi_triangular_lyapunov.hpp),
/// and the double entry points, which take the Schur form from LAPACK.

#include <Eigen/Dense>
#include <complex>
#include <string>
#include <utility>

#include "beamlqr/control/lyapunov_norm_estimate.hpp"
#include "beamlqr/control/quasi_triangular_eigenvalues.hpp"
#include "beamlqr/control/quasi_triangular_lyapunov.hpp"
#include "beamlqr/core/error.hpp"

namespace beamlqr::control {

/// Bartels-Stewart solver for A^T X + X A + Q = 0 that keeps the real Schur form
/// A = U T U^T, so that many right-hand sides (Newton-Kleinman steps, condition estimation)
/// cost O(n^3) each without refactorising A.
template <class Scalar>
class LyapunovSolverT {
 public:
  using Matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;

  /// From a real Schur form A = U T U^T (T upper quasi-triangular, U orthogonal).
  LyapunovSolverT(Matrix schur_form, Matrix schur_vectors)
      : schur_form_(std::move(schur_form)), schur_vectors_(std::move(schur_vectors)) {}

  /// Computes the real Schur form with Eigen (any scalar type Eigen supports).
  /// @throws std::invalid_argument if A is not square or not finite;
  ///         beamlqr::NumericalError if the Schur iteration does not converge.
  static LyapunovSolverT from_matrix(const Matrix& A) {
    require(A.rows() == A.cols() && A.rows() > 0, "LyapunovSolver: A must be square and non-empty");
    require(A.allFinite(), "LyapunovSolver: A has non-finite entries");
    Eigen::RealSchur<Matrix> schur(A);
    if (schur.info() != Eigen::Success) {
      throw NumericalError("LyapunovSolver: real Schur iteration did not converge");
    }
    return LyapunovSolverT(schur.matrixT(), schur.matrixU());
  }

  /// X with A^T X + X A + Q = 0 (Q symmetric, n x n).
  /// @throws std::invalid_argument on a size mismatch; beamlqr::NumericalError if the
  ///         equation is singular (lambda_i + lambda_j ~ 0).
  [[nodiscard]] Matrix solve(const Matrix& Q) const {
    return solve_in_schur_coordinates(
        Q, [this](Matrix& C) { solve_quasi_triangular_lyapunov<Scalar>(schur_form_, C); });
  }

  /// X with A X + X A^T + Q = 0, the adjoint equation (used by norm estimators).
  [[nodiscard]] Matrix solve_adjoint(const Matrix& Q) const {
    return solve_in_schur_coordinates(
        Q, [this](Matrix& C) { solve_quasi_triangular_lyapunov_adjoint<Scalar>(schur_form_, C); });
  }

  /// Eigenvalues of A, read from the diagonal blocks of T.
  [[nodiscard]] Eigen::Matrix<std::complex<Scalar>, Eigen::Dynamic, 1> eigenvalues() const {
    return quasi_triangular_eigenvalues<Scalar>(schur_form_);
  }

  [[nodiscard]] Eigen::Index size() const { return schur_form_.rows(); }
  [[nodiscard]] const Matrix& schur_form() const { return schur_form_; }
  [[nodiscard]] const Matrix& schur_vectors() const { return schur_vectors_; }

  /// Estimate (a lower bound) of ||Omega^-1|| = 1/sep(A^T, -A) for the Lyapunov operator
  /// Omega(X) = A^T X + X A: lyapunov_inverse_norm_estimate on the Schur form T.
  [[nodiscard]] Scalar inverse_operator_norm_estimate(int iterations = 2) const {
    return lyapunov_inverse_norm_estimate<Scalar>(schur_form_, iterations);
  }

 private:
  // X = U Y U^T with `kernel` solving the quasi-triangular equation for Y in place, from
  // C = -U^T Q U.
  template <class Kernel>
  Matrix solve_in_schur_coordinates(const Matrix& Q, const Kernel& kernel) const {
    check_size(Q);
    Matrix C = -(schur_vectors_.transpose() * Q * schur_vectors_);
    symmetrize(C);
    kernel(C);
    Matrix X = schur_vectors_ * C * schur_vectors_.transpose();
    symmetrize(X);
    return X;
  }

  void check_size(const Matrix& Q) const {
    require(Q.rows() == schur_form_.rows() && Q.cols() == schur_form_.rows(),
            "LyapunovSolver: Q must be " + std::to_string(schur_form_.rows()) + " x " +
                std::to_string(schur_form_.rows()) + ", got " + std::to_string(Q.rows()) + " x " +
                std::to_string(Q.cols()));
  }
  static void symmetrize(Matrix& M) {
    const Matrix upper = M.transpose();
    M = (M + upper) / Scalar(2);
  }

  Matrix schur_form_;
  Matrix schur_vectors_;
};

/// Double-precision solver.
using LyapunovSolver = LyapunovSolverT<double>;

/// LyapunovSolver for A with the real Schur form from LAPACK (dgees), faster than Eigen's.
/// A is taken as given, unbalanced: on stiff models (entries from 1 to omega_max^2) balance
/// it first by a diagonal similarity, as solve_lyapunov and static_gain_cost do, or the
/// singularity test, relative to max |T|, can reject a lambda_i + lambda_j that is small
/// only against the largest eigenvalues.
/// @throws std::invalid_argument if A is not square, empty or not finite;
///         beamlqr::NumericalError if the Schur iteration does not converge.
[[nodiscard]] LyapunovSolver make_lyapunov_solver(const Eigen::Ref<const Eigen::MatrixXd>& A);

/// X solving A^T X + X A + Q = 0 (Bartels & Stewart 1972), Q symmetric, in coordinates
/// balanced by a diagonal similarity of powers of two (exact). For a Hurwitz A and
/// Q >= 0, X >= 0 is the observability-type Gramian X = int_0^inf e^{A^T t} Q e^{A t} dt.
/// @throws std::invalid_argument on non-square or non-conforming sizes, non-finite entries
///         or a non-symmetric Q; beamlqr::NumericalError if lambda_i(A) + lambda_j(A) ~ 0.
[[nodiscard]] Eigen::MatrixXd solve_lyapunov(const Eigen::Ref<const Eigen::MatrixXd>& A,
                                             const Eigen::Ref<const Eigen::MatrixXd>& Q);

/// ||A^T X + X A + Q||_F / (||Q||_F + 2 ||A^T X||_F), the backward-error measure of a
/// Lyapunov solution (the Lyapunov analogue of care_relative_residual).
template <class Scalar>
[[nodiscard]] Scalar lyapunov_relative_residual(
    const Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>& A,
    const Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>& Q,
    const Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>& X) {
  using Matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
  const Matrix AtX = A.transpose() * X;
  const Matrix residual = AtX + AtX.transpose() + Q;
  const Scalar scale = Q.norm() + Scalar(2) * AtX.norm();
  return scale > Scalar(0) ? Scalar(residual.norm() / scale) : Scalar(residual.norm());
}

}  // namespace beamlqr::control
