#pragma once
/// @file
/// Detail interface of the control module (not a stable API; shared with the distributed module):
/// symplectic diagonal balancing of the Riccati Hamiltonian.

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

/// At most this many sweeps over the indices of balance_hamiltonian.
inline constexpr int kBalancingMaxSweeps = 100;

/// The sums over j of balance_hamiltonian's index i in the current scaling d (|.| entrywise):
/// |a_ji| / d_j, |q_ji| d_j, |a_ij| d_j and |g_ji| / d_j, the diagonal terms included.
struct BalancingSums {
  double a_column = 0.0, q_column = 0.0, a_row = 0.0, g_column = 0.0;
};

/// The change of exponent(i) (d_i = 2^exponent) that balance_hamiltonian makes at index i
/// given its sums and the diagonal entries |a_ii|, |q_ii|, |g_ii|; 0 when the step is not
/// accepted. Shared with the distributed balancing, so that both take the same decisions.
[[nodiscard]] int balancing_step(const BalancingSums& sums, double a_diagonal, double q_diagonal,
                                 double g_diagonal, int exponent);

/// The exponent k of the common factor 2^k of balance_hamiltonian, which scales G~ by 4^-k
/// and Q~ by 4^k so that their Frobenius norms g_norm, q_norm come within a factor 2 of each
/// other; 0 when either is zero. Shared with the distributed solver.
int block_scaling_exponent(double g_norm, double q_norm);

}  // namespace beamlqr::control::detail
