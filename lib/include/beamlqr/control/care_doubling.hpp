#pragma once
/// @file
/// The structure-preserving doubling algorithm (SDA) for A^T P + P A - P G P + Q = 0
/// (Chu, Fan & Lin 2005), generic in the scalar type: solve_care uses it in double with
/// LAPACK's LU, tests may use it in long double.

#include <Eigen/Dense>
#include <cmath>
#include <limits>

#include "beamlqr/core/error.hpp"

namespace beamlqr::control {

/// Outcome of the doubling iteration.
template <class Scalar>
struct DoublingCareSolution {
  Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic> P;  ///< stabilizing solution
  Scalar gamma = Scalar(0);                                 ///< Cayley parameter used
  Scalar symmetry_defect = Scalar(0);  ///< ||H - H^T||_F / ||H||_F, last iterate, unsymmetrized
  int iterations = 0;                  ///< doubling steps taken
  ComputationInfo info = ComputationInfo::NumericalIssue;  ///< Success, NoConvergence, ...
};

/// Dense kernels of care_doubling in Eigen (any scalar type): partial-pivoting LU solves and
/// determinants, and products. care_doubling calls only these three members, so a double-precision
/// policy can hand them to LAPACK/BLAS.
template <class Scalar>
struct EigenDoublingKernels {
  using Matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
  /// Overwrites rhs by M^-1 rhs (M may be destroyed); false if M is singular to working
  /// precision (reciprocal condition estimate below eps) or the solution is not finite.
  bool solve(Matrix& matrix, Matrix& rhs) const {
    const Eigen::PartialPivLU<Matrix> lu(matrix);
    if (!(lu.rcond() > std::numeric_limits<Scalar>::epsilon())) return false;
    rhs = lu.solve(rhs);
    return rhs.allFinite();
  }
  /// log|det M| by partial-pivoting LU (M may be destroyed); false if M is exactly singular.
  bool log_abs_determinant(Matrix& matrix, Scalar& value) const {
    using std::abs;
    using std::log;
    const Eigen::PartialPivLU<Matrix> lu(matrix);
    value = Scalar(0);
    for (Eigen::Index k = 0; k < matrix.rows(); ++k) {
      const Scalar pivot = abs(lu.matrixLU()(k, k));
      if (!(pivot > Scalar(0))) return false;
      value += log(pivot);
    }
    return true;
  }
  /// C = op(X) Y + beta C with op(X) = X or X^T (C does not alias X or Y).
  void multiply(const Eigen::Ref<const Matrix>& X, bool transpose_x,
                const Eigen::Ref<const Matrix>& Y, Scalar beta, Eigen::Ref<Matrix> C) const {
    if (beta == Scalar(0)) {
      C.setZero();
    } else if (beta != Scalar(1)) {
      C *= beta;
    }
    if (transpose_x) {
      C.noalias() += X.transpose() * Y;
    } else {
      C.noalias() += X * Y;
    }
  }
};

/// The Cayley parameter of care_doubling: gamma = |det H|^(1/2n) for the Hamiltonian
/// H = [A, -G; -Q, -A^T], the geometric mean of the moduli of its eigenvalues (the
/// determinantal scaling of the sign function, Byers 1987). The contraction factor of an
/// eigenvalue lambda of H under the Cayley transform, |(lambda + gamma)/(lambda - gamma)|, is
/// a function of lambda/gamma alone; this gamma centres log|lambda/gamma| on the spectrum,
/// which on a structural model spanning decades of frequency (omega_1 .. omega_max in
/// energy coordinates) balances the slowest contraction at both ends. One LU of order 2n
/// (kernels.log_abs_determinant), about 2/3 (2n)^3 flops; the step counts it gives on the beam
/// models are in the report's solver section (scripts/bench-care).
/// Returns 0 if H is exactly singular (then no stabilizing solution exists).
template <class Scalar, class Kernels = EigenDoublingKernels<Scalar>>
[[nodiscard]] Scalar doubling_parameter(
    const Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>& A,
    const Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>& G,
    const Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>& Q,
    const Kernels& kernels = Kernels()) {
  using Matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
  using std::exp;
  const Eigen::Index n = A.rows();
  Matrix H(2 * n, 2 * n);
  H << A, -G, -Q, -A.transpose();
  Scalar log_abs_determinant(0);
  if (!kernels.log_abs_determinant(H, log_abs_determinant)) return Scalar(0);
  return exp(log_abs_determinant / Scalar(2 * n));
}

/// Stabilizing solution of A^T P + P A - P G P + Q = 0 (G, Q symmetric positive
/// semidefinite, n x n) by the structure-preserving doubling algorithm (Chu, Fan & Lin 2005,
/// Algorithm SDA). The Cayley transform (H - gamma I)^-1 (H + gamma I) of the Hamiltonian,
/// gamma > 0, maps its stable eigenvalues into the unit disc and gives, with
/// A_g = A - gamma I and W = A_g^T + Q A_g^-1 G,
///   E_0 = F_0^T = I + 2 gamma W^-T,  G_0 = 2 gamma A_g^-1 G W^-1,  H_0 = 2 gamma W^-1 Q A_g^-1;
/// the doubling step (one LU of I + G_k H_k per step, F_k = E_k^T throughout)
///   E_{k+1} = E_k (I + G_k H_k)^-1 E_k,
///   G_{k+1} = G_k + E_k (I + G_k H_k)^-1 G_k E_k^T,
///   H_{k+1} = H_k + E_k^T H_k (I + G_k H_k)^-1 E_k
/// squares the Cayley eigenvalues at each step, so H_k -> P quadratically (error
/// ~ rho^(2^k), rho the largest Cayley modulus of a stable eigenvalue). G_k and H_k are
/// symmetrized at every step. Stop when the relative change ||H_{k+1} - H_k||_F /
/// ||H_{k+1}||_F, which is the size of the correction term and so goes to zero with E_k, is
/// at most eps: further steps cannot change H beyond rounding.
/// gamma <= 0 selects doubling_parameter(A, G, Q). `kernels` supplies the LU solves and
/// products (EigenDoublingKernels by default). info = NoConvergence after max_iterations steps (the
/// last iterate is returned); NumericalIssue if A - gamma I, W or I + G_k H_k is singular to
/// working precision, an iterate is not finite, H is exactly singular, or the iteration
/// still moves after digits + 6 steps (59 in double), by which every Cayley eigenvalue
/// farther than eps from the unit circle has decayed below eps^2: eigenvalues of H on or
/// numerically at the imaginary axis (or gamma an eigenvalue of A).
/// @throws std::invalid_argument if the sizes do not conform or max_iterations < 1.
template <class Scalar, class Kernels = EigenDoublingKernels<Scalar>>
[[nodiscard]] DoublingCareSolution<Scalar> care_doubling(
    const Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>& A,
    const Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>& G,
    const Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>& Q, Scalar gamma,
    int max_iterations, const Kernels& kernels = Kernels()) {
  using Matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
  const Eigen::Index n = A.rows();
  require(A.cols() == n && G.rows() == n && G.cols() == n && Q.rows() == n && Q.cols() == n,
          "care_doubling: A, G and Q must be square of the same order");
  require(max_iterations >= 1, "care_doubling: max_iterations must be >= 1");
  DoublingCareSolution<Scalar> solution;
  if (!(gamma > Scalar(0))) gamma = doubling_parameter<Scalar>(A, G, Q, kernels);
  solution.gamma = gamma;
  if (!(gamma > Scalar(0) && gamma < std::numeric_limits<Scalar>::infinity())) return solution;
  const Matrix identity = Matrix::Identity(n, n);

  // Initial step: A_g^-1 G, A_g^-T Q = (Q A_g^-1)^T, then W^-1 [I, Q A_g^-1].
  Matrix shifted = A - gamma * identity;
  Matrix inverse_times_g = G;
  if (!kernels.solve(shifted, inverse_times_g)) return solution;
  shifted = A.transpose() - gamma * identity;
  Matrix q_times_inverse = Q;  // A_g^-T Q, transposed below
  if (!kernels.solve(shifted, q_times_inverse)) return solution;
  q_times_inverse.transposeInPlace();
  Matrix W = A.transpose() - gamma * identity;
  kernels.multiply(Q, false, inverse_times_g, Scalar(1), W);
  Matrix rhs(n, 2 * n);
  rhs << identity, q_times_inverse;
  if (!kernels.solve(W, rhs)) return solution;
  const Scalar two_gamma = Scalar(2) * gamma;
  Matrix E = (identity + two_gamma * rhs.leftCols(n)).transpose();
  Matrix Hk = two_gamma * rhs.rightCols(n);
  Matrix Gk(n, n);
  kernels.multiply(inverse_times_g, false, rhs.leftCols(n), Scalar(0), Gk);
  Gk *= two_gamma;
  const auto symmetrize = [](Matrix& M) {
    const Matrix transpose = M.transpose();
    M = (M + transpose) / Scalar(2);
  };
  symmetrize(Hk);
  symmetrize(Gk);

  // A Cayley eigenvalue mu with 1 - |mu| >= eps has |mu|^(2^k) <= exp(-2^k eps) < eps^2 at
  // k = digits + 6 (2^k eps = 2^7 in double); an iteration still moving then has eigenvalues
  // of H within rounding of the imaginary axis.
  const int axis_steps = std::numeric_limits<Scalar>::digits + 6;
  Matrix M(n, n), EY(n, n), HY(n, n), correction(n, n);
  for (int iteration = 1; iteration <= max_iterations; ++iteration) {
    solution.iterations = iteration;
    M = identity;
    kernels.multiply(Gk, false, Hk, Scalar(1), M);
    rhs << E, Gk;
    if (!kernels.solve(M, rhs)) return solution;  // rhs = (I + G H)^-1 [E, G]
    // G += (E Y) E^T = E (E Y)^T, Y = (I + G H)^-1 G: the term is symmetric.
    kernels.multiply(E, false, rhs.rightCols(n), Scalar(0), EY);
    const Matrix EYt = EY.transpose();
    kernels.multiply(E, false, EYt, Scalar(1), Gk);
    kernels.multiply(Hk, false, rhs.leftCols(n), Scalar(0), HY);
    kernels.multiply(E, true, HY, Scalar(0), correction);
    Hk += correction;
    kernels.multiply(E, false, rhs.leftCols(n), Scalar(0), EY);
    E.swap(EY);
    // A non-finite entry of E or G reaches H through the next correction and the solve
    // checks its result, so finite norms of H and of the change suffice here.
    const Scalar h_norm = Hk.norm();
    const Scalar change = correction.norm();
    if (!(h_norm < std::numeric_limits<Scalar>::infinity() &&
          change < std::numeric_limits<Scalar>::infinity())) {
      return solution;
    }
    const bool converged = change <= std::numeric_limits<Scalar>::epsilon() * h_norm;
    if (converged || iteration == max_iterations) {
      solution.symmetry_defect =
          h_norm > Scalar(0) ? Scalar((Hk - Hk.transpose()).norm() / h_norm) : Scalar(0);
    }
    symmetrize(Hk);
    if (converged) {
      solution.info = ComputationInfo::Success;
      break;
    }
    symmetrize(Gk);
    if (iteration == axis_steps) return solution;  // NumericalIssue: at the axis
    if (iteration == max_iterations) solution.info = ComputationInfo::NoConvergence;
  }
  solution.P = std::move(Hk);
  return solution;
}

}  // namespace beamlqr::control
