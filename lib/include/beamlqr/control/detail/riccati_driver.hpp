#pragma once
/// @file
/// Detail interface of the control module (not a stable API): the Riccati driver, written once
/// over a backend. After a method has produced an initial P of the balanced equation
/// A^T P + P A - P G P + Q = 0, every solver - control::solve_care (dense: Eigen/LAPACK,
/// Bartels-Stewart Lyapunov) and distributed::solve_care_distributed (ScaLAPACK, sign-function
/// Lyapunov) - takes the same steps: Newton-Kleinman refinement with one acceptance rule, a
/// stability proof with a margin, the condition and forward-error estimates, and one success
/// rule, which fill the same CareResult invariants.
///
/// A backend provides, on its matrix type (balanced coordinates throughout):
///   using Matrix; struct Residual { ...; ResidualNorms norms; };
///   Residual residual(const Matrix& P);                       // Res(P) and its norms
///   std::optional<Matrix> newton_candidate(const Matrix& P, const Residual& at,
///                                          std::string& why); // P + X, or why not
///   StabilityProof prove_stability(const Matrix& P, bool converged);
///   double sep_inverse(const Matrix& P, const StabilityProof& proof);  // ||Omega^-1||_F
///   EquationNorms equation_norms();  double frobenius_norm(const Matrix& P);
/// sep_inverse throws NumericalError when the closed loop's Lyapunov operator is singular to
/// working precision.

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <utility>

#include "beamlqr/control/care.hpp"
#include "beamlqr/control/detail/text.hpp"
#include "beamlqr/core/error.hpp"

namespace beamlqr::control::detail {

/// The norms of one evaluation of Res(P) = A^T P + P A - P G P + Q (Frobenius, without squares
/// that could underflow or overflow).
struct ResidualNorms {
  double relative = 0.0;           ///< ||Res|| / scale in the caller's coordinates
  double relative_balanced = 0.0;  ///< the same in the balanced coordinates
  double scale = 0.0;              ///< ||Q|| + 2||A^T P|| + ||P G P||, balanced
  double norm = 0.0;               ///< ||Res||, balanced
  /// What the refinement reduces: the worse of the two relative residuals.
  [[nodiscard]] double merit() const { return std::max(relative, relative_balanced); }
};

/// The rounding error of the residual's evaluation, (n + 4) eps scale: each entry is a sum of
/// n products per term (Higham 2002, sec. 3.5).
[[nodiscard]] inline double residual_rounding(const ResidualNorms& norms, Eigen::Index n) {
  return static_cast<double>(n + 4) * std::numeric_limits<double>::epsilon() * norms.scale;
}

/// ||A||, ||G||, ||Q|| (Frobenius) of the balanced equation, for the condition estimate.
struct EquationNorms {
  double A = 0.0, G = 0.0, Q = 0.0;
};

/// The closed loop's poles and the proof that they lie in the open left half-plane.
struct StabilityProof {
  Eigen::VectorXcd poles;
  double pole_error_bound = std::numeric_limits<double>::quiet_NaN();
  double margin = std::numeric_limits<double>::quiet_NaN();  ///< > 0: proved
  /// ||Omega^-1|| when the proof estimated it (the estimates reuse it); NaN otherwise.
  double sep_inverse = std::numeric_limits<double>::quiet_NaN();
  std::string failure;  ///< why the margin is not positive
  [[nodiscard]] bool proved() const { return margin > 0.0; }
};

/// The power-iteration estimate of ||Omega^-1|| is a lower bound, in practice within a factor
/// of 3 (Higham 2002, sec. 15.3); stability proofs take it 3-fold.
inline constexpr double kSepEstimateSafety = 3.0;

/// The margin that a distance to instability of at least 1 / (2 kSepEstimateSafety sep^-1)
/// leaves above `rounding` (an eigenvalue i w of F + E with left eigenvector y gives
/// Omega_F(y y^*) = -(E^* y y^* + y y^* E), so ||E|| >= sep / 2), with the failure text when it
/// is not positive. Shared by the backends whose proof goes through sep.
inline void sep_margin(double sep_inverse, double rounding, StabilityProof& proof) {
  proof.sep_inverse = sep_inverse;
  const double distance = 1.0 / (2.0 * kSepEstimateSafety * sep_inverse);
  proof.margin = distance - rounding;
  if (!proof.proved()) {
    proof.failure =
        "the closed loop A - B F is not provably stable: its distance to instability, >= " +
        to_text(distance) + " (from ||Omega^-1|| ~ " + to_text(sep_inverse) +
        "), does not exceed its rounding error " + to_text(rounding);
  }
}

/// How the refinement ended: at the round-off floor (the target reached, or a step that
/// gained less than 4-fold or nothing), or short of it (the step limit, or a correction that
/// could not be formed).
struct Refinement {
  bool at_floor = false;
  std::string shortfall;  ///< why not at the floor
  int steps = 0;          ///< accepted Newton-Kleinman steps
};

/// The largest relative residual a stalled refinement may call its round-off floor: a Newton
/// step from a residual r leaves O(kappa r^2) plus rounding, so a stall above sqrt(eps) is no
/// round-off floor but a correction that does not converge.
inline const double kStallFloor = std::sqrt(std::numeric_limits<double>::epsilon());

/// Newton-Kleinman refinement (Kleinman 1968): (A - G P)^T X + X (A - G P) = -Res(P),
/// P <- P + X, while the merit exceeds options.refinement_target, at most
/// options.max_refinement_steps steps. The one acceptance rule: a step that reduces nothing
/// is discarded and ends the refinement (at the floor only below kStallFloor and when the
/// rejected step stayed within 4-fold of the residual or its rounding); a step that
/// gains less than 4-fold (the round-off floor) is kept and ends it. Refines P and `residual`
/// (which must be Res(P) on entry) in place.
template <class Backend>
Refinement refine(Backend& backend, typename Backend::Matrix& P,
                  typename Backend::Residual& residual, const CareOptions& options) {
  Refinement refinement;
  for (int step = 0;; ++step) {
    const double merit = residual.norms.merit();
    if (!(merit > options.refinement_target)) {
      refinement.at_floor = true;
      break;
    }
    if (step == options.max_refinement_steps) {
      refinement.shortfall = "the relative residual " + to_text(merit) +
                             " is above the refinement target " +
                             to_text(options.refinement_target) + " after " + std::to_string(step) +
                             " Newton steps (max_refinement_steps)";
      break;
    }
    std::string why;
    std::optional<typename Backend::Matrix> candidate = backend.newton_candidate(P, residual, why);
    if (!candidate) {
      refinement.shortfall = "the Newton correction cannot be formed (relative residual " +
                             to_text(merit) + (why.empty() ? std::string() : ": " + why) + ")";
      break;
    }
    typename Backend::Residual candidate_residual = backend.residual(*candidate);
    if (!(candidate_residual.norms.merit() < merit)) {
      // At the floor the rejected step changes P by rounding noise, so its residual stays
      // within 4-fold of the current one or of the evaluation's rounding (the mirror of the
      // 4-fold gain below); a step that raises it further is a frozen operator that no longer
      // models the equation at P (a P0 far from the solution), not a floor.
      const double scale = residual.norms.scale > 0.0 ? residual.norms.scale : 1.0;
      const double noise_level =
          4.0 * std::max(merit, residual_rounding(residual.norms, P.rows()) / scale);
      refinement.at_floor = merit <= kStallFloor && candidate_residual.norms.merit() <= noise_level;
      if (!refinement.at_floor)
        refinement.shortfall = "a Newton step does not reduce the relative residual " +
                               to_text(merit) + " (it raises it to " +
                               to_text(candidate_residual.norms.merit()) + ")";
      break;
    }
    const bool at_floor = candidate_residual.norms.merit() > 0.25 * merit;
    P = std::move(*candidate);
    residual = std::move(candidate_residual);
    ++refinement.steps;
    if (at_floor) {
      refinement.at_floor = true;
      break;
    }
  }
  return refinement;
}

/// condition_estimate (Kenney & Hewer 1990, as SLICOT SB02RD: sep^-1 (||Q|| + 2||A|| ||P|| +
/// ||G|| ||P||^2) / ||P||) and forward_error_estimate (sep^-1 (||Res|| + its rounding) / ||P||)
/// of `result`, balanced coordinates, from ||Omega^-1||; an infinite sep^-1 (a singular
/// operator) gives infinite estimates and that status.
inline void fill_estimates(double sep_inverse, const EquationNorms& norms, double p_norm,
                           const ResidualNorms& residual, Eigen::Index n, CareResult& result) {
  result.estimate_status = std::isinf(sep_inverse) ? CareEstimateStatus::SingularOperator
                                                   : CareEstimateStatus::Estimated;
  const double p = p_norm > 0.0 ? p_norm : 1.0;
  result.condition_estimate = sep_inverse * (norms.Q + 2.0 * norms.A * p + norms.G * p * p) / p;
  result.forward_error_estimate =
      sep_inverse * (residual.norm + residual_rounding(residual, n)) / p;
}

/// The one success rule: a converged P is a Success only if its closed loop is proved stable
/// with a margin, it is refined to the round-off floor, and its forward-error estimate (when
/// computed) is within options.max_forward_error; otherwise NumericalIssue with the reason.
/// An unconverged P keeps `method_info`.
inline void decide_success(ComputationInfo method_info, const StabilityProof& proof,
                           const Refinement& refinement, const CareOptions& options,
                           CareResult& result) {
  result.info = method_info;
  if (method_info != ComputationInfo::Success) return;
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
        "the forward-error estimate " + to_text(result.forward_error_estimate) +
        " exceeds options.max_forward_error = " + to_text(options.max_forward_error) +
        " (condition ~ " + to_text(result.condition_estimate) + ")";
  }
}

/// The driver's steps after the method: refine a converged P in place (an unconverged iterate
/// is returned as it is, with its status: refining it would hide the iteration limit, and it
/// need not be stabilizing), prove the closed loop stable, estimate the errors
/// (options.estimate_condition), and decide. Fills every field of `result` but P, gain,
/// method, iterations, symmetry_defect and the method's own diagnostics.
template <class Backend>
void finish_solution(Backend& backend, typename Backend::Matrix& P, ComputationInfo method_info,
                     const CareOptions& options, CareResult& result) {
  const bool converged = method_info == ComputationInfo::Success;
  typename Backend::Residual residual = backend.residual(P);
  const Refinement refinement = converged ? refine(backend, P, residual, options) : Refinement{};
  result.refinement_steps = refinement.steps;
  StabilityProof proof = backend.prove_stability(P, converged);
  if (options.estimate_condition && converged && std::isfinite(proof.margin)) {
    double sep_inverse = proof.sep_inverse;
    if (std::isnan(sep_inverse)) {
      try {
        sep_inverse = backend.sep_inverse(P, proof);
      } catch (const NumericalError&) {
        sep_inverse = std::numeric_limits<double>::infinity();
      }
    }
    fill_estimates(sep_inverse, backend.equation_norms(), backend.frobenius_norm(P), residual.norms,
                   P.rows(), result);
  }
  decide_success(method_info, proof, refinement, options, result);
  result.closed_loop_poles = std::move(proof.poles);
  result.pole_error_bound = proof.pole_error_bound;
  result.stability_margin = proof.margin;
  result.relative_residual = residual.norms.relative;
}

}  // namespace beamlqr::control::detail
