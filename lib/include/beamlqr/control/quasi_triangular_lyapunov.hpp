#pragma once
/// @file
/// The Bartels-Stewart kernel (Bartels & Stewart 1972): T^T Y + Y T = C and its adjoint for
/// an upper quasi-triangular T (a real Schur form), generic in the scalar type so that tests
/// can solve the same equation in long double or quad precision.

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>

#include "beamlqr/control/scaled_complex.hpp"
#include "beamlqr/core/error.hpp"

namespace beamlqr::control {

namespace detail {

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
}  // namespace beamlqr::control
