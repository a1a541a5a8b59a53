#pragma once
/// @file
/// Private: LAPACK LU (dgetrf, OpenBLAS on Debian) for the double-precision CARE methods:
/// the in-place inverse of the sign-function iteration, the conditioned inverse of the Schur
/// method's basis X1 and the linear solve of the doubling algorithm.

#include <Eigen/Dense>
#include <optional>

namespace beamlqr::control::detail {

/// Replaces `matrix` by its inverse and sets log|det|; false if it is singular (a zero
/// pivot) or the inverse is not finite; 2 n^3 flops (dgetrf + dgetri). Same contract as
/// LuSymmetricInverse<double>, in blocked LAPACK (benchmarks/eigen_blas compares them). LU
/// rather than a symmetric indefinite inverse, although the iterate is symmetric and that
/// would halve the flops: LAPACK's symmetric indefinite inverses (dsytrf + dsytri2, dsytrf_rk
/// + dsytri_3) are less blocked and slower at these orders (bench_symmetric_inverse).
struct LapackInverse {
  bool operator()(Eigen::MatrixXd& matrix, double& log_abs_determinant) const;
};

/// X^-1 (dgetrf + dgecon + dgetri) when the reciprocal 1-norm condition estimate of X
/// exceeds min_rcond; empty otherwise (a singular X included: rcond = 0). *rcond reports
/// the estimate.
std::optional<Eigen::MatrixXd> inverse_if_conditioned(const Eigen::MatrixXd& matrix,
                                                      double min_rcond, double* rcond);

/// The dense kernels of care_doubling in LAPACK/BLAS (dgetrf + dgecon + dgetrs, dgemm):
/// same contract as EigenDoublingKernels<double>, through the machine's optimized BLAS.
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
