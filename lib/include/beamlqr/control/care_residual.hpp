#pragma once
/// @file
/// The relative residual of a continuous-time algebraic Riccati equation, generic in the
/// scalar type.

#include <Eigen/Dense>

namespace beamlqr::control {

/// Relative residual of A^T P + P A - P G P + Q = 0:
///   ||A^T P + P A - P G P + Q||_F / (||Q||_F + 2 ||A^T P||_F + ||P G P||_F),
/// with G = B R^-1 B^T. It is the backward error of P relative to the size of the terms
/// (small when P solves a nearby equation), not its forward error (see
/// CareResult::forward_error_estimate). Zero denominators give the absolute residual.
template <class Scalar>
[[nodiscard]] Scalar care_relative_residual_generic(
    const Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>& A,
    const Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>& G,
    const Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>& Q,
    const Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>& P) {
  using Matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
  const Matrix AtP = A.transpose() * P;
  const Matrix GP = G * P;
  const Matrix PGP = P.transpose() * GP;
  const Matrix residual = AtP + AtP.transpose() - PGP + Q;
  const Scalar scale = Q.norm() + Scalar(2) * AtP.norm() + PGP.norm();
  return scale > Scalar(0) ? Scalar(residual.norm() / scale) : Scalar(residual.norm());
}

}  // namespace beamlqr::control
