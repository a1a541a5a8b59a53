#include "hamiltonian_balancing.hpp"

#include <algorithm>
#include <cmath>

namespace beamlqr::control::detail {
namespace {

// Bounds the exponents so that no scaled entry can overflow or underflow on its own.
constexpr int kMaxExponent = 200;
constexpr int kMaxSweeps = 100;

}  // namespace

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
  for (int sweep = 0; sweep < kMaxSweeps; ++sweep) {
    bool changed = false;
    for (Eigen::Index i = 0; i < n; ++i) {
      // The entries of H~ that involve index i, in F(d) = sum |A~| + the upper triangles of
      // |Q~| and |G~|: off the diagonal they grow (column i of A, Q) or shrink (row i of A,
      // column i of G) like d_i; the diagonal of Q~ grows like d_i^2 and that of G~ shrinks
      // like d_i^-2; the diagonal of A is invariant. Modelling each power exactly makes
      // every accepted step decrease F, so that the sweeps cannot cycle.
      const double q_diagonal = q(i, i) * d(i) * d(i);
      const double g_diagonal = g(i, i) * d_inverse(i) * d_inverse(i);
      const double growing =
          d(i) * (a.col(i).dot(d_inverse) + q.col(i).dot(d)) - a(i, i) - q_diagonal;
      const double shrinking =
          d_inverse(i) * (a_transpose.col(i).dot(d) + g.col(i).dot(d_inverse)) - a(i, i) -
          g_diagonal;
      const double grow_total = growing + q_diagonal, shrink_total = shrinking + g_diagonal;
      if (!(grow_total > 0.0) || !(shrink_total > 0.0)) continue;
      const int step = static_cast<int>(std::lround(0.5 * std::log2(shrink_total / grow_total)));
      const int clamped =
          std::max(-kMaxExponent - exponent(i), std::min(kMaxExponent - exponent(i), step));
      if (clamped == 0) continue;
      const double factor = std::ldexp(1.0, clamped);
      const double before = grow_total + shrink_total;
      const double after = growing * factor + q_diagonal * factor * factor + shrinking / factor +
                           g_diagonal / (factor * factor);
      if (!(after < 0.95 * before)) continue;
      exponent(i) += clamped;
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
