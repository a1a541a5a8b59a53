#pragma once
/// @file
/// When is the optimal beam controller decentralized? The locality law: J / J* of the best
/// fully decentralized laws - u = -d w_t (each point of the control field feeds back its own
/// velocity) and u = -(k w + d w_t) - over the locality number Lambda = L (a/c)^(1/8)
/// (rho A/EI)^(1/4), for the L2 and the energy cost and every damping model, on the FEM beam
/// (Table 1, a mesh resolving the width 3.27 L / Lambda, and the mesh twice as fine), on the
/// analytic clamped-clamped modes and on the infinite beam's prediction.
///
/// With a control field, a consistent cost and damping diagonal in the undamped modes, the
/// LQR and both uniform laws decouple: every number is a sum of 2x2 closed forms
/// (analytic/decoupled_modes.hpp), O(modes) per weight after one eigenproblem per mesh.
/// Derivation: papers/lqr-decentralization/derivations/locality-law.md.

#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "beamlqr/analytic/decoupled_modes.hpp"
#include "beamlqr/analytic/locality_law.hpp"
#include "beamlqr/core/damping_model.hpp"
#include "beamlqr/fem/beam_parameters.hpp"
#include "beamlqr/fem/consistent_cost.hpp"

namespace beamlqr::studies {

/// The damping models compared by default on `beam`: none; the paper's constant modal ratio
/// 5e-5; external (alpha M) and Kelvin-Voigt (beta K) damping with that ratio at the first
/// mode (alpha = 2 zeta omega_1, beta = 2 zeta / omega_1); Rayleigh damping with that ratio
/// at modes 1 and 15. omega_1 is the analytic clamped-clamped frequency of `beam`.
/// @throws std::invalid_argument if the beam's parameters are invalid.
[[nodiscard]] std::vector<DampingModel> default_law_damping_models(const fem::BeamParameters& beam);

struct LocalityLawSpec {
  /// Table 1 geometry and material; damping_ratio must be 0 (damping is `damping_models`).
  fem::BeamParameters beam = [] {
    fem::BeamParameters table1;
    table1.damping_ratio = 0.0;
    return table1;
  }();
  /// Lambda, ascending: by default 33 points, 16 per decade, from 1 to 100 (c over 16 decades).
  std::vector<double> locality_numbers = [] {
    std::vector<double> lambdas;
    for (int j = 0; j <= 32; ++j) lambdas.push_back(std::pow(10.0, j / 16.0));
    return lambdas;
  }();
  std::vector<fem::FieldCost> costs = {fem::FieldCost::L2, fem::FieldCost::Energy};
  std::vector<DampingModel> damping_models = default_law_damping_models(beam);
  std::vector<analytic::InitialStates> initial_states = {analytic::InitialStates::EqualAmplitude,
                                                         analytic::InitialStates::EqualEnergy};
  double displacement_weight = 1.0;  ///< a (per unit mass, SI)
  double velocity_weight = 0.01;     ///< b (per unit mass, SI)
  int excited_modes = 15;            ///< m: the paper's x0, and the equal-energy covariance
  int elements_per_width = 8;        ///< elements across the width 3.27 L / Lambda
  int min_elements = 50;             ///< the paper's mesh, the coarsest one used
  int max_elements = 1000;           ///< the finest (refined) mesh allowed: dense eigenproblems
  int analytic_modes = 1000;         ///< clamped-beam modes in the analytic decay rates
  std::vector<double> thresholds = {0.01, 0.1};  ///< of J / J* - 1, for Lambda*
  /// Matched performance: every cost x damping model is also compared at the c whose LQR
  /// decays at this slowest rate, 1/s (decay_rate_calibration.hpp) on the min_elements mesh.
  double target_decay_rate = 10.0;

  /// @throws std::invalid_argument naming the field: Lambda not finite, not > 0 or not
  ///   strictly ascending; an empty list; damping_ratio != 0; a, b as NormalisedLawProblem;
  ///   m < 1; a mesh that cannot hold m modes, or a largest Lambda whose refined mesh exceeds
  ///   max_elements (naming the largest Lambda it allows); a threshold not finite and > 0.
  void validate() const;
};

/// J* and the best uniform laws of one set of modes.
struct LawEvaluation {
  double optimal_cost = 0.0;               ///< J*
  analytic::UniformLaw damping;            ///< u = -d w_t
  analytic::UniformLaw stiffness_damping;  ///< u = -(k w + d w_t), k >= 0
  [[nodiscard]] double damping_excess() const { return damping.cost / optimal_cost - 1.0; }
  [[nodiscard]] double stiffness_damping_excess() const {
    return stiffness_damping.cost / optimal_cost - 1.0;
  }
};

/// One cost x damping model x initial states x Lambda.
struct LocalityLawPoint {
  fem::FieldCost cost = fem::FieldCost::L2;
  DampingModel damping;
  analytic::InitialStates initial_states = analytic::InitialStates::EqualAmplitude;
  double locality_number = 0.0;         ///< Lambda
  double energy_locality_number = 0.0;  ///< Lambda_E = L (a/c)^(1/4) (rho A/EI)^(1/4)
  double control_weight = 0.0;          ///< c = a L^8 (rho A/EI)^2 / Lambda^8, SI
  double width_m = 0.0;                 ///< 3.27 L / Lambda
  int elements = 0;                     ///< the FEM mesh; `refined` has twice as many
  LawEvaluation fem;                    ///< gains in SI (k in 1/s^2, d in 1/s)
  LawEvaluation refined;
  LawEvaluation analytic;  ///< clamped-beam modes; gains converted to SI
  LawEvaluation infinite;  ///< the infinite beam's prediction; gains in SI
  /// Slowest decay rates on the FEM mesh, every mode, 1/s: the LQR, u = -d w_t, the (k, d) law.
  double optimal_decay_rate = 0.0;
  double damping_decay_rate = 0.0;
  double stiffness_damping_decay_rate = 0.0;
  /// The LQR's slowest decay rate over the first analytic_modes clamped-beam modes, 1/s.
  double analytic_optimal_decay_rate = 0.0;
  /// From the paper's x0 (EqualAmplitude points; NaN for EqualEnergy, a covariance), FEM mesh:
  /// 1 % energy settling times, s, and peak RMS efforts sqrt(int u^2 dx / L), m/s^2, of the
  /// LQR and of the best u = -d w_t (analytic/decoupled_response.hpp, at most 2e5 coarse steps).
  double optimal_settling_time = 0.0;
  double damping_settling_time = 0.0;
  double optimal_peak_effort = 0.0;
  double damping_peak_effort = 0.0;
};

/// Which decentralized law a threshold is about.
enum class UniformLawKind { Damping, StiffnessDamping };
/// Every UniformLawKind in declaration order: the one list its names are built from.
inline constexpr std::array<UniformLawKind, 2> kUniformLawKinds = {
    UniformLawKind::Damping, UniformLawKind::StiffnessDamping};
/// "damping" (u = -d w_t) or "stiffness-damping" (u = -(k w + d w_t)).
[[nodiscard]] const char* to_string(UniformLawKind law) noexcept;

/// Where J / J* - 1 of a law crosses a threshold. The near-optimal window is
/// [lower, upper]: upper (Lambda*) is the last upward crossing in the sweep, lower the last
/// downward crossing before it (NaN when the law is near-optimal from the sweep's start);
/// upper is NaN when the law stays near-optimal to the sweep's end. Analytic and infinite:
/// refined by TOMS748 on log Lambda to 1e-10 relative; FEM: interpolated linearly in
/// log Lambda and log excess between the grid points.
struct LocalityThreshold {
  fem::FieldCost cost = fem::FieldCost::L2;
  DampingModel damping;
  analytic::InitialStates initial_states = analytic::InitialStates::EqualAmplitude;
  UniformLawKind law = UniformLawKind::Damping;
  double threshold = 0.0;
  double analytic_lower = 0.0, analytic_upper = 0.0;
  double infinite_lower = 0.0, infinite_upper = 0.0;
  double fem_lower = 0.0, fem_upper = 0.0;
};

/// One cost x damping model at matched performance: the LQR's slowest decay rate equals
/// LocalityLawSpec::target_decay_rate, on the min_elements mesh, from the paper's x0.
struct MatchedLaw {
  fem::FieldCost cost = fem::FieldCost::L2;
  DampingModel damping;
  bool reachable = false;        ///< false: no c reaches the target (the fields below NaN)
  double best_decay_rate = 0.0;  ///< when unreachable: the best the Lambda range reached
  double control_weight = 0.0;
  double locality_number = 0.0;
  LawEvaluation law;                ///< J*, and both uniform laws (paper's x0)
  LawEvaluation equal_energy;       ///< the same at the equal-energy covariance
  double optimal_decay_rate = 0.0;  ///< 1/s (= the target to 1e-6)
  double damping_decay_rate = 0.0;  ///< of the best u = -d w_t
  /// 1 % energy settling times, s, and peak efforts sqrt(int u^2 dx / L), m/s^2 (RMS over the
  /// beam), of the LQR and of the best u = -d w_t (analytic/decoupled_response.hpp).
  double optimal_settling_time = 0.0;
  double damping_settling_time = 0.0;
  double optimal_peak_effort = 0.0;
  double damping_peak_effort = 0.0;
};

struct LocalityLawResult {
  std::vector<MatchedLaw> matched;       ///< cost x damping model
  std::vector<LocalityLawPoint> points;  ///< cost, damping, initial states, Lambda (slowest)
  std::vector<LocalityThreshold> thresholds;
  /// max over points and laws of |excess(FEM) - excess(refined FEM)| / (1 + excess): the
  /// mesh-convergence check of the sweep.
  double max_refinement_change = 0.0;
};

/// Runs the sweep. Cost: one dense symmetric eigenproblem per distinct mesh (O(N_e^3)),
/// then O(modes) closed forms per point and law search.
/// @throws std::invalid_argument as LocalityLawSpec::validate.
/// @throws beamlqr::NumericalError if a law search cannot bracket its minimum.
[[nodiscard]] LocalityLawResult run_locality_law(const LocalityLawSpec& spec);

/// The mesh the sweep uses at Lambda: max(min_elements, ceil(elements_per_width Lambda /
/// 3.27)), rounded up to a multiple of 10.
[[nodiscard]] int locality_law_elements(const LocalityLawSpec& spec, double lambda);

/// The control weight at Lambda, c = a T^4 / Lambda^8 (SI; Lambda^8 = (a / c) T^4).
[[nodiscard]] double locality_law_control_weight(const LocalityLawSpec& spec, double lambda);

/// The time unit T = L^2 sqrt(rho A / EI) of the normalised beam, s.
[[nodiscard]] double normalised_time_unit(const fem::BeamParameters& beam);

/// The normalised problem of `cost` and `damping` at control weight c (SI): a, b, c and the
/// damping in units of T (a / T^2 for the energy cost's a, b / T^2, c / T^4).
[[nodiscard]] analytic::NormalisedLawProblem normalised_law_problem(const LocalityLawSpec& spec,
                                                                    fem::FieldCost cost,
                                                                    const DampingModel& damping,
                                                                    analytic::InitialStates states,
                                                                    double control_weight);

/// The FEM modes of the consistent problem (control field, Q_q = a M or a K, Q_v = b M,
/// R = c M) for `frequencies` (rad/s): omega_i^2, gamma_i = damping.modal_coefficient(omega_i),
/// q_i = a or a omega_i^2, and X_i = 1e-10 (the paper's 1e-5 modal displacements) or
/// 1 / (m omega_i^2) for i <= m.
[[nodiscard]] analytic::DecoupledModes fem_law_modes(
    const LocalityLawSpec& spec, const Eigen::VectorXd& frequencies, fem::FieldCost cost,
    const DampingModel& damping, analytic::InitialStates states, double control_weight);

}  // namespace beamlqr::studies
