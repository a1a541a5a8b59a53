#pragma once
/// @file
/// The locality law of the normalised beam (unit length, EI = rho A = 1) with a control field
/// and the cost int int (a w^2 [or a w_xx^2] + b w_t^2 + c u^2) dx dt: how much the best
/// uniform (fully decentralized) laws lose against the LQR, as decoupled modal sums on the
/// clamped-clamped beam and as integrals over the wavenumber on the infinite beam.
/// Derivation: papers/lqr-decentralization/derivations/locality-law.md, Sections 3-5.

#include <array>
#include <string>

#include "beamlqr/analytic/decoupled_modes.hpp"
#include "beamlqr/analytic/modal_riccati_gains.hpp"
#include "beamlqr/core/damping_model.hpp"

namespace beamlqr::analytic {

/// Which initial states J is taken over (both displacement-only, in the first m modes).
enum class InitialStates {
  EqualAmplitude,  ///< the paper's x0: modal displacement 1 in modes 1..m (X_n = 1)
  EqualEnergy      ///< trace(P X0), X0 = unit energy shared equally by modes 1..m
                   ///< (X_n = 1 / (m omega_n^2))
};

/// Every InitialStates in declaration order: the one list its names are built from.
inline constexpr std::array<InitialStates, 2> kInitialStates = {InitialStates::EqualAmplitude,
                                                                InitialStates::EqualEnergy};

/// "equal-amplitude" or "equal-energy".
[[nodiscard]] const char* to_string(InitialStates states) noexcept;

/// Inverse of to_string(InitialStates). @throws std::invalid_argument naming the text.
[[nodiscard]] InitialStates parse_initial_states(const std::string& text);

/// The normalised problem. The L2 cost (CostWeighting::State) weighs q_n = a, the energy
/// cost q_n = a omega_n^2 = a k_n^4.
struct NormalisedLawProblem {
  CostWeighting cost = CostWeighting::State;
  double displacement_weight = 1.0;  ///< a
  double velocity_weight = 0.01;     ///< b
  double control_weight = 0.01;      ///< c
  DampingModel damping;              ///< in normalised time
  int excited_modes = 15;            ///< m
  InitialStates initial_states = InitialStates::EqualAmplitude;

  /// @throws std::invalid_argument on a non-finite or negative weight, c <= 0, a + b = 0,
  ///   m < 1, or an invalid damping model.
  void validate() const;
};

/// The locality number of the L2 cost, Lambda = (a / c)^(1/8) (derivations/kernel-width.md):
/// the optimal position kernel's width is 3.27 / Lambda. The energy cost's own number is
/// Lambda_E = (a / c)^(1/4): its modal gains change regime at k_n ~ Lambda_E.
[[nodiscard]] double locality_number(const NormalisedLawProblem& problem) noexcept;

/// The first `modes` modes of the clamped-clamped beam (omega_n^2 = k_n^4, cos k cosh k = 1)
/// as DecoupledModes; X_n as problem.initial_states for n <= m, 0 above.
/// @throws std::invalid_argument as validate, or unless modes >= problem.excited_modes.
[[nodiscard]] DecoupledModes clamped_beam_modes(const NormalisedLawProblem& problem, int modes);

/// The infinite beam's prediction: the clamped beam's modes n = 1..m, k_n ~ (n + 1/2) pi,
/// replaced by a continuum of wavenumbers with density 1/pi on [pi, (m + 1) pi], so that
/// sum_n X_n f(k_n) becomes int X(kappa) f(kappa) dkappa / pi. The integral is Gauss-Legendre
/// with 20 nodes on each cell [n pi, (n+1) pi], returned as DecoupledModes (node kappa_j is a
/// mode with omega^2 = kappa_j^4 and X_j = weight_j X(kappa_j) / pi), so that every law of
/// decoupled_modes.hpp applies to it unchanged.
/// @throws std::invalid_argument as validate.
[[nodiscard]] DecoupledModes infinite_beam_modes(const NormalisedLawProblem& problem);

}  // namespace beamlqr::analytic
