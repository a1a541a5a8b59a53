#include <cmath>
#include <complex>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "beamlqr/control/detail/hamiltonian_balancing.hpp"
#include "beamlqr/control/detail/text.hpp"
#include "closed_loop_lyapunov.hpp"
#include "eigenvalue_condition.hpp"
#include "initial_solution_strategies.hpp"
#include "lapack_inverse.hpp"
#include "real_schur.hpp"

namespace beamlqr::control::detail {
namespace {

using Matrix = Eigen::MatrixXd;
constexpr double kEpsilon = std::numeric_limits<double>::epsilon();
const char* const kFunction = "solve_care";

// P = X2 X1^-1 from a basis [X1; X2] of the Hamiltonian's stable subspace with H X = X T,
// and the refinement operator through A - G P0 = X1 T X1^-1 (first block row of H X = X T).
// Empty when rcond(X1) <= min_rcond, which *rcond reports. X1^-1 is formed explicitly: the
// refinement applies it to every step, and its rounding (~ eps / rcond, relative) only
// reaches P through the small correction.
std::optional<InitialSolution> graph_solution(const Matrix& X, Matrix T, double min_rcond,
                                              double* rcond) {
  const Eigen::Index n = X.cols();
  Matrix X1 = X.topRows(n);
  std::optional<Matrix> X1_inverse = inverse_if_conditioned(X1, min_rcond, rcond);
  if (!X1_inverse) return std::nullopt;
  InitialSolution solution;
  solution.P = X.bottomRows(n) * *X1_inverse;
  solution.symmetry_defect = symmetry_defect(solution.P);
  solution.closed_loop = std::make_shared<const ClosedLoopLyapunov>(
      ClosedLoopLyapunov::similar(std::move(T), std::move(X1), std::move(*X1_inverse)));
  return solution;
}

// Refuses a stable Hamiltonian eigenvalue whose side of the imaginary axis rounding does not
// resolve. The computed T is exact for H + E, ||E||_F ~ eps ||H||_F (dgees), which moves an
// eigenvalue of reciprocal condition number s by up to ~ eps ||H||_F / s (first order, LAPACK
// Users' Guide sec. 4.8.1); a pair lambda, -conj(lambda) that rounding split off an eigenvalue
// on the axis (a Jordan block of order 2: split by ~ sqrt(eps) ||H||, Moro, Burke & Overton
// 1997) has s ~ |Re lambda| / ||H||, so its bound exceeds |Re lambda|. Only eigenvalues with
// |Re lambda| <= sqrt(eps) ||H||_F, where such a split can land, are checked: O(n^2) flops
// each.
// Returns the refusal's message naming the eigenvalue, its bound and s; empty when resolved.
std::optional<std::string> unresolved_stable_eigenvalue(const RealSchurForm& schur, double h_norm) {
  const Eigen::Index size = schur.eigenvalues.size();
  std::vector<bool> near_axis(static_cast<std::size_t>(size), false);
  bool any = false;
  for (Eigen::Index k = 0; k < size; ++k) {
    const double real_part = schur.eigenvalues(k).real();
    near_axis[static_cast<std::size_t>(k)] =
        real_part < 0.0 && -real_part <= std::sqrt(kEpsilon) * h_norm;
    any = any || near_axis[static_cast<std::size_t>(k)];
  }
  if (!any) return std::nullopt;
  const Eigen::VectorXd s = eigenvalue_reciprocal_conditions(schur.schur_form, near_axis);
  for (Eigen::Index k = 0; k < size; ++k) {
    if (!near_axis[static_cast<std::size_t>(k)]) continue;
    const double bound = kEpsilon * h_norm / s(k);
    if (!(-schur.eigenvalues(k).real() > bound)) {
      const std::complex<double> lambda = schur.eigenvalues(k);
      return std::string(
          "solve_care: no stabilizing solution found to working precision: the Hamiltonian "
          "eigenvalue " +
          to_text(lambda.real()) + (lambda.imag() < 0.0 ? " - " : " + ") +
          to_text(std::abs(lambda.imag())) +
          "i has a real part within its rounding error bound eps ||H||_F / s = " + to_text(bound) +
          " (eigenvalue reciprocal condition s = " + to_text(s(k)) +
          ", dtrsna): either it lies on the imaginary axis, where a mode is not stabilizable "
          "by B or not detectable through Q, or the problem's data are too far apart in scale "
          "for double precision to tell");
    }
  }
  return std::nullopt;
}

// Throws the refusal of unresolved_stable_eigenvalue. The normwise bound depends on the
// coordinates (an unbalanced H of widely spread entries has small s for well-placed
// eigenvalues), so a refusal in unbalanced coordinates is judged again on the balanced
// Hamiltonian, which the default method uses: one more real Schur form, only in that case.
void require_resolved_stable_eigenvalues(const BalancedEquation& eq, const RealSchurForm& schur,
                                         double h_norm) {
  const std::optional<std::string> failure = unresolved_stable_eigenvalue(schur, h_norm);
  if (!failure) return;
  const Eigen::VectorXd d = balance_hamiltonian(eq.A, eq.Bt, eq.Q);
  if (!(d.array() == 1.0).all()) {
    const Eigen::VectorXd d_inverse = d.cwiseInverse();
    const Eigen::MatrixXd A = d_inverse.asDiagonal() * eq.A * d.asDiagonal();
    const Eigen::MatrixXd G = d_inverse.asDiagonal() * eq.G * d_inverse.asDiagonal();
    const Eigen::MatrixXd Q = d.asDiagonal() * eq.Q * d.asDiagonal();
    const Eigen::Index n = A.rows();
    Eigen::MatrixXd H(2 * n, 2 * n);
    H << A, -G, -Q, -A.transpose();
    if (!unresolved_stable_eigenvalue(real_schur(H, SchurVectors::Skip), H.blueNorm())) return;
  }
  throw NumericalError(*failure);
}

}  // namespace

// Laub's (1979) method on the real Schur form H = U T U^T, computed unordered. The basis of
// the stable subspace is first taken from the eigenvectors of the stable eigenvalues
// (dtrevc3 on T: Potter's 1966 basis, through the Schur form), which is cheaper than
// reordering T. When that basis is ill conditioned (close or defective stable eigenvalues:
// rcond(X1) <= sqrt(eps), so that P0's error ~ eps / rcond could exceed what one refinement
// step removes), T is reordered (dtrsen) and the Schur vectors [U11; U21] are the basis.
InitialSolution schur_strategy(const BalancedEquation& eq) {
  const Eigen::Index n = eq.A.rows();
  Matrix H(2 * n, 2 * n);
  H << eq.A, -eq.G, -eq.Q, -eq.A.transpose();
  RealSchurForm schur = real_schur(H);
  const auto stable = (schur.eigenvalues.real().array() < 0.0).count();
  if (stable != n) {
    const std::string count = std::to_string(stable) +
                              " Hamiltonian eigenvalues have Re < 0, not n = " + std::to_string(n);
    // Eigenvalues below sqrt(eps) ||H|| are not placed reliably relative to the imaginary
    // axis: with such a spread (e.g. an extreme Q against B R^-1 B^T) the count does not tell
    // an unstabilizable mode from a badly scaled problem, and the message says both.
    const double h_norm = H.cwiseAbs().colwise().sum().maxCoeff();
    const double smallest = schur.eigenvalues.cwiseAbs().minCoeff();
    if (smallest < std::sqrt(kEpsilon) * h_norm) {
      throw NumericalError(
          std::string(kFunction) + ": no stabilizing solution found: " + count +
          " (Hamiltonian eigenvalues from |lambda| = " + to_text(smallest) + " to " +
          to_text(schur.eigenvalues.cwiseAbs().maxCoeff()) + ", ||H||_1 = " + to_text(h_norm) +
          ", below sqrt(eps) ||H||_1 not resolved): either a mode at or near the imaginary axis "
          "is not stabilizable by B or not detectable through Q, or Q and B R^-1 B^T are too far "
          "apart in scale for double precision to tell");
    }
    throw_no_stabilizing_solution(kFunction, count);
  }
  require_resolved_stable_eigenvalues(eq, schur, H.blueNorm());
  double rcond = 0.0;
  {
    StableEigenvectors eigen = stable_eigenvectors(schur);
    if (auto solution = graph_solution(eigen.vectors, std::move(eigen.block_form),
                                       std::sqrt(kEpsilon), &rcond)) {
      return std::move(*solution);
    }
  }
  reorder_stable_first(schur);
  // The stable subspace is a graph [I; P] exactly when U11 is invertible; rcond below eps
  // means it is not, to working precision.
  std::optional<InitialSolution> solution = graph_solution(
      schur.schur_vectors.leftCols(n), schur.schur_form.topLeftCorner(n, n), kEpsilon, &rcond);
  if (!solution) {
    throw_no_stabilizing_solution(
        kFunction,
        "the stable invariant subspace is not a graph (rcond(U11) = " + to_text(rcond) + ")");
  }
  solution->reordered_schur_form = true;
  return std::move(*solution);
}

}  // namespace beamlqr::control::detail
