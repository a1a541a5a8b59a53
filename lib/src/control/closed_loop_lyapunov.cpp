#include "closed_loop_lyapunov.hpp"

#include <limits>
#include <utility>

#include "beamlqr/control/lyapunov.hpp"

namespace beamlqr::control::detail {
namespace {

using Matrix = Eigen::MatrixXd;

Matrix symmetric_part(const Matrix& M) { return (M + M.transpose()) / 2.0; }

// T is block diagonal with 1 x 1 blocks and 2 x 2 blocks [a, b; -b, a] (normal), the form
// stable_eigenvectors returns; a 2 x 2 block is marked by its non-zero subdiagonal entry.
bool normal_block_diagonal(const Matrix& T) {
  const Eigen::Index n = T.rows();
  for (Eigen::Index k = 0; k < n;) {
    const bool pair = k + 1 < n && T(k + 1, k) != 0.0;
    const Eigen::Index width = pair ? 2 : 1;
    if (pair && !(T(k, k) == T(k + 1, k + 1) && T(k, k + 1) == -T(k + 1, k))) return false;
    const Eigen::Index next = k + width;
    if (next < n && T.block(k, next, width, n - next).cwiseAbs().maxCoeff() != 0.0) return false;
    if (next < n && T.block(next, k, n - next, width).cwiseAbs().maxCoeff() != 0.0) return false;
    k = next;
  }
  return true;
}

// V T for a block-diagonal T with blocks of order <= 2, in O(n^2) (a dense product would
// multiply mostly zeros).
Matrix times_block_diagonal(const Matrix& V, const Matrix& T) {
  const Eigen::Index n = T.rows();
  Matrix product(V.rows(), n);
  for (Eigen::Index k = 0; k < n;) {
    const Eigen::Index width = (k + 1 < n && T(k + 1, k) != 0.0) ? 2 : 1;
    product.middleCols(k, width).noalias() = V.middleCols(k, width) * T.block(k, k, width, width);
    k += width;
  }
  return product;
}

}  // namespace

ClosedLoopLyapunov ClosedLoopLyapunov::orthogonal(Matrix T, Matrix U) {
  return ClosedLoopLyapunov(std::move(T), std::move(U), std::nullopt);
}

ClosedLoopLyapunov ClosedLoopLyapunov::similar(Matrix T, Matrix V, Matrix V_inverse) {
  return ClosedLoopLyapunov(std::move(T), std::move(V), std::move(V_inverse));
}

ClosedLoopLyapunov::ClosedLoopLyapunov(Matrix T, Matrix V, std::optional<Matrix> V_inverse)
    : schur_form_(std::move(T)), basis_(std::move(V)), basis_inverse_(std::move(V_inverse)) {}

// Ac^T X + X Ac + R = 0 with Ac = V T V^-1: Y = V^T X V solves T^T Y + Y T = -V^T R V.
Matrix ClosedLoopLyapunov::solve(const Matrix& R) const {
  Matrix Y = -symmetric_part(basis_.transpose() * R * basis_);
  solve_quasi_triangular_lyapunov<double>(schur_form_, Y);
  if (!basis_inverse_) return symmetric_part(basis_ * Y * basis_.transpose());
  return symmetric_part(basis_inverse_->transpose() * Y * *basis_inverse_);
}

// Ac X + X Ac^T + S = 0: Z = V^-1 X V^-T solves T Z + Z T^T = -V^-1 S V^-T.
Matrix ClosedLoopLyapunov::solve_adjoint(const Matrix& S) const {
  Matrix Z = basis_inverse_
                 ? Matrix(-symmetric_part(*basis_inverse_ * S * basis_inverse_->transpose()))
                 : Matrix(-symmetric_part(basis_.transpose() * S * basis_));
  solve_quasi_triangular_lyapunov_adjoint<double>(schur_form_, Z);
  return symmetric_part(basis_ * Z * basis_.transpose());
}

double ClosedLoopLyapunov::inverse_norm_estimate() const {
  return lyapunov_operator_inverse_norm_estimate<Matrix>(
      schur_form_.rows(), [this](Matrix& X) { X = solve(X); },
      [this](Matrix& X) { X = solve_adjoint(X); });
}

double ClosedLoopLyapunov::basis_condition() const {
  return basis_inverse_ ? basis_.norm() * basis_inverse_->norm() : 1.0;
}

std::optional<BoundedPoles> ClosedLoopLyapunov::bounded_poles(const Matrix& closed_loop) const {
  if (!basis_inverse_ || !normal_block_diagonal(schur_form_)) return std::nullopt;
  const Matrix& V = basis_;
  const Matrix residual = closed_loop * V - times_block_diagonal(V, schur_form_);
  const double v_inverse_norm = basis_inverse_->norm();
  // |fl(Ac V - V T) - (Ac V - V T)| <= gamma_{n+2} (|Ac| |V| + |V| |T|) elementwise (Higham
  // 2002, sec. 3.5), bounded in the Frobenius norm by the product of norms.
  const double n = static_cast<double>(V.rows());
  const double gamma = (n + 2.0) * std::numeric_limits<double>::epsilon();
  const double rounding = gamma * (closed_loop.norm() + schur_form_.norm()) * V.norm();
  BoundedPoles poles;
  poles.values = quasi_triangular_eigenvalues<double>(schur_form_);
  poles.error_bound = 2.0 * ((*basis_inverse_ * residual).norm() + v_inverse_norm * rounding);
  return poles;
}

}  // namespace beamlqr::control::detail
