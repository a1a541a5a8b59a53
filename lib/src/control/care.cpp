#include "beamlqr/control/care.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>
#include <sstream>
#include <string>

#include "beamlqr/control/detail/care_equation.hpp"
#include "beamlqr/control/detail/initial_solution.hpp"
#include "beamlqr/control/detail/input_checks.hpp"
#include "beamlqr/control/detail/riccati_driver.hpp"
#include "beamlqr/control/detail/text.hpp"
#include "beamlqr/control/lyapunov.hpp"
#include "beamlqr/control/riccati_scaling.hpp"
#include "beamlqr/core/name_table.hpp"
#include "closed_loop_lyapunov.hpp"
#include "real_schur.hpp"

namespace beamlqr::control {
namespace {

using detail::BalancedEquation;
using detail::ClosedLoopLyapunov;
using detail::RiccatiData;
using detail::StabilityProof;
using Matrix = Eigen::MatrixXd;
constexpr double kEpsilon = std::numeric_limits<double>::epsilon();
const char* const kFunction = "solve_care";

double norm_or_one(double value) { return value > 0.0 ? value : 1.0; }

[[noreturn]] void throw_no_stabilizing_solution(const std::string& detail_text) {
  detail::throw_no_stabilizing_solution(kFunction, detail_text);
}

// Residual of A^T P + P A - P G P + Q with G = Bt^T Bt, computed in the balanced
// coordinates, and its relative size there and in the caller's coordinates. Every term
// M maps to D^-1 M D^-1 between the two (D diagonal, powers of two), so both norms come from
// one evaluation, and the caller's residual is the one a direct evaluation would give.
struct Residual {
  Matrix matrix;
  detail::ResidualNorms norms;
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
  residual.norms.scale = Q.blueNorm() + 2.0 * AtP.blueNorm() + PGP.blueNorm();
  residual.norms.norm = residual.matrix.blueNorm();
  residual.norms.relative_balanced = residual.norms.norm / norm_or_one(residual.norms.scale);
  const auto original_norm = [&d_inverse](const Matrix& M) {
    return (d_inverse.asDiagonal() * M * d_inverse.asDiagonal()).blueNorm();
  };
  const double original_scale = original_norm(Q) + 2.0 * original_norm(AtP) + original_norm(PGP);
  residual.norms.relative = original_norm(residual.matrix) / norm_or_one(original_scale);
  return residual;
}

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
  double sep_inverse = std::numeric_limits<double>::infinity();
  try {
    sep_inverse = lyapunov_inverse_norm_estimate<double>(T);
  } catch (const NumericalError&) {
  }
  detail::sep_margin(sep_inverse, rounding, proof);
  return proof;
}

// The dense backend of the Riccati driver (riccati_driver.hpp): Eigen/LAPACK matrices, the
// Newton steps' Lyapunov equations by Bartels-Stewart on a factored closed loop.
class DenseBackend {
 public:
  using Matrix = Eigen::MatrixXd;
  using Residual = control::Residual;

  DenseBackend(const BalancedEquation& eq, std::shared_ptr<const ClosedLoopLyapunov> eigenbasis)
      : eq_(eq),
        d_inverse_(eq.d.cwiseInverse()),
        eigenbasis_(std::move(eigenbasis)),
        refinement_operator_(eigenbasis_) {}

  [[nodiscard]] Residual residual(const Matrix& P) const {
    return riccati_residual(eq_.A, eq_.Bt, eq_.Q, P, d_inverse_);
  }

  // Simplified Newton: the operator is frozen at the method's P0 (the Schur method's comes
  // with the Hamiltonian's Schur form; otherwise the closed loop's at the first step), so the
  // steps share one factorization and converge linearly at the rate ~ ||Omega^-1|| ||G||
  // ||P - P0||, far below the 1/4 of the floor test because P0 is already accurate.
  std::optional<Matrix> newton_candidate(const Matrix& P, const Residual& at, std::string& why) {
    try {
      if (!refinement_operator_) {
        const Matrix closed_loop = eq_.A - eq_.Bt.transpose() * (eq_.Bt * P);
        if (!closed_loop.allFinite()) {
          why = "the closed loop is not finite";
          return std::nullopt;
        }
        detail::RealSchurForm schur = detail::real_schur(closed_loop);
        refinement_operator_ =
            std::make_shared<const ClosedLoopLyapunov>(ClosedLoopLyapunov::orthogonal(
                std::move(schur.schur_form), std::move(schur.schur_vectors)));
      }
      return Matrix(P + refinement_operator_->solve(at.matrix));
    } catch (const NumericalError& error) {
      why = error.what();  // P is not stabilizing enough to refine; the proof decides.
      return std::nullopt;
    }
  }

  // The closed loop A - B F = D (A~ - G~ P~) D^-1 of the P returned, proved stable with a
  // margin whatever estimate_condition says; an unconverged iterate only gets its poles.
  StabilityProof prove_stability(const Matrix& P, bool converged) {
    closed_loop_ = eq_.A - eq_.Bt.transpose() * (eq_.Bt * P);
    if (!closed_loop_.allFinite()) throw_no_stabilizing_solution("the closed loop is not finite");
    if (converged) {
      return control::prove_stability(closed_loop_, eigenbasis_.get(),
                                      eq_.A.blueNorm() + eq_.G.blueNorm() * P.blueNorm());
    }
    StabilityProof proof;
    proof.poles = quasi_triangular_eigenvalues<double>(
        detail::real_schur(closed_loop_, detail::SchurVectors::Skip).schur_form);
    return proof;
  }

  // ||Omega^-1|| at the returned P when the proof did not estimate it: through the Schur
  // method's operator at P0 when its basis keeps the iterates' rounding (~ eps kappa^2,
  // relative) below 1e-3, far inside the estimate's own 15% (its sep differs from that at the
  // refined P by at most 2 ||G (P - P0)||); otherwise from the closed loop's Schur form.
  [[nodiscard]] double sep_inverse(const Matrix& /*P*/, const StabilityProof& /*proof*/) const {
    const double kappa = eigenbasis_ ? eigenbasis_->basis_condition() : 0.0;
    if (eigenbasis_ && kEpsilon * kappa * kappa <= 1e-3)
      return eigenbasis_->inverse_norm_estimate();
    return lyapunov_inverse_norm_estimate<double>(
        detail::real_schur(closed_loop_, detail::SchurVectors::Skip).schur_form);
  }

  [[nodiscard]] detail::EquationNorms equation_norms() const {
    return {eq_.A.blueNorm(), eq_.G.blueNorm(), eq_.Q.blueNorm()};
  }
  [[nodiscard]] static double frobenius_norm(const Matrix& P) { return P.blueNorm(); }

 private:
  const BalancedEquation& eq_;
  Eigen::VectorXd d_inverse_;
  std::shared_ptr<const ClosedLoopLyapunov> eigenbasis_;           // the Schur method's, or null
  std::shared_ptr<const ClosedLoopLyapunov> refinement_operator_;  // frozen at P0
  Matrix closed_loop_;                                             // at the P proved
};

// P and the gain F = R^-1 (B^T P + N^T) = L^-T (Bt P + Nt) in the caller's coordinates.
void to_caller_coordinates(const RiccatiData& data, const BalancedEquation& eq, const Matrix& P,
                           const Matrix* N, CareResult& result) {
  const Eigen::VectorXd d_inverse = eq.d.cwiseInverse();
  result.P = d_inverse.asDiagonal() * P * d_inverse.asDiagonal();
  Matrix BtP = data.Bt * result.P;
  if (N != nullptr) BtP += data.Nt;
  result.gain = data.cholesky.matrixU().solve(BtP);
}

// The solver as named steps: balance, the initial P from the method, then the driver's
// (refine, prove the closed loop stable, estimate the errors, decide), and back to the
// caller's coordinates.
CareResult solve_as_configured(const RiccatiData& data, const Matrix* N,
                               const CareOptions& options) {
  const BalancedEquation eq = detail::balanced_equation(data, options.balance);
  CareResult result;
  result.method = options.method;
  detail::InitialSolution solution =
      detail::initial_solution(options.method, eq, options.max_iterations);
  result.iterations = solution.iterations;
  result.reordered_schur_form = solution.reordered_schur_form;
  result.symmetry_defect = solution.symmetry_defect;
  Matrix P = (solution.P + solution.P.transpose()) / 2.0;
  if (!P.allFinite()) throw_no_stabilizing_solution("the computed solution is not finite");
  DenseBackend backend(eq, std::move(solution.closed_loop));
  detail::finish_solution(backend, P, solution.info, options, result);
  to_caller_coordinates(data, eq, P, N, result);
  return result;
}

// The requested method and balancing; with options.fallback_to_schur, when they find no
// stabilizing solution, the default (balanced Schur) decides.
CareResult solve_with_fallback(const RiccatiData& data, const Matrix* N,
                               const CareOptions& options) {
  const bool is_default =
      !options.fallback_to_schur || (options.method == CareMethod::Schur && options.balance);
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
  detail::check_care_inputs(kFunction, A, B, Q, R, N);
  const RiccatiScaling scaling = choose_riccati_scaling(A, B, Q, R);
  const Matrix scaled_N =
      N != nullptr ? scaled_by_power_of_two(*N, -scaling.cross_weight()) : Matrix();
  const RiccatiData data = detail::prepare_care_equation(
      kFunction, scaled_by_power_of_two(A, -scaling.time),
      scaled_by_power_of_two(B, -scaling.input), scaled_by_power_of_two(Q, -scaling.state_weight()),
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
  detail::check_care_inputs(kFunction, A, B, Q, R, nullptr);
  require(P.rows() == A.rows() && P.cols() == A.rows(), "care_relative_residual: P must be " +
                                                            detail::size_text(A) + ", got " +
                                                            detail::size_text(P));
  // The relative residual is invariant under the exact scaling, which keeps it representable.
  const RiccatiScaling scaling = choose_riccati_scaling(A, B, Q, R);
  const RiccatiData data = detail::prepare_care_equation(
      kFunction, scaled_by_power_of_two(A, -scaling.time),
      scaled_by_power_of_two(B, -scaling.input), scaled_by_power_of_two(Q, -scaling.state_weight()),
      scaled_by_power_of_two(R, -scaling.weight()), nullptr);
  return riccati_residual(data.A, data.Bt, data.Q, scaled_by_power_of_two(P, -scaling.solution),
                          Eigen::VectorXd::Ones(A.rows()))
      .norms.relative;
}

}  // namespace beamlqr::control
