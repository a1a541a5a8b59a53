#include "beamlqr/control/detail/hamiltonian_balancing.hpp"

#include <algorithm>
#include <cmath>

namespace beamlqr::control::detail {
namespace {

// Bounds the exponents so that no scaled entry can overflow or underflow on its own.
constexpr int kMaxExponent = 200;

}  // namespace

int balancing_step(const BalancingSums& sums, double a_diagonal, double q_diagonal,
                   double g_diagonal, int exponent) {
  // The entries of H~ that involve index i, in F(d) = sum |A~| + the upper triangles of
  // |Q~| and |G~|: off the diagonal they grow (column i of A, Q) or shrink (row i of A,
  // column i of G) like d_i; the diagonal of Q~ grows like d_i^2 and that of G~ shrinks
  // like d_i^-2; the diagonal of A is invariant. Modelling each power exactly makes
  // every accepted step decrease F, so that the sweeps cannot cycle.
  const double d = std::ldexp(1.0, exponent), d_inverse = std::ldexp(1.0, -exponent);
  const double q_scaled = q_diagonal * d * d;
  const double g_scaled = g_diagonal * d_inverse * d_inverse;
  const double growing = d * (sums.a_column + sums.q_column) - a_diagonal - q_scaled;
  const double shrinking = d_inverse * (sums.a_row + sums.g_column) - a_diagonal - g_scaled;
  const double grow_total = growing + q_scaled, shrink_total = shrinking + g_scaled;
  if (!(grow_total > 0.0) || !(shrink_total > 0.0)) return 0;
  const int step = static_cast<int>(std::lround(0.5 * std::log2(shrink_total / grow_total)));
  const int clamped = std::max(-kMaxExponent - exponent, std::min(kMaxExponent - exponent, step));
  if (clamped == 0) return 0;
  const double factor = std::ldexp(1.0, clamped);
  const double before = grow_total + shrink_total;
  const double after = growing * factor + q_scaled * factor * factor + shrinking / factor +
                       g_scaled / (factor * factor);
  return after < 0.95 * before ? clamped : 0;
}

Eigen::VectorXd balance_hamiltonian(const Eigen::MatrixXd& A, const Eigen::MatrixXd& Bt,
                                    const Eigen::MatrixXd& Q) {
  const Eigen::Index n = A.rows();
  // The scaled matrices are never formed: with d = 2^exponent, column i of |A~| sums to
  // d_i sum_j |a_ji| / d_j, row i to (1/d_i) sum_j |a_ij| d_j, row i of |Q~| (symmetric) to
  // d_i sum_j |q_ji| d_j and row i of |G~| to (1/d_i) sum_j |g_ji| / d_j: contiguous dot
  // products with the columns of |A|, |A|^T, |Q| and |G| (O(n^2) per sweep, no strided
  // row updates).
  const Eigen::MatrixXd a = A.cwiseAbs();
  const Eigen::MatrixXd a_transpose = a.transpose();
  const Eigen::MatrixXd g = (Bt.transpose() * Bt).cwiseAbs();
  const Eigen::MatrixXd q = Q.cwiseAbs();
  Eigen::VectorXi exponent = Eigen::VectorXi::Zero(n);
  Eigen::VectorXd d = Eigen::VectorXd::Ones(n), d_inverse = Eigen::VectorXd::Ones(n);
  for (int sweep = 0; sweep < kBalancingMaxSweeps; ++sweep) {
    bool changed = false;
    for (Eigen::Index i = 0; i < n; ++i) {
      const BalancingSums sums{a.col(i).dot(d_inverse), q.col(i).dot(d), a_transpose.col(i).dot(d),
                               g.col(i).dot(d_inverse)};
      const int step = balancing_step(sums, a(i, i), q(i, i), g(i, i), exponent(i));
      if (step == 0) continue;
      exponent(i) += step;
      d(i) = std::ldexp(1.0, exponent(i));
      d_inverse(i) = std::ldexp(1.0, -exponent(i));
      changed = true;
    }
    if (!changed) break;
  }
  // Common factor 2^k: G~ scales by 4^-k, Q~ by 4^k; equalise their Frobenius norms.
  const double g_norm = (d_inverse.asDiagonal() * g * d_inverse.asDiagonal()).norm();
  const double q_norm = (d.asDiagonal() * q * d.asDiagonal()).norm();
  const int common = block_scaling_exponent(g_norm, q_norm);
  for (Eigen::Index i = 0; i < n; ++i) d(i) = std::ldexp(1.0, exponent(i) + common);
  return d;
}

int block_scaling_exponent(double g_norm, double q_norm) {
  if (!(g_norm > 0.0 && q_norm > 0.0)) return 0;
  return static_cast<int>(std::lround(0.25 * std::log2(g_norm / q_norm)));
}

}  // namespace beamlqr::control::detail
