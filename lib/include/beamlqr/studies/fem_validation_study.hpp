#pragma once
/// @file
/// The finite element beam (paper Sections 3.1-3.2, eqs. 33-35) validated against the
/// analytic spectra and modes (eqs. 7-8): frequency errors of every kept mode, their observed
/// convergence order in the element size, the MAC of the mode shapes and the
/// Hermite-interpolated shapes beside the analytic ones. The `fem` subcommand writes this
/// result.

#include <Eigen/Core>
#include <vector>

#include "beamlqr/fem/beam_parameters.hpp"
#include "beamlqr/fem/boundary_condition.hpp"

namespace beamlqr::studies {

/// Modes whose shapes are compared by the MAC (the validation's first 10).
inline constexpr int kFemMacModes = 10;
/// Modes drawn in the shape overlay, and its samples per element.
inline constexpr int kFemOverlayModes = 4;
inline constexpr int kFemOverlaySamplesPerElement = 8;
/// The convergence fit keeps a (mesh, mode) pair in the asymptotic range k_n h / L <= 1 whose
/// error is at least ten times the worst-case rounding level (fem::frequency_rounding_bound).
inline constexpr double kFemAsymptoticLimit = 1.0;
inline constexpr double kFemRoundingMargin = 10.0;
/// The modal solve is dense O(n^3) in the 2 N_e DOFs: 2000 elements take seconds.
inline constexpr int kFemMaxElements = 2000;

/// What the study computes; the defaults are the paper's beam (Table 1, 50 elements).
struct FemValidationSpec {
  fem::BeamParameters parameters;  ///< the beam of the frequency table and the shapes
  fem::BoundaryCondition boundary_condition = fem::BoundaryCondition::ClampedClamped;
  int modes = -1;  ///< modes kept on the main mesh: -1 for all, else 1..free DOFs
  /// Element counts of the convergence study (the other parameters as `parameters`).
  std::vector<int> convergence_elements = {5, 10, 20, 40, 80, 160};
  int convergence_modes = 5;  ///< modes whose convergence order is fitted, >= 1

  /// Bytes at the peak: the main mesh's model and dense modal solve (fem::beam_model_bytes,
  /// fem::modal_model_bytes, counting all 2 (N_e + 1) DOFs as free), then its kept shapes
  /// alongside the largest convergence mesh's model and solve, and the overlay tables.
  [[nodiscard]] double estimated_bytes() const;

  /// Checks the fields that need no model: parameters (fem::BeamParameters::validate),
  /// parameters.elements and every convergence mesh in 1..kFemMaxElements, a non-empty
  /// convergence list, modes == -1 or >= 1, convergence_modes >= 1. Counts that exceed a
  /// mesh's free DOFs are reported by run_fem_validation_study.
  /// @throws std::invalid_argument naming the first bad field and its value.
  /// @throws beamlqr::AllocationError (an invalid_argument) if estimated_bytes() exceeds
  ///         beamlqr::allocation_limit(), naming the meshes.
  void validate() const;
};

/// One (mesh, mode) pair of the convergence study.
struct FemConvergenceSample {
  int elements = 0;
  double element_length_m = 0.0;
  int mode = 0;                 ///< n, from 1
  double omega_fem = 0.0;       ///< rad/s
  double omega_analytic = 0.0;  ///< rad/s
  double relative_error = 0.0;  ///< |omega_fem / omega_analytic - 1|
  double rounding_bound = 0.0;  ///< fem::frequency_rounding_bound of the mode
  bool in_fit = false;          ///< used by the order fit (kFemAsymptoticLimit, margin)
};

/// Every number the FEM validation study reports (SI units; shapes mass-normalised, 1/sqrt(kg)).
struct FemValidationResult {
  FemValidationSpec spec;
  /// Every kept mode of the main mesh: omega_fem, the analytic omega_n = k_n^2 sqrt(EI/(rho A))
  /// / L^2, the signed omega_fem / omega_analytic - 1, and the rounding level.
  Eigen::VectorXd omega_fem;
  Eigen::VectorXd omega_analytic;
  Eigen::VectorXd relative_error;
  Eigen::VectorXd rounding_bound;
  /// Rows mesh by mesh (in spec order), modes 1..convergence_modes within each.
  std::vector<FemConvergenceSample> convergence;
  /// Fitted order p of error ~ C h^p per mode (fem::fitted_convergence_order on the in_fit
  /// samples); NaN where fewer than two distinct element lengths qualify.
  Eigen::VectorXd convergence_order;
  /// MAC of the first min(kFemMacModes, kept) FEM shapes with the analytic ones on the nodal
  /// DOFs (slopes h_n'(x/L)/L); empty unless clamped-clamped, the one boundary condition with
  /// analytic modes.
  Eigen::VectorXd mac;
  /// The overlay: x from 0 to L at kFemOverlaySamplesPerElement samples per element, the
  /// Hermite-interpolated deflection of the first min(kFemOverlayModes, kept) modes (columns),
  /// and, clamped-clamped only (else 0 columns), the analytic h_n(x/L) / sqrt(rho A L) signed
  /// like the FEM shape.
  Eigen::VectorXd overlay_positions_m;
  Eigen::MatrixXd overlay_fem;
  Eigen::MatrixXd overlay_analytic;

  /// True when the boundary condition has analytic shapes (mac and overlay_analytic filled).
  [[nodiscard]] bool has_analytic_shapes() const noexcept;
};

/// Runs the study: the main mesh's modal model (fem::compute_modal_model) against the
/// analytic spectrum, each convergence mesh's lowest convergence_modes modes, the order fit
/// and the shape comparisons. Dense O(N_e^3) per mesh.
/// @throws std::invalid_argument when spec.validate() does, when spec.modes exceeds the main
///         mesh's free DOFs, or a convergence mesh has fewer than convergence_modes modes.
/// @throws beamlqr::NumericalError if a modal solve fails.
[[nodiscard]] FemValidationResult run_fem_validation_study(const FemValidationSpec& spec = {});

}  // namespace beamlqr::studies
