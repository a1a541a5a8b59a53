#pragma once
/// @file
/// Private: LAPACK LU (dgetrf, OpenBLAS on Debian) for the double-precision CARE methods:
/// the in-place inverse of the sign-function iteration, the conditioned inverse of the Schur
/// method's basis X1 and the linear solve of the doubling algorithm.

#include <Eigen/Dense>
#include <optional>

namespace beamlqr::control::detail {

/// Replaces `matrix` by its inverse and sets log|det|; false if it is singular (a zero
/// pivot) or the inverse is not finite. Same contract as LuSymmetricInverse<double>, about
/// three times faster at the orders of the beam Hamiltonians (benchmarks/eigen_blas). LU
/// rather than a symmetric indefinite inverse, although the iterate is symmetric and that
/// would halve the flops: LAPACK's dsytrf + dsytri2 (or dsytrf_rk + dsytri_3) take 1.6-2.4x
/// the time of dgetrf + dgetri at orders 392 to 1592 (bench_symmetric_inverse, one core).
struct LapackInverse {
  bool operator()(Eigen::MatrixXd& matrix, double& log_abs_determinant) const;
};

/// X^-1 (dgetrf + dgecon + dgetri) when the reciprocal 1-norm condition estimate of X
/// exceeds min_rcond; empty otherwise (a singular X included: rcond = 0). *rcond reports
/// the estimate.
std::optional<Eigen::MatrixXd> inverse_if_conditioned(const Eigen::MatrixXd& matrix,
                                                      double min_rcond, double* rcond);

/// The dense kernels of care_doubling in LAPACK/BLAS (dgetrf + dgecon + dgetrs, dgemm):
/// same contract as EigenDoublingKernels<double>, several times faster (OpenBLAS uses the
/// machine's vector units, which a portable build of Eigen does not).
struct LapackDoublingKernels {
  /// Overwrites rhs by M^-1 rhs (M destroyed); false if the reciprocal 1-norm condition
  /// estimate of M is below eps or the solution is not finite.
  bool solve(Eigen::MatrixXd& matrix, Eigen::MatrixXd& rhs) const;
  /// log|det M| (dgetrf; M destroyed); false if M is exactly singular.
  bool log_abs_determinant(Eigen::MatrixXd& matrix, double& value) const;
  /// C = op(X) Y + beta C, op(X) = X or X^T.
  void multiply(const Eigen::Ref<const Eigen::MatrixXd>& X, bool transpose_x,
                const Eigen::Ref<const Eigen::MatrixXd>& Y, double beta,
                Eigen::Ref<Eigen::MatrixXd> C) const;
};

}  // namespace beamlqr::control::detail
