#pragma once
/// @file
/// Private: in-place inverse of a general matrix by LAPACK dgetrf + dgetri (OpenBLAS on
/// Debian), the inverter of the double-precision sign-function iteration.

#include <Eigen/Dense>

namespace beamlqr::control::detail {

/// Replaces `matrix` by its inverse and sets log|det|; false if it is singular (a zero
/// pivot) or the inverse is not finite. Same contract as LuSymmetricInverse<double>, about
/// three times faster at the orders of the beam Hamiltonians (benchmarks/eigen_blas).
struct LapackInverse {
  bool operator()(Eigen::MatrixXd& matrix, double& log_abs_determinant) const;
};

}  // namespace beamlqr::control::detail
