#pragma once
/// @file
/// Continuous-time Lyapunov equations A^T X + X A + Q = 0 by the Bartels-Stewart method on
/// the real Schur form (Bartels & Stewart 1972). The kernel is generic in the scalar type so
/// that tests can solve the same equation in long double or quad precision; the double
/// entry points take the Schur form from LAPACK.

#include <Eigen/Dense>
#include <cmath>
#include <complex>
#include <limits>
#include <sstream>
#include <string>
#include <utility>

#include "beamlqr/core/error.hpp"

namespace beamlqr::control {

namespace detail {

/// alpha + i delta as scale * (a + i d) with scale = max(|alpha|, |delta|), so that
/// a^2 + d^2 lies in [1, 2]: no square below can overflow or underflow.
template <class Scalar>
struct ScaledComplex {
  Scalar scale, a, d;
  ScaledComplex(Scalar alpha, Scalar delta) {
    using std::abs;
    scale = abs(alpha) > abs(delta) ? abs(alpha) : abs(delta);
    a = scale > Scalar(0) ? alpha / scale : Scalar(0);
    d = scale > Scalar(0) ? delta / scale : Scalar(0);
  }
  [[nodiscard]] Scalar modulus() const {
    using std::sqrt;
    return scale * sqrt(a * a + d * d);
  }
};

/// |alpha + i delta| without overflow or underflow.
template <class Scalar>
Scalar complex_modulus(Scalar alpha, Scalar delta) {
  return ScaledComplex<Scalar>(alpha, delta).modulus();
}

/// Overwrites (re, im) by (re + i im) / (alpha + i delta), alpha + i delta != 0.
template <class Scalar>
void divide_complex(Scalar alpha, Scalar delta, Scalar& re, Scalar& im) {
  const ScaledComplex<Scalar> divisor(alpha, delta);
  const Scalar denominator = (divisor.a * divisor.a + divisor.d * divisor.d) * divisor.scale;
  const Scalar quotient_re = (re * divisor.a + im * divisor.d) / denominator;
  im = (im * divisor.a - re * divisor.d) / denominator;
  re = quotient_re;
}

/// A diagonal block of a quasi-triangular T that is normal: 1 x 1, or 2 x 2 [a, b; -b, a]
/// (the eigenvalue block form stable_eigenvectors and dtrevc3 produce).
template <class Matrix>
bool is_normal_block(const Matrix& T, Eigen::Index start, Eigen::Index size) {
  return size == 1 || (T(start, start) == T(start + 1, start + 1) &&
                       T(start, start + 1) == -T(start + 1, start));
}

/// T_ii^T Y + Y T_jj = C in place (Y overwrites C, si x sj) for normal blocks, in closed form:
/// with T = a I + b J, J = [0, 1; -1, 0], and Y = p I + q J + r K + s L (K = diag(1, -1),
/// L = [0, 1; 1, 0]; J commutes with I, J and anticommutes with K, L), the 2 x 2 equation
/// splits into (p + i q)(alpha + i (b_j - b_i)) = c_I + i c_J and
/// (r + i s)(alpha + i (b_i + b_j)) = c_K + i c_L, alpha = a_i + a_j; a 1 x 2 or 2 x 1 pair
/// into one such division, a 1 x 1 pair into y = c / alpha. The moduli divided by are the
/// singular values of the pair's (normal) operator: when the smallest is <= singular_pivot,
/// Y is left as it is and the result is false.
template <class Matrix, class Block>
bool solve_normal_block_pair(const Matrix& T, Eigen::Index ri, Eigen::Index si, Eigen::Index cj,
                             Eigen::Index sj, typename Matrix::Scalar singular_pivot, Block& Y) {
  using Scalar = typename Matrix::Scalar;
  const Scalar alpha = T(ri, ri) + T(cj, cj);
  const Scalar b_i = si == 2 ? T(ri, ri + 1) : Scalar(0);
  const Scalar b_j = sj == 2 ? T(cj, cj + 1) : Scalar(0);
  if (si == 1 || sj == 1) {
    // A row [y1, y2] (T_jj 2 x 2) or a column [y1; y2] (T_ii 2 x 2): y1 + i y2 is divided by
    // alpha + i b, b that of the 2 x 2 block (0 for a 1 x 1 pair).
    const Scalar b = si == 2 ? b_i : b_j;
    if (!(complex_modulus(alpha, b) > singular_pivot)) return false;
    if (si == 1 && sj == 1) {
      Y(0, 0) /= alpha;
      return true;
    }
    divide_complex(alpha, b, Y(0, 0), si == 2 ? Y(1, 0) : Y(0, 1));
    return true;
  }
  const Scalar difference = b_j - b_i, sum = b_i + b_j;
  if (!(complex_modulus(alpha, difference) > singular_pivot) ||
      !(complex_modulus(alpha, sum) > singular_pivot)) {
    return false;
  }
  Scalar p = (Y(0, 0) + Y(1, 1)) / Scalar(2), q = (Y(0, 1) - Y(1, 0)) / Scalar(2);
  Scalar r = (Y(0, 0) - Y(1, 1)) / Scalar(2), s = (Y(0, 1) + Y(1, 0)) / Scalar(2);
  divide_complex(alpha, difference, p, q);
  divide_complex(alpha, sum, r, s);
  Y(0, 0) = p + r;
  Y(1, 1) = p - r;
  Y(0, 1) = q + s;
  Y(1, 0) = s - q;
  return true;
}

}  // namespace detail

/// Solves T^T Y + Y T = C in place (C is overwritten by Y) for an upper quasi-triangular T
/// (the real Schur form: 1x1 and 2x2 diagonal blocks, the latter marked by a non-zero
/// subdiagonal entry). C must be symmetric; Y is then symmetric and only the blocks on and
/// below the diagonal are solved, the others mirrored. Each diagonal block pair is a
/// Kronecker system of order <= 4 (Bartels & Stewart 1972), solved in closed form when both
/// blocks are normal (detail::solve_normal_block_pair).
/// @throws beamlqr::NumericalError when a block pair is singular to working precision
///         (eigenvalues with lambda_i + lambda_j ~ 0: the equation has no unique solution).
template <class Scalar>
void solve_quasi_triangular_lyapunov(const Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>& T,
                                     Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>& C) {
  // Blocks of at most 2 x 2 and their Kronecker systems of order <= 4 live on the stack.
  using Block = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic, 0, 2, 2>;
  using Kronecker = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic, 0, 4, 4>;
  using KroneckerVector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1, 0, 4, 1>;
  const Eigen::Index n = T.rows();
  Eigen::Matrix<Eigen::Index, Eigen::Dynamic, 1> start(n + 1);
  Eigen::Index blocks = 0;
  for (Eigen::Index k = 0; k < n;) {
    start(blocks++) = k;
    k += (k + 1 < n && T(k + 1, k) != Scalar(0)) ? 2 : 1;
  }
  start(blocks) = n;
  // A block-diagonal T (the eigenvalue block form of a diagonalizable matrix) decouples the
  // equation into independent block pairs: the coupling products below would only add zeros.
  bool block_diagonal = true;
  for (Eigen::Index b = 1; b < blocks && block_diagonal; ++b) {
    const Eigen::Index column = start(b), width = start(b + 1) - column;
    block_diagonal = T.block(0, column, column, width).cwiseAbs().maxCoeff() == Scalar(0);
  }
  const Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic> Tt = T.transpose();
  // A block pair whose Kronecker matrix has a pivot below this is treated as singular: it
  // is the perturbation of lambda_i + lambda_j that rounding T's entries alone can produce
  // (LAPACK dtrsyl's smin; dtrsyl perturbs such pivots, we report them).
  const Scalar t_norm = T.cwiseAbs().maxCoeff();
  const Scalar singular_pivot = std::numeric_limits<Scalar>::epsilon() * (t_norm > 0 ? t_norm : 1);
  // Column block j of T^T Y + Y T = C, rows i >= j (Y_kj = Y_jk^T for k < j is known):
  //   T_ii^T Y_ij + Y_ij T_jj = C_ij - sum_{l<j} Y_il T_lj - sum_{k<i} T_ki^T Y_kj.
  // The terms with l < j or k < j only involve solved columns and are applied to the whole
  // column block as two products; the terms with j <= k < i are applied right-looking, as
  // each Y_kj is solved.
  for (Eigen::Index bj = 0; bj < blocks; ++bj) {
    const Eigen::Index cj = start(bj), sj = start(bj + 1) - cj, below = n - cj;
    if (cj > 0 && !block_diagonal) {
      C.block(cj, cj, below, sj).noalias() -= C.block(cj, 0, below, cj) * T.block(0, cj, cj, sj);
      C.block(cj, cj, below, sj).noalias() -=
          T.block(0, cj, cj, below).transpose() * C.block(0, cj, cj, sj);
    }
    const Block Tjj = T.block(cj, cj, sj, sj);
    const bool normal_j = detail::is_normal_block(T, cj, sj);
    for (Eigen::Index bi = bj; bi < blocks; ++bi) {
      const Eigen::Index ri = start(bi), si = start(bi + 1) - ri;
      const auto require_regular = [&](bool regular) {
        if (regular) return;
        std::ostringstream message;
        message << "solve_quasi_triangular_lyapunov: singular Lyapunov operator (eigenvalues "
                   "with lambda_i + lambda_j ~ 0 at diagonal blocks "
                << bi << ", " << bj << ")";
        throw NumericalError(message.str());
      };
      Block Yij = C.block(ri, cj, si, sj);
      if (normal_j && detail::is_normal_block(T, ri, si)) {
        require_regular(detail::solve_normal_block_pair(T, ri, si, cj, sj, singular_pivot, Yij));
      } else {
        // Kronecker system (I (x) T_ii^T + T_jj^T (x) I) vec(Y_ij) = vec(rhs).
        const Eigen::Index m = si * sj;
        Kronecker kron = Kronecker::Zero(m, m);
        for (Eigen::Index q = 0; q < sj; ++q) {
          for (Eigen::Index p = 0; p < si; ++p) {
            for (Eigen::Index pp = 0; pp < si; ++pp)
              kron(q * si + p, q * si + pp) += T(ri + pp, ri + p);
            for (Eigen::Index qq = 0; qq < sj; ++qq) kron(q * si + p, qq * si + p) += Tjj(qq, q);
          }
        }
        const Eigen::FullPivLU<Kronecker> lu(kron);
        require_regular(lu.matrixLU().diagonal().cwiseAbs().minCoeff() > singular_pivot);
        KroneckerVector vec_rhs(m);
        for (Eigen::Index q = 0; q < sj; ++q)
          for (Eigen::Index p = 0; p < si; ++p) vec_rhs(q * si + p) = Yij(p, q);
        const KroneckerVector y = lu.solve(vec_rhs);
        for (Eigen::Index q = 0; q < sj; ++q)
          for (Eigen::Index p = 0; p < si; ++p) Yij(p, q) = y(q * si + p);
      }
      C.block(ri, cj, si, sj) = Yij;
      // Rank-si update of the rest of the column block, as contiguous axpys on columns of
      // T^T (a 2 x 2 right factor is too small for a dgemm call to pay).
      const Eigen::Index next = ri + si, rest = n - next;
      for (Eigen::Index q = 0; q < sj && rest > 0 && !block_diagonal; ++q)
        for (Eigen::Index p = 0; p < si; ++p)
          C.col(cj + q).segment(next, rest) -= Yij(p, q) * Tt.col(ri + p).segment(next, rest);
    }
    // Mirror the solved column block into the row block (Y symmetric).
    C.block(cj, cj + sj, sj, below - sj) = C.block(cj + sj, cj, below - sj, sj).transpose();
    if (sj == 2) C(cj, cj + 1) = C(cj + 1, cj);
  }
}

/// Eigenvalues of an upper quasi-triangular T (a real Schur form), read from its 1 x 1 and
/// 2 x 2 diagonal blocks.
template <class Scalar>
[[nodiscard]] Eigen::Matrix<std::complex<Scalar>, Eigen::Dynamic, 1> quasi_triangular_eigenvalues(
    const Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>& schur_form) {
  using std::abs;
  using std::sqrt;
  const Eigen::Index n = schur_form.rows();
  Eigen::Matrix<std::complex<Scalar>, Eigen::Dynamic, 1> values(n);
  for (Eigen::Index k = 0; k < n;) {
    if (k + 1 < n && schur_form(k + 1, k) != Scalar(0)) {
      const Scalar a = schur_form(k, k), b = schur_form(k, k + 1);
      const Scalar c = schur_form(k + 1, k), d = schur_form(k + 1, k + 1);
      const Scalar mean = (a + d) / Scalar(2);
      const Scalar imag = sqrt(abs((a - d) * (a - d) / Scalar(4) + b * c));
      values(k) = std::complex<Scalar>(mean, imag);
      values(k + 1) = std::complex<Scalar>(mean, -imag);
      k += 2;
    } else {
      values(k) = std::complex<Scalar>(schur_form(k, k), Scalar(0));
      k += 1;
    }
  }
  return values;
}

/// Estimate (a lower bound) of ||Omega^-1||_F for a Lyapunov operator Omega on symmetric
/// n x n matrices, by `iterations` steps of the power method on Omega^-* Omega^-1, given
/// `solve(X)` that overwrites X by +-Omega^-1(X) and `solve_adjoint(X)` by +-Omega^-*(X)
/// (the sign does not change a norm). 2 iterations - Omega^-1, Omega^-*, Omega^-1: three
/// solves - come within 15% of the converged value on the beam models; the first Omega^-1
/// alone, from a generic start, can be 50x low.
template <class Matrix, class Solve, class SolveAdjoint>
[[nodiscard]] typename Matrix::Scalar lyapunov_operator_inverse_norm_estimate(
    Eigen::Index n, const Solve& solve, const SolveAdjoint& solve_adjoint, int iterations = 2) {
  using Scalar = typename Matrix::Scalar;
  Matrix X = Matrix::Ones(n, n) + Matrix::Identity(n, n);
  X /= X.norm();
  Scalar estimate(0);
  for (int k = 0; k < iterations; ++k) {
    Matrix Y = X;
    solve(Y);
    const Scalar y_norm = Y.norm();
    if (y_norm > estimate) estimate = y_norm;
    if (k + 1 == iterations) break;  // the adjoint step would only start another iteration
    X = Y / y_norm;
    solve_adjoint(X);
    X /= X.norm();
  }
  return estimate;
}

/// Solves T Y + Y T^T = C in place for an upper quasi-triangular T (the adjoint of
/// solve_quasi_triangular_lyapunov): with the reversal permutation Pi it is
/// S^T Y' + Y' S = C' for the upper quasi-triangular S = Pi T^T Pi, Y' = Pi Y Pi.
template <class Scalar>
void solve_quasi_triangular_lyapunov_adjoint(
    const Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>& T,
    Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>& C) {
  const Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic> flipped_form =
      T.transpose().reverse();
  Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic> flipped = C.reverse();
  solve_quasi_triangular_lyapunov<Scalar>(flipped_form, flipped);
  C = flipped.reverse();
}

/// Estimate (a lower bound) of ||Omega^-1|| = 1/sep(A^T, -A) for Omega(X) = A^T X + X A on
/// symmetric matrices in the Frobenius norm, from the real Schur form T of A alone (the norm
/// is the same in Schur coordinates, U being orthogonal).
template <class Scalar>
[[nodiscard]] Scalar lyapunov_inverse_norm_estimate(
    const Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>& schur_form, int iterations = 2) {
  using Matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
  return lyapunov_operator_inverse_norm_estimate<Matrix>(
      schur_form.rows(),
      [&schur_form](Matrix& X) { solve_quasi_triangular_lyapunov<Scalar>(schur_form, X); },
      [&schur_form](Matrix& X) { solve_quasi_triangular_lyapunov_adjoint<Scalar>(schur_form, X); },
      iterations);
}

/// Bartels-Stewart solver for A^T X + X A + Q = 0 that keeps the real Schur form
/// A = U T U^T, so that many right-hand sides (Newton-Kleinman steps, condition estimation)
/// cost O(n^3) each without refactorising A.
template <class Scalar>
class LyapunovSolverT {
 public:
  using Matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;

  /// From a real Schur form A = U T U^T (T upper quasi-triangular, U orthogonal).
  LyapunovSolverT(Matrix schur_form, Matrix schur_vectors)
      : schur_form_(std::move(schur_form)), schur_vectors_(std::move(schur_vectors)) {}

  /// Computes the real Schur form with Eigen (any scalar type Eigen supports).
  /// @throws std::invalid_argument if A is not square or not finite;
  ///         beamlqr::NumericalError if the Schur iteration does not converge.
  static LyapunovSolverT from_matrix(const Matrix& A) {
    require(A.rows() == A.cols() && A.rows() > 0, "LyapunovSolver: A must be square and non-empty");
    require(A.allFinite(), "LyapunovSolver: A has non-finite entries");
    Eigen::RealSchur<Matrix> schur(A);
    if (schur.info() != Eigen::Success) {
      throw NumericalError("LyapunovSolver: real Schur iteration did not converge");
    }
    return LyapunovSolverT(schur.matrixT(), schur.matrixU());
  }

  /// X with A^T X + X A + Q = 0 (Q symmetric, n x n).
  /// @throws std::invalid_argument on a size mismatch; beamlqr::NumericalError if the
  ///         equation is singular (lambda_i + lambda_j ~ 0).
  [[nodiscard]] Matrix solve(const Matrix& Q) const {
    return solve_in_schur_coordinates(
        Q, [this](Matrix& C) { solve_quasi_triangular_lyapunov<Scalar>(schur_form_, C); });
  }

  /// X with A X + X A^T + Q = 0, the adjoint equation (used by norm estimators).
  [[nodiscard]] Matrix solve_adjoint(const Matrix& Q) const {
    return solve_in_schur_coordinates(
        Q, [this](Matrix& C) { solve_quasi_triangular_lyapunov_adjoint<Scalar>(schur_form_, C); });
  }

  /// Eigenvalues of A, read from the diagonal blocks of T.
  [[nodiscard]] Eigen::Matrix<std::complex<Scalar>, Eigen::Dynamic, 1> eigenvalues() const {
    return quasi_triangular_eigenvalues<Scalar>(schur_form_);
  }

  [[nodiscard]] Eigen::Index size() const { return schur_form_.rows(); }
  [[nodiscard]] const Matrix& schur_form() const { return schur_form_; }
  [[nodiscard]] const Matrix& schur_vectors() const { return schur_vectors_; }

  /// Estimate (a lower bound) of ||Omega^-1|| = 1/sep(A^T, -A) for the Lyapunov operator
  /// Omega(X) = A^T X + X A: lyapunov_inverse_norm_estimate on the Schur form T.
  [[nodiscard]] Scalar inverse_operator_norm_estimate(int iterations = 2) const {
    return lyapunov_inverse_norm_estimate<Scalar>(schur_form_, iterations);
  }

 private:
  // X = U Y U^T with `kernel` solving the quasi-triangular equation for Y in place, from
  // C = -U^T Q U.
  template <class Kernel>
  Matrix solve_in_schur_coordinates(const Matrix& Q, const Kernel& kernel) const {
    check_size(Q);
    Matrix C = -(schur_vectors_.transpose() * Q * schur_vectors_);
    symmetrize(C);
    kernel(C);
    Matrix X = schur_vectors_ * C * schur_vectors_.transpose();
    symmetrize(X);
    return X;
  }

  void check_size(const Matrix& Q) const {
    require(Q.rows() == schur_form_.rows() && Q.cols() == schur_form_.rows(),
            "LyapunovSolver: Q must be " + std::to_string(schur_form_.rows()) + " x " +
                std::to_string(schur_form_.rows()) + ", got " + std::to_string(Q.rows()) + " x " +
                std::to_string(Q.cols()));
  }
  static void symmetrize(Matrix& M) {
    const Matrix upper = M.transpose();
    M = (M + upper) / Scalar(2);
  }

  Matrix schur_form_;
  Matrix schur_vectors_;
};

/// Double-precision solver.
using LyapunovSolver = LyapunovSolverT<double>;

/// LyapunovSolver for A with the real Schur form from LAPACK (dgees), faster than Eigen's.
/// A is taken as given, unbalanced: on stiff models (entries from 1 to omega_max^2) balance
/// it first by a diagonal similarity, as solve_lyapunov and static_gain_cost do, or the
/// singularity test, relative to max |T|, can reject a lambda_i + lambda_j that is small
/// only against the largest eigenvalues.
/// @throws std::invalid_argument if A is not square, empty or not finite;
///         beamlqr::NumericalError if the Schur iteration does not converge.
[[nodiscard]] LyapunovSolver make_lyapunov_solver(const Eigen::Ref<const Eigen::MatrixXd>& A);

/// X solving A^T X + X A + Q = 0 (Bartels & Stewart 1972), Q symmetric, in coordinates
/// balanced by a diagonal similarity of powers of two (exact). For a Hurwitz A and
/// Q >= 0, X >= 0 is the observability-type Gramian X = int_0^inf e^{A^T t} Q e^{A t} dt.
/// @throws std::invalid_argument on non-square or non-conforming sizes, non-finite entries
///         or a non-symmetric Q; beamlqr::NumericalError if lambda_i(A) + lambda_j(A) ~ 0.
[[nodiscard]] Eigen::MatrixXd solve_lyapunov(const Eigen::Ref<const Eigen::MatrixXd>& A,
                                             const Eigen::Ref<const Eigen::MatrixXd>& Q);

/// ||A^T X + X A + Q||_F / (||Q||_F + 2 ||A^T X||_F), the backward-error measure of a
/// Lyapunov solution (the Lyapunov analogue of care_relative_residual).
template <class Scalar>
[[nodiscard]] Scalar lyapunov_relative_residual(
    const Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>& A,
    const Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>& Q,
    const Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>& X) {
  using Matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
  const Matrix AtX = A.transpose() * X;
  const Matrix residual = AtX + AtX.transpose() + Q;
  const Scalar scale = Q.norm() + Scalar(2) * AtX.norm();
  return scale > Scalar(0) ? Scalar(residual.norm() / scale) : Scalar(residual.norm());
}

}  // namespace beamlqr::control
