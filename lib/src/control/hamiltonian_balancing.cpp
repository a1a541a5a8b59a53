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
  Eigen::MatrixXd a = A.cwiseAbs();
  Eigen::MatrixXd g = (Bt.transpose() * Bt).cwiseAbs();
  Eigen::MatrixXd q = Q.cwiseAbs();
  Eigen::VectorXi exponent = Eigen::VectorXi::Zero(n);
  for (int sweep = 0; sweep < kMaxSweeps; ++sweep) {
    bool changed = false;
    for (Eigen::Index i = 0; i < n; ++i) {
      // Entries of H~ that grow with d_i (column i of A, Q) and shrink with it (row i of
      // A, G); the diagonal of A is invariant.
      const double growing = a.col(i).sum() - a(i, i) + q.row(i).sum();
      const double shrinking = a.row(i).sum() - a(i, i) + g.row(i).sum();
      if (!(growing > 0.0) || !(shrinking > 0.0)) continue;
      const int step = static_cast<int>(std::lround(0.5 * std::log2(shrinking / growing)));
      const int clamped =
          std::max(-kMaxExponent - exponent(i), std::min(kMaxExponent - exponent(i), step));
      if (clamped == 0) continue;
      const double factor = std::ldexp(1.0, clamped);
      if (!(growing * factor + shrinking / factor < 0.95 * (growing + shrinking))) continue;
      exponent(i) += clamped;
      a.col(i) *= factor;
      a.row(i) /= factor;
      q.col(i) *= factor;
      q.row(i) *= factor;
      g.col(i) /= factor;
      g.row(i) /= factor;
      changed = true;
    }
    if (!changed) break;
  }
  // Common factor 2^k: G~ scales by 4^-k, Q~ by 4^k; equalise their Frobenius norms.
  const double g_norm = g.norm(), q_norm = q.norm();
  int common = 0;
  if (g_norm > 0.0 && q_norm > 0.0) {
    common = static_cast<int>(std::lround(0.25 * std::log2(g_norm / q_norm)));
  }
  Eigen::VectorXd d(n);
  for (Eigen::Index i = 0; i < n; ++i) d(i) = std::ldexp(1.0, exponent(i) + common);
  return d;
}

}  // namespace beamlqr::control::detail
