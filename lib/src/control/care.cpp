#include "beamlqr/control/care.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <sstream>
#include <string>

#include "beamlqr/control/care_doubling.hpp"
#include "beamlqr/control/care_sign_function.hpp"
#include "beamlqr/control/lyapunov.hpp"
#include "beamlqr/control/riccati_scaling.hpp"
#include "beamlqr/core/name_table.hpp"
#include "closed_loop_lyapunov.hpp"
#include "hamiltonian_balancing.hpp"
#include "input_checks.hpp"
#include "lapack_inverse.hpp"
#include "real_schur.hpp"
#include "text.hpp"

namespace beamlqr::control {
namespace {

using detail::ClosedLoopLyapunov;
using detail::size_text;
using Matrix = Eigen::MatrixXd;
constexpr double kEpsilon = std::numeric_limits<double>::epsilon();
// The largest relative residual a stalled refinement may call its round-off floor (refine()).
const double kStallFloor = std::sqrt(kEpsilon);

void require_size(const char* name, const Eigen::Ref<const Matrix>& M, Eigen::Index rows,
                  Eigen::Index cols) {
  require(M.rows() == rows && M.cols() == cols, std::string("solve_care: ") + name + " must be " +
                                                    std::to_string(rows) + " x " +
                                                    std::to_string(cols) + ", got " + size_text(M));
}

void require_symmetric(const char* name, const Eigen::Ref<const Matrix>& M) {
  detail::require_symmetric("solve_care", name, M);
}

// The equation in the form the methods use: A^T P + P A - P Bt^T Bt P + Q = 0 with
// Bt = L^-1 B^T (R = L L^T), the cross term folded into A and Q.
struct RiccatiData {
  Matrix A, Q, Bt, Nt;  // Nt = L^-1 N^T (empty without cross term)
  Eigen::LLT<Matrix> cholesky;
};

// Throws std::invalid_argument naming the first problem of the caller's data.
void check_inputs(const Eigen::Ref<const Matrix>& A, const Eigen::Ref<const Matrix>& B,
                  const Eigen::Ref<const Matrix>& Q, const Eigen::Ref<const Matrix>& R,
                  const Matrix* N) {
  const Eigen::Index n = A.rows(), m = B.cols();
  require(n > 0 && A.cols() == n,
          "solve_care: A must be square and non-empty, got " + size_text(A));
  require(B.rows() == n && m > 0, "solve_care: B must have " + std::to_string(n) +
                                      " rows and at least one column, got " + size_text(B));
  require_size("Q", Q, n, n);
  require_size("R", R, m, m);
  if (N != nullptr) require_size("N", *N, n, m);
  require(A.allFinite(), "solve_care: A has non-finite entries");
  require(B.allFinite(), "solve_care: B has non-finite entries");
  require(Q.allFinite(), "solve_care: Q has non-finite entries");
  require(R.allFinite(), "solve_care: R has non-finite entries");
  require(N == nullptr || N->allFinite(), "solve_care: N has non-finite entries");
  require_symmetric("Q", Q);
  require_symmetric("R", R);
}

// The equation of checked data, ready for the methods.
RiccatiData prepare(const Eigen::Ref<const Matrix>& A, const Eigen::Ref<const Matrix>& B,
                    const Eigen::Ref<const Matrix>& Q, const Eigen::Ref<const Matrix>& R,
                    const Matrix* N) {
  RiccatiData data;
  const Matrix R_symmetric = (R + R.transpose()) / 2.0;
  data.cholesky.compute(R_symmetric);
  // A numerically singular R would make G unbounded.
  require(detail::positive_definite(data.cholesky, R_symmetric),
          "solve_care: R is not positive definite");
  data.A = A;
  data.Q = (Q + Q.transpose()) / 2.0;
  data.Bt = data.cholesky.matrixL().solve(B.transpose());
  if (N != nullptr) {
    data.Nt = data.cholesky.matrixL().solve(N->transpose());
    data.A.noalias() -= data.Bt.transpose() * data.Nt;
    data.Q.noalias() -= data.Nt.transpose() * data.Nt;
    data.Q = (data.Q + data.Q.transpose().eval()) / 2.0;
  }
  return data;
}

double norm_or_one(double value) { return value > 0.0 ? value : 1.0; }

// Residual of A^T P + P A - P G P + Q with G = Bt^T Bt, computed in the balanced
// coordinates, and its relative size there and in the caller's coordinates. Every term
// M maps to D^-1 M D^-1 between the two (D diagonal, powers of two), so both norms come from
// one evaluation, and the caller's residual is the one a direct evaluation would give.
struct Residual {
  Matrix matrix;
  double relative = 0.0;           // in the caller's coordinates (CareResult)
  double relative_balanced = 0.0;  // in the balanced coordinates
  double scale = 0.0;              // ||Q|| + 2||A^T P|| + ||P G P||, balanced
  [[nodiscard]] double merit() const { return std::max(relative, relative_balanced); }
};

Residual riccati_residual(const Matrix& A, const Matrix& Bt, const Matrix& Q, const Matrix& P,
                          const Eigen::VectorXd& d_inverse) {
  const Matrix AtP = A.transpose() * P;
  const Matrix BtP = Bt * P;
  const Matrix PGP = BtP.transpose() * BtP;
  Residual residual;
  residual.matrix = AtP + AtP.transpose() - PGP + Q;
  // Frobenius norms by Blue's algorithm (Eigen's blueNorm, scaled sums as LAPACK's dlassq):
  // no square underflows or overflows, so a residual is zero only if every entry is.
  residual.scale = Q.blueNorm() + 2.0 * AtP.blueNorm() + PGP.blueNorm();
  residual.relative_balanced = residual.matrix.blueNorm() / norm_or_one(residual.scale);
  const auto original_norm = [&d_inverse](const Matrix& M) {
    return (d_inverse.asDiagonal() * M * d_inverse.asDiagonal()).blueNorm();
  };
  const double original_scale = original_norm(Q) + 2.0 * original_norm(AtP) + original_norm(PGP);
  residual.relative = original_norm(residual.matrix) / norm_or_one(original_scale);
  return residual;
}

// The rounding error of the residual's evaluation, (n + 4) eps (||Q|| + 2||A^T P|| +
// ||P G P||): each entry is a sum of n products per term (Higham 2002, sec. 3.5).
double residual_rounding(const Residual& residual, Eigen::Index n) {
  return static_cast<double>(n + 4) * kEpsilon * residual.scale;
}

[[noreturn]] void throw_no_stabilizing_solution(const std::string& detail_text) {
  throw NumericalError(
      "solve_care: no stabilizing solution: " + detail_text +
      " (the Hamiltonian has eigenvalues on or numerically at the imaginary axis: a mode "
      "there is not stabilizable by B or not detectable through Q)");
}

// The closed loop's poles and the proof that they lie in the open left half-plane.
struct StabilityProof {
  Eigen::VectorXcd poles;
  double pole_error_bound = std::numeric_limits<double>::quiet_NaN();
  double margin = std::numeric_limits<double>::quiet_NaN();  // > 0: proved
  /// ||Omega^-1|| estimated on the closed loop's Schur form, when the proof took that path.
  double sep_inverse = std::numeric_limits<double>::quiet_NaN();
  std::string failure;  // why the margin is not positive
  [[nodiscard]] bool proved() const { return margin > 0.0; }
};

// The power-iteration estimate of ||Omega^-1|| is a lower bound, in practice within a factor
// of 3 (Higham 2002, sec. 15.3); the stability proof takes it 3-fold.
constexpr double kSepEstimateSafety = 3.0;

// Proves that `closed_loop` (the computed A - G P, balanced, entries within `scale` =
// ||A|| + ||G|| ||P|| in norm) is stable with a margin. First by the Bauer-Fike bound through
// the Schur method's eigenvector basis when there is one. Otherwise through the closed loop's
// real Schur form T (dgees, backward stable): T is exact for the exact A - G P plus E, with
// ||E||_F ~ rounding = sqrt(n) eps scale (forming the closed loop and dgees' backward error,
// in the probabilistic model of rounding, Higham 2002, sec. 3.7). The eigenvalues of T must
// lie left of -rounding, and the distance to instability of T, at least 1 / (2 ||Omega_T^-1||)
// (an eigenvalue i w of T + F with left eigenvector y makes Omega_T(y y^*) = -(F^* y y^* +
// y y^* F), so ||F|| >= sep / 2), must exceed the rounding: then A - G P is stable.
// @throws NumericalError if a computed pole has Re >= 0 (the only test that shows P is not
//         stabilizing; a margin that cannot be proved is `failure`).
StabilityProof prove_stability(const Matrix& closed_loop, const ClosedLoopLyapunov* eigenbasis,
                               double scale) {
  StabilityProof proof;
  if (eigenbasis != nullptr) {
    std::optional<detail::BoundedPoles> bounded = eigenbasis->bounded_poles(closed_loop);
    if (bounded && bounded->values.real().maxCoeff() + bounded->error_bound < 0.0) {
      proof.margin = -(bounded->values.real().maxCoeff() + bounded->error_bound);
      proof.poles = std::move(bounded->values);
      proof.pole_error_bound = bounded->error_bound;
      return proof;
    }
  }
  const Matrix T = detail::real_schur(closed_loop, detail::SchurVectors::Skip).schur_form;
  proof.poles = quasi_triangular_eigenvalues<double>(T);
  const double max_real_part = proof.poles.real().maxCoeff();
  const double rounding = std::sqrt(static_cast<double>(closed_loop.rows())) * kEpsilon * scale;
  if (!(max_real_part < 0.0)) {
    // The Hamiltonian's eigenvalues split n : n, so a closed loop that is not stable shows
    // the precision limit when its pole lies within the rounding error of the axis.
    if (max_real_part <= rounding) {
      throw NumericalError(
          "solve_care: no stabilizing solution found to working precision: the closed loop "
          "A - B F has a pole with real part " +
          detail::to_text(max_real_part) + ", within its rounding error " +
          detail::to_text(rounding) + " of the imaginary axis (poles from |lambda| = " +
          detail::to_text(proof.poles.cwiseAbs().minCoeff()) + " to " +
          detail::to_text(proof.poles.cwiseAbs().maxCoeff()) +
          "): the problem's scales are too far apart for double precision to tell, or a mode "
          "near the axis is not stabilizable by B or not detectable through Q");
    }
    throw_no_stabilizing_solution("the closed loop A - B F has a pole with real part " +
                                  detail::to_text(max_real_part));
  }
  if (!(max_real_part < -rounding)) {
    proof.margin = -max_real_part - rounding;
    proof.failure = "the closed loop A - B F has a pole with real part " +
                    detail::to_text(max_real_part) + ", not left of its rounding error " +
                    detail::to_text(rounding);
    return proof;
  }
  try {
    proof.sep_inverse = lyapunov_inverse_norm_estimate<double>(T);
  } catch (const NumericalError&) {
    proof.sep_inverse = std::numeric_limits<double>::infinity();
  }
  const double distance = 1.0 / (2.0 * kSepEstimateSafety * proof.sep_inverse);
  proof.margin = distance - rounding;
  if (!proof.proved()) {
    proof.failure =
        "the closed loop A - B F is not provably stable: its distance to "
        "instability, >= " +
        detail::to_text(distance) + " (from ||Omega^-1|| ~ " + detail::to_text(proof.sep_inverse) +
        "), does not exceed its rounding error " + detail::to_text(rounding);
  }
  return proof;
}

struct MethodSolution {
  Matrix P;
  int iterations = 0;
  ComputationInfo info = ComputationInfo::Success;
  std::optional<ClosedLoopLyapunov> closed_loop;  // the Schur method's, for refinement
  bool reordered_schur_form = false;
};

// P = X2 X1^-1 from a basis [X1; X2] of the Hamiltonian's stable subspace with H X = X T,
// and the refinement operator through A - G P0 = X1 T X1^-1 (first block row of H X = X T).
// Empty when rcond(X1) <= min_rcond, which *rcond reports. X1^-1 is formed explicitly: the
// refinement applies it to every step, and its rounding (~ eps / rcond, relative) only
// reaches P through the small correction.
std::optional<MethodSolution> graph_solution(const Matrix& X, Matrix T, double min_rcond,
                                             double* rcond) {
  const Eigen::Index n = X.cols();
  Matrix X1 = X.topRows(n);
  std::optional<Matrix> X1_inverse = detail::inverse_if_conditioned(X1, min_rcond, rcond);
  if (!X1_inverse) return std::nullopt;
  MethodSolution solution;
  solution.P = X.bottomRows(n) * *X1_inverse;
  solution.closed_loop =
      ClosedLoopLyapunov::similar(std::move(T), std::move(X1), std::move(*X1_inverse));
  return solution;
}

// Laub's (1979) method on the real Schur form H = U T U^T, computed unordered. The basis of
// the stable subspace is first taken from the eigenvectors of the stable eigenvalues
// (dtrevc3 on T: Potter's 1966 basis, through the Schur form), which is cheaper than
// reordering T. When that basis is ill conditioned (close or defective stable eigenvalues:
// rcond(X1) <= sqrt(eps), so that P0's error ~ eps / rcond could exceed what one refinement
// step removes), T is reordered (dtrsen) and the Schur vectors [U11; U21] are the basis.
MethodSolution solve_by_schur(const Matrix& A, const Matrix& G, const Matrix& Q) {
  const Eigen::Index n = A.rows();
  Matrix H(2 * n, 2 * n);
  H << A, -G, -Q, -A.transpose();
  detail::RealSchurForm schur = detail::real_schur(H);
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
          "solve_care: no stabilizing solution found: " + count +
          " (Hamiltonian eigenvalues from |lambda| = " + detail::to_text(smallest) + " to " +
          detail::to_text(schur.eigenvalues.cwiseAbs().maxCoeff()) +
          ", ||H||_1 = " + detail::to_text(h_norm) +
          ", below sqrt(eps) ||H||_1 not resolved): either a mode at or near the imaginary axis "
          "is not stabilizable by B or not detectable through Q, or Q and B R^-1 B^T are too far "
          "apart in scale for double precision to tell");
    }
    throw_no_stabilizing_solution(count);
  }
  double rcond = 0.0;
  {
    detail::StableEigenvectors eigen = detail::stable_eigenvectors(schur);
    if (auto solution = graph_solution(eigen.vectors, std::move(eigen.block_form),
                                       std::sqrt(kEpsilon), &rcond)) {
      return std::move(*solution);
    }
  }
  detail::reorder_stable_first(schur);
  // The stable subspace is a graph [I; P] exactly when U11 is invertible; rcond below eps
  // means it is not, to working precision.
  std::optional<MethodSolution> solution = graph_solution(
      schur.schur_vectors.leftCols(n), schur.schur_form.topLeftCorner(n, n), kEpsilon, &rcond);
  if (!solution) {
    throw_no_stabilizing_solution("the stable invariant subspace is not a graph (rcond(U11) = " +
                                  detail::to_text(rcond) + ")");
  }
  solution->reordered_schur_form = true;
  return std::move(*solution);
}

// The result of an iterative method (sign function, doubling): its P, step count and status.
template <class IterativeSolution>
MethodSolution iterative_solution(const IterativeSolution& iteration) {
  MethodSolution solution;
  solution.P = iteration.P;
  solution.iterations = iteration.iterations;
  solution.info = iteration.info;
  return solution;
}

MethodSolution solve_by_sign_function(const Matrix& A, const Matrix& G, const Matrix& Q,
                                      int max_iterations) {
  const SignFunctionCareSolution<double> sign =
      care_sign_function<double>(A, G, Q, max_iterations, detail::LapackInverse{});
  if (sign.info == ComputationInfo::NumericalIssue) {
    throw_no_stabilizing_solution("the sign-function iterate became singular after " +
                                  std::to_string(sign.iterations) + " steps");
  }
  return iterative_solution(sign);
}

MethodSolution solve_by_doubling(const Matrix& A, const Matrix& G, const Matrix& Q,
                                 int max_iterations, double* symmetry_defect) {
  const DoublingCareSolution<double> doubling =
      care_doubling<double>(A, G, Q, 0.0, max_iterations, detail::LapackDoublingKernels{});
  if (doubling.info == ComputationInfo::NumericalIssue) {
    throw_no_stabilizing_solution("the doubling iteration (Cayley parameter " +
                                  detail::to_text(doubling.gamma) +
                                  ") met a singular or non-finite iterate after " +
                                  std::to_string(doubling.iterations) + " steps");
  }
  *symmetry_defect = doubling.symmetry_defect;
  return iterative_solution(doubling);
}

double symmetry_defect(const Matrix& P) {
  return (P - P.transpose()).blueNorm() / norm_or_one(P.blueNorm());
}

// The equation in balanced coordinates x = D x~: A~ = D^-1 A D, Bt~ = Bt D^-1, Q~ = D Q D,
// P = D^-1 P~ D^-1 (D diagonal, powers of two: exact).
struct BalancedEquation {
  Eigen::VectorXd d;
  Matrix A, Bt, Q, G;
};

BalancedEquation balanced_equation(const RiccatiData& data, bool balance) {
  BalancedEquation eq;
  eq.d = balance ? detail::balance_hamiltonian(data.A, data.Bt, data.Q)
                 : Eigen::VectorXd::Ones(data.A.rows());
  eq.A = eq.d.cwiseInverse().asDiagonal() * data.A * eq.d.asDiagonal();
  eq.Bt = data.Bt * eq.d.cwiseInverse().asDiagonal();
  eq.Q = eq.d.asDiagonal() * data.Q * eq.d.asDiagonal();
  eq.G = eq.Bt.transpose() * eq.Bt;
  return eq;
}

// P0 by the configured method, with its symmetry defect and method diagnostics in `result`.
MethodSolution solve_by_method(const BalancedEquation& eq, const CareOptions& options,
                               CareResult& result) {
  MethodSolution solution;
  switch (options.method) {
    case CareMethod::Schur:
      solution = solve_by_schur(eq.A, eq.G, eq.Q);
      result.symmetry_defect = symmetry_defect(solution.P);
      break;
    case CareMethod::SignFunction:
      solution = solve_by_sign_function(eq.A, eq.G, eq.Q, options.max_iterations);
      result.symmetry_defect = symmetry_defect(solution.P);
      break;
    case CareMethod::Doubling:
      solution =
          solve_by_doubling(eq.A, eq.G, eq.Q, options.max_iterations, &result.symmetry_defect);
      break;
  }
  result.iterations = solution.iterations;
  result.reordered_schur_form = solution.reordered_schur_form;
  return solution;
}

// How the refinement ended: at the round-off floor (the target reached, or a step that
// gained less than 4-fold or nothing), or short of it (the step limit, or a correction that
// could not be formed).
struct Refinement {
  Residual residual;
  bool at_floor = false;
  std::string shortfall;  // why not at the floor
};

// Newton-Kleinman: (A - G P)^T X + X (A - G P) = -Res(P), P <- P + X (Kleinman 1968),
// with the operator frozen at the method's P0 (simplified Newton): the steps share one
// factorization - the Schur method's comes with the Hamiltonian's Schur form - and
// converge linearly at the rate ~ ||Omega^-1|| ||G|| ||P - P0||, far below the 1/4 of the
// floor test because P0 is already accurate. Refines P in place.
Refinement refine(const BalancedEquation& eq, MethodSolution& solution, const CareOptions& options,
                  bool converged, Matrix& P, int& steps) {
  const Eigen::VectorXd d_inverse = eq.d.cwiseInverse();
  Refinement refinement;
  Residual& residual = refinement.residual;
  residual = riccati_residual(eq.A, eq.Bt, eq.Q, P, d_inverse);
  std::optional<ClosedLoopLyapunov>& refinement_operator = solution.closed_loop;
  // The Newton correction X of a P, empty when the operator cannot be formed or solved.
  const auto newton_correction = [&](const Residual& at) -> std::optional<Matrix> {
    try {
      if (!refinement_operator) {
        const Matrix closed_loop = eq.A - eq.Bt.transpose() * (eq.Bt * P);
        if (!closed_loop.allFinite()) return std::nullopt;
        detail::RealSchurForm schur = detail::real_schur(closed_loop);
        refinement_operator = ClosedLoopLyapunov::orthogonal(std::move(schur.schur_form),
                                                             std::move(schur.schur_vectors));
      }
      return refinement_operator->solve(at.matrix);
    } catch (const NumericalError&) {
      return std::nullopt;  // P is not stabilizing enough to refine; the proof decides.
    }
  };
  if (!converged) return refinement;
  for (int step = 0;; ++step) {
    if (!(residual.merit() > options.refinement_target)) {
      refinement.at_floor = true;
      break;
    }
    if (step == options.max_refinement_steps) {
      refinement.shortfall = "the relative residual " + detail::to_text(residual.merit()) +
                             " is above the refinement target " +
                             detail::to_text(options.refinement_target) + " after " +
                             std::to_string(step) + " Newton steps (max_refinement_steps)";
      break;
    }
    const std::optional<Matrix> correction = newton_correction(residual);
    if (!correction) {
      refinement.shortfall = "the Newton correction cannot be formed (relative residual " +
                             detail::to_text(residual.merit()) + ")";
      break;
    }
    const Matrix candidate = P + *correction;
    Residual candidate_residual = riccati_residual(eq.A, eq.Bt, eq.Q, candidate, d_inverse);
    if (!(candidate_residual.merit() < residual.merit())) {
      // A step that reduces nothing has met the floor - if the residual is small enough to
      // be one: a Newton step from a residual r leaves O(kappa r^2) plus rounding, so a
      // stall above sqrt(eps) is no round-off floor but a correction that does not converge.
      refinement.at_floor = residual.merit() <= kStallFloor;
      if (!refinement.at_floor)
        refinement.shortfall = "a Newton step does not reduce the relative residual " +
                               detail::to_text(residual.merit());
      break;
    }
    // A step that gains less than a factor of 4 has reached the round-off floor, and
    // further steps only cost time.
    const bool at_floor = candidate_residual.merit() > 0.25 * residual.merit();
    P = candidate;
    residual = std::move(candidate_residual);
    ++steps;
    if (at_floor) {
      refinement.at_floor = true;
      break;
    }
  }
  return refinement;
}

// The closed loop A - B F = D (A~ - G~ P~) D^-1 of the P returned, proved stable with a
// margin (stability_proof) whatever estimate_condition says; an unconverged iterate only
// gets its poles.
StabilityProof closed_loop_proof(const BalancedEquation& eq, const MethodSolution& solution,
                                 bool converged, const Matrix& P, const Matrix& closed_loop) {
  if (converged) {
    return prove_stability(closed_loop, solution.closed_loop ? &*solution.closed_loop : nullptr,
                           eq.A.blueNorm() + eq.G.blueNorm() * P.blueNorm());
  }
  StabilityProof proof;
  proof.poles = quasi_triangular_eigenvalues<double>(
      detail::real_schur(closed_loop, detail::SchurVectors::Skip).schur_form);
  return proof;
}

// condition_estimate and forward_error_estimate through ||Omega^-1|| at the returned P: the
// proof's own when it took the closed loop's Schur form; otherwise through the refinement
// operator at the method's P0, when its basis keeps the iterates' rounding (~ eps kappa^2,
// relative) below 1e-3, far inside the estimate's own 15% (its sep differs from that at the
// refined P by at most 2 ||G (P - P0)||); otherwise from the closed loop's Schur form. An
// operator that is singular to working precision gives an infinite estimate and a status,
// not a failure.
void estimate_errors(const BalancedEquation& eq, const MethodSolution& solution,
                     const StabilityProof& proof, const Matrix& P, const Matrix& closed_loop,
                     const Residual& residual, CareResult& result) {
  result.estimate_status = CareEstimateStatus::Estimated;
  double sep_inverse = proof.sep_inverse;
  if (std::isnan(sep_inverse)) {
    const double kappa = solution.closed_loop ? solution.closed_loop->basis_condition() : 0.0;
    try {
      if (solution.closed_loop && kEpsilon * kappa * kappa <= 1e-3) {
        sep_inverse = solution.closed_loop->inverse_norm_estimate();
      } else {
        sep_inverse = lyapunov_inverse_norm_estimate<double>(
            detail::real_schur(closed_loop, detail::SchurVectors::Skip).schur_form);
      }
    } catch (const NumericalError&) {
      sep_inverse = std::numeric_limits<double>::infinity();
      result.estimate_status = CareEstimateStatus::SingularOperator;
    }
  }
  const double p_norm = norm_or_one(P.blueNorm());
  result.condition_estimate =
      sep_inverse *
      (eq.Q.blueNorm() + 2.0 * eq.A.blueNorm() * p_norm + eq.G.blueNorm() * p_norm * p_norm) /
      p_norm;
  result.forward_error_estimate =
      sep_inverse * (residual.matrix.blueNorm() + residual_rounding(residual, P.rows())) / p_norm;
}

// P and the gain F = R^-1 (B^T P + N^T) = L^-T (Bt P + Nt) in the caller's coordinates.
void to_caller_coordinates(const RiccatiData& data, const BalancedEquation& eq, const Matrix& P,
                           const Matrix* N, CareResult& result) {
  const Eigen::VectorXd d_inverse = eq.d.cwiseInverse();
  result.P = d_inverse.asDiagonal() * P * d_inverse.asDiagonal();
  Matrix BtP = data.Bt * result.P;
  if (N != nullptr) BtP += data.Nt;
  result.gain = data.cholesky.matrixU().solve(BtP);
}

// The solver as named steps: balance, solve by the method, refine, prove the closed loop
// stable, estimate the errors, return to the caller's coordinates.
CareResult solve_as_configured(const RiccatiData& data, const Matrix* N,
                               const CareOptions& options) {
  const BalancedEquation eq = balanced_equation(data, options.balance);
  CareResult result;
  result.method = options.method;
  MethodSolution solution = solve_by_method(eq, options, result);
  Matrix P = (solution.P + solution.P.transpose()) / 2.0;
  if (!P.allFinite()) throw_no_stabilizing_solution("the computed solution is not finite");

  // An unconverged iterate is returned as it is, with its status: refining it would hide
  // the iteration limit, and it need not be stabilizing.
  const bool converged = solution.info == ComputationInfo::Success;
  const Refinement refinement =
      refine(eq, solution, options, converged, P, result.refinement_steps);
  const Residual& residual = refinement.residual;

  const Matrix closed_loop = eq.A - eq.Bt.transpose() * (eq.Bt * P);
  if (!closed_loop.allFinite()) throw_no_stabilizing_solution("the closed loop is not finite");
  StabilityProof proof = closed_loop_proof(eq, solution, converged, P, closed_loop);
  if (options.estimate_condition && converged && std::isfinite(proof.margin))
    estimate_errors(eq, solution, proof, P, closed_loop, residual, result);
  result.info = solution.info;
  // Success is proven: a converged P refined to the round-off floor, its closed loop proved
  // stable with a margin, and its forward-error estimate (when requested) within bounds.
  if (converged) {
    if (!proof.proved()) {
      result.info = ComputationInfo::NumericalIssue;
      result.info_detail = proof.failure;
    } else if (!refinement.at_floor) {
      result.info = ComputationInfo::NumericalIssue;
      result.info_detail = "P is not refined to round-off: " + refinement.shortfall;
    } else if (result.estimate_status != CareEstimateStatus::NotRequested &&
               !(result.forward_error_estimate <= options.max_forward_error)) {
      result.info = ComputationInfo::NumericalIssue;
      result.info_detail =
          "the forward-error estimate " + detail::to_text(result.forward_error_estimate) +
          " exceeds options.max_forward_error = " + detail::to_text(options.max_forward_error) +
          " (condition ~ " + detail::to_text(result.condition_estimate) + ")";
    }
  }
  result.closed_loop_poles = std::move(proof.poles);
  result.pole_error_bound = proof.pole_error_bound;
  result.stability_margin = proof.margin;

  to_caller_coordinates(data, eq, P, N, result);
  result.relative_residual = residual.relative;
  return result;
}

// The requested method and balancing; when they find no stabilizing solution, the default
// (balanced Schur) decides, so that every option is as robust as the default.
CareResult solve_with_fallback(const RiccatiData& data, const Matrix* N,
                               const CareOptions& options) {
  const bool is_default = options.method == CareMethod::Schur && options.balance;
  CareOptions fallback = options;
  fallback.method = CareMethod::Schur;
  fallback.balance = true;
  std::optional<CareResult> unproved;
  try {
    CareResult result = solve_as_configured(data, N, options);
    if (is_default || result.info != ComputationInfo::NumericalIssue) return result;
    unproved = std::move(result);
  } catch (const NumericalError& error) {
    if (is_default) throw;
    CareResult result = solve_as_configured(data, N, fallback);
    result.fallback_reason = error.what();
    return result;
  }
  // The requested configuration's P is not proved stabilizing: the default's, if it is.
  try {
    CareResult result = solve_as_configured(data, N, fallback);
    if (result.info == ComputationInfo::Success) {
      result.fallback_reason = unproved->info_detail;
      return result;
    }
  } catch (const NumericalError&) {
  }
  return std::move(*unproved);
}

// The solution of the scaled equation (riccati_scaling.hpp) in the caller's units: P, the
// gain, the poles and the margins scale; the relative diagnostics are invariant.
void unscale(const RiccatiScaling& scaling, CareResult& result) {
  result.P = scaled_by_power_of_two(result.P, scaling.solution);
  result.gain = scaled_by_power_of_two(result.gain, scaling.gain());
  result.closed_loop_poles *= std::ldexp(1.0, scaling.time);
  result.stability_margin = std::ldexp(result.stability_margin, scaling.time);
  result.pole_error_bound = std::ldexp(result.pole_error_bound, scaling.time);
}

// Validates, scales the equation by powers of two to near unit scale (exact), solves it, and
// returns the solution in the caller's units.
CareResult solve(const Eigen::Ref<const Matrix>& A, const Eigen::Ref<const Matrix>& B,
                 const Eigen::Ref<const Matrix>& Q, const Eigen::Ref<const Matrix>& R,
                 const Matrix* N, const CareOptions& options) {
  require(std::find(kCareMethods.begin(), kCareMethods.end(), options.method) != kCareMethods.end(),
          "solve_care: options.method = " + std::to_string(static_cast<int>(options.method)) +
              " is not a CareMethod");
  detail::require_iteration_options("solve_care", options.max_iterations,
                                    options.max_refinement_steps, options.refinement_target);
  require(options.max_forward_error > 0.0,
          "solve_care: options.max_forward_error must be positive, got " +
              detail::to_text(options.max_forward_error));
  check_inputs(A, B, Q, R, N);
  const RiccatiScaling scaling = choose_riccati_scaling(A, B, Q, R);
  const Matrix scaled_N =
      N != nullptr ? scaled_by_power_of_two(*N, -scaling.cross_weight()) : Matrix();
  const RiccatiData data =
      prepare(scaled_by_power_of_two(A, -scaling.time), scaled_by_power_of_two(B, -scaling.input),
              scaled_by_power_of_two(Q, -scaling.state_weight()),
              scaled_by_power_of_two(R, -scaling.weight()), N != nullptr ? &scaled_N : nullptr);
  // The messages of the tests quote rates and norms of the scaled equation.
  const std::string units = scaling.time == 0 && scaling.solution == 0
                                ? std::string()
                                : " [in the scaled equation: rates 2^" +
                                      std::to_string(-scaling.time) + " and P 2^" +
                                      std::to_string(-scaling.solution) + " times the caller's]";
  CareResult result;
  try {
    result = solve_with_fallback(data, N != nullptr ? &scaled_N : nullptr, options);
  } catch (const NumericalError& error) {
    throw NumericalError(error.what() + units);
  }
  if (!result.info_detail.empty()) result.info_detail += units;
  if (!result.fallback_reason.empty()) result.fallback_reason += units;
  // A P or gain that underflows, even to zero, once unscaled has lost its precision.
  const auto underflows = [](const Matrix& M, int exponent) {
    const double largest = M.size() == 0 ? 0.0 : M.cwiseAbs().maxCoeff();
    return largest > 0.0 && std::ldexp(largest, exponent) < std::numeric_limits<double>::min();
  };
  if (underflows(result.P, scaling.solution) || underflows(result.gain, scaling.gain()))
    throw NumericalError(
        "solve_care: the stabilizing solution underflows the double range in the caller's "
        "units (the largest entry of P or of the gain is below " +
        detail::to_text(std::numeric_limits<double>::min()) +
        "): the precision limit of double; rescale the states, Q or R");
  unscale(scaling, result);
  return result;
}

}  // namespace

const char* to_string(CareMethod method) noexcept {
  switch (method) {
    case CareMethod::Schur:
      return "schur";
    case CareMethod::SignFunction:
      return "sign-function";
    case CareMethod::Doubling:
      return "doubling";
  }
  return "unknown";
}

CareMethod parse_care_method(const std::string& text) {
  return parse_name(text, kCareMethods, "CARE method");
}

const char* to_string(CareEstimateStatus status) noexcept {
  switch (status) {
    case CareEstimateStatus::NotRequested:
      return "not-requested";
    case CareEstimateStatus::Estimated:
      return "estimated";
    case CareEstimateStatus::SingularOperator:
      return "singular-operator";
  }
  return "unknown";
}

std::string CareResult::report() const {
  std::ostringstream line;
  line.precision(3);
  line << "CARE " << to_string(method) << ": " << to_string(info) << ", relative residual "
       << relative_residual << ", " << iterations << " iterations, " << refinement_steps
       << " Newton steps, condition ~ " << condition_estimate << ", forward error ~ "
       << forward_error_estimate;
  return line.str();
}

namespace {

// Finite in the scaled equation, P and the gain can still overflow once the scaling is
// undone (their underflow is tested in solve()): that is a failure, never a result (a
// NumericalError, as a missing stabilizing solution is).
CareResult representable(CareResult result) {
  if (!result.P.allFinite() || !result.gain.allFinite() || !result.closed_loop_poles.allFinite())
    throw NumericalError(
        "solve_care: the stabilizing solution overflows the double range in the caller's "
        "units (P, the gain or a pole is not finite): rescale the states, Q or R");
  // Proven in the scaled equation, a margin or a pole's real part can still underflow to 0
  // once the time scale is undone (rates below the smallest double): not representable.
  if (result.info == ComputationInfo::Success &&
      (!(result.stability_margin > 0.0) || !(result.closed_loop_poles.real().maxCoeff() < 0.0)))
    throw NumericalError(
        "solve_care: the closed loop's rates underflow the double range in the caller's units "
        "(its stability margin or a pole's real part is below " +
        detail::to_text(std::numeric_limits<double>::denorm_min()) +
        "): the precision limit of double; rescale time");
  return result;
}

}  // namespace

CareResult solve_care(const Eigen::Ref<const Eigen::MatrixXd>& A,
                      const Eigen::Ref<const Eigen::MatrixXd>& B,
                      const Eigen::Ref<const Eigen::MatrixXd>& Q,
                      const Eigen::Ref<const Eigen::MatrixXd>& R, const CareOptions& options) {
  return representable(solve(A, B, Q, R, nullptr, options));
}

CareResult solve_care(const Eigen::Ref<const Eigen::MatrixXd>& A,
                      const Eigen::Ref<const Eigen::MatrixXd>& B,
                      const Eigen::Ref<const Eigen::MatrixXd>& Q,
                      const Eigen::Ref<const Eigen::MatrixXd>& R,
                      const Eigen::Ref<const Eigen::MatrixXd>& N, const CareOptions& options) {
  const Matrix cross_term = N;
  return representable(solve(A, B, Q, R, &cross_term, options));
}

double care_relative_residual(const Eigen::Ref<const Eigen::MatrixXd>& A,
                              const Eigen::Ref<const Eigen::MatrixXd>& B,
                              const Eigen::Ref<const Eigen::MatrixXd>& Q,
                              const Eigen::Ref<const Eigen::MatrixXd>& R,
                              const Eigen::Ref<const Eigen::MatrixXd>& P) {
  check_inputs(A, B, Q, R, nullptr);
  require(P.rows() == A.rows() && P.cols() == A.rows(),
          "care_relative_residual: P must be " + size_text(A) + ", got " + size_text(P));
  // The relative residual is invariant under the exact scaling, which keeps it representable.
  const RiccatiScaling scaling = choose_riccati_scaling(A, B, Q, R);
  const RiccatiData data =
      prepare(scaled_by_power_of_two(A, -scaling.time), scaled_by_power_of_two(B, -scaling.input),
              scaled_by_power_of_two(Q, -scaling.state_weight()),
              scaled_by_power_of_two(R, -scaling.weight()), nullptr);
  return riccati_residual(data.A, data.Bt, data.Q, scaled_by_power_of_two(P, -scaling.solution),
                          Eigen::VectorXd::Ones(A.rows()))
      .relative;
}

}  // namespace beamlqr::control
