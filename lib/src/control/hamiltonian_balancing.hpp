#pragma once
/// @file
/// Private: symplectic diagonal balancing of the Riccati Hamiltonian.

#include <Eigen/Dense>

namespace beamlqr::control::detail {

/// Scales d (powers of two) of the coordinates x = D x~ that balance the Hamiltonian
/// H = [A, -G; -Q, -A^T], G = Bt^T Bt, under the symplectic similarity diag(D, D^-1):
/// A~ = D^-1 A D, G~ = D^-1 G D^-1, Q~ = D Q D. Osborne's iteration as in LAPACK dgebal
/// (1-norms, a scale is accepted when it reduces row + column norm by 5%), applied to the
/// pair of rows/columns i and n+i, which one scale d_i moves in opposite directions; then
/// one common factor 2^k with ||G~||_F ~ ||Q~||_F (the block scaling c = sqrt(||Q||/||G||)
/// of SLICOT SB02MD). Powers of two make every transformation exact.
Eigen::VectorXd balance_hamiltonian(const Eigen::MatrixXd& A, const Eigen::MatrixXd& Bt,
                                    const Eigen::MatrixXd& Q);

}  // namespace beamlqr::control::detail
