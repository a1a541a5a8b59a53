#pragma once
/// @file
/// The scaled matrix sign function method for A^T P + P A - P G P + Q = 0 (Roberts 1971,
/// Byers 1987), generic in the scalar type: solve_care uses it in double, tests in long
/// double or quad precision for reference solutions.

#include <Eigen/Dense>
#include <cmath>
#include <limits>

#include "beamlqr/core/error.hpp"

namespace beamlqr::control {

/// Outcome of the sign-function iteration.
template <class Scalar>
struct SignFunctionCareSolution {
  Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic> P;  ///< stabilizing solution
  int iterations = 0;                                       ///< Newton steps taken
  ComputationInfo info = ComputationInfo::NumericalIssue;   ///< Success, NoConvergence, ...
};

/// Inverse of a symmetric matrix by partial-pivoting LU, with log|det|; the default
/// inverter of care_sign_function. Returns false if the matrix is singular or the inverse
/// is not finite.
template <class Scalar>
struct LuSymmetricInverse {
  bool operator()(Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>& matrix,
                  Scalar& log_abs_determinant) const {
    using std::abs;
    using std::log;
    Eigen::PartialPivLU<Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>> lu(matrix);
    log_abs_determinant = Scalar(0);
    for (Eigen::Index k = 0; k < matrix.rows(); ++k) {
      const Scalar pivot = abs(lu.matrixLU()(k, k));
      if (!(pivot > Scalar(0))) return false;
      log_abs_determinant += log(pivot);
    }
    matrix = lu.inverse();
    return matrix.allFinite();
  }
};

/// Stabilizing solution of A^T P + P A - P G P + Q = 0 (G, Q symmetric, n x n) from the
/// sign of the Hamiltonian H = [A, -G; -Q, -A^T].
///
/// Works with the symmetric W = J H (J = [0, I; -I, 0]): Z_{k+1} = (Z_k/g + g Z_k^-1)/2
/// becomes W_{k+1} = (W_k/g + g J W_k^-1 J)/2, which keeps W symmetric (Byers 1987). The
/// scale g = |det W_k|^(1/2n) (determinantal scaling) is used until the relative step
/// falls below 1e-2, then g = 1 for the quadratically convergent tail. Convergence: the
/// relative step d_k = ||W_{k+1} - W_k||_1 / ||W_{k+1}||_1 estimates the error of W_k, so
/// the error of W_{k+1} is ~ d_k^2; stop once d_k^2 <= 2n eps (Higham 2008, sec. 5.8).
/// P is the least-squares solution of [Z12; Z22 + I] P = -[Z11 + I; Z21] for Z = sign(H)
/// (the stable invariant subspace is the kernel of Z + I).
/// `inverse` replaces W by W^-1 and returns log|det W| (LuSymmetricInverse by default).
/// info = NoConvergence after max_iterations steps; NumericalIssue if W became singular
/// (eigenvalues of H on or near the imaginary axis).
template <class Scalar, class Inverter = LuSymmetricInverse<Scalar>>
[[nodiscard]] SignFunctionCareSolution<Scalar> care_sign_function(
    const Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>& A,
    const Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>& G,
    const Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>& Q, int max_iterations,
    const Inverter& inverse = Inverter()) {
  using Matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
  using std::exp;
  using std::sqrt;
  const Eigen::Index n = A.rows();
  const Eigen::Index order = 2 * n;
  SignFunctionCareSolution<Scalar> solution;
  Matrix W(order, order);
  W.topLeftCorner(n, n) = -Q;
  W.topRightCorner(n, n) = -A.transpose();
  W.bottomLeftCorner(n, n) = -A;
  W.bottomRightCorner(n, n) = G;
  const Scalar stopping_step = sqrt(Scalar(order) * std::numeric_limits<Scalar>::epsilon());
  const Scalar scaling_off_step = Scalar(1e-2);
  bool scaling = true;
  Matrix inverse_w(order, order);
  for (int iteration = 1; iteration <= max_iterations; ++iteration) {
    inverse_w = W;
    Scalar log_abs_determinant(0);
    if (!inverse(inverse_w, log_abs_determinant)) {
      solution.iterations = iteration;
      solution.info = ComputationInfo::NumericalIssue;
      return solution;
    }
    const Scalar g = scaling ? Scalar(exp(log_abs_determinant / Scalar(order))) : Scalar(1);
    // J V J = [-V22, V21; V12, -V11] for V = W^-1.
    Matrix next(order, order);
    next.topLeftCorner(n, n) = -inverse_w.bottomRightCorner(n, n);
    next.topRightCorner(n, n) = inverse_w.bottomLeftCorner(n, n);
    next.bottomLeftCorner(n, n) = inverse_w.topRightCorner(n, n);
    next.bottomRightCorner(n, n) = -inverse_w.topLeftCorner(n, n);
    next = (W / g + g * next) / Scalar(2);
    const Matrix next_transpose = next.transpose();
    next = (next + next_transpose) / Scalar(2);
    const Scalar next_norm = next.cwiseAbs().colwise().sum().maxCoeff();
    const Scalar step = (next - W).cwiseAbs().colwise().sum().maxCoeff() / next_norm;
    W.swap(next);
    solution.iterations = iteration;
    if (!W.allFinite()) {
      solution.info = ComputationInfo::NumericalIssue;
      return solution;
    }
    if (step < scaling_off_step) scaling = false;
    if (!scaling && step <= stopping_step) {
      solution.info = ComputationInfo::Success;
      break;
    }
    if (iteration == max_iterations) solution.info = ComputationInfo::NoConvergence;
  }
  // Z = J^T W = [-W21, -W22; W11, W12]; (Z + I)[I; P] = 0.
  Matrix lhs(order, n), rhs(order, n);
  lhs.topRows(n) = -W.bottomRightCorner(n, n);
  lhs.bottomRows(n) = W.topRightCorner(n, n) + Matrix::Identity(n, n);
  rhs.topRows(n) = W.bottomLeftCorner(n, n) - Matrix::Identity(n, n);
  rhs.bottomRows(n) = -W.topLeftCorner(n, n);
  Matrix P = lhs.householderQr().solve(rhs);
  const Matrix P_transpose = P.transpose();
  solution.P = (P + P_transpose) / Scalar(2);
  if (!solution.P.allFinite()) solution.info = ComputationInfo::NumericalIssue;
  return solution;
}

}  // namespace beamlqr::control
