#pragma once
/// @file
/// The locality law's coupled checks, where the decoupled closed forms do not reach: the
/// optimal control-field gains truncated to a band of given *physical* half-width (in units
/// of the predicted kernel width 3.27 L / Lambda, and in metres), and nodal loads fed back
/// node by node, f = -d diag(M) q' (each DOF its own velocity, d a rate in 1/s as in the
/// field law; the consistent-mass law f = -d M q' is the field law itself, whose loads couple
/// neighbouring nodes). Dense CARE and Lyapunov solves: O(N_e^3) per law evaluation.

#include <vector>

#include "beamlqr/control/care.hpp"
#include "beamlqr/studies/locality_law_study.hpp"

namespace beamlqr::studies {

struct CoupledLawSpec {
  LocalityLawSpec law;  ///< beam, a, b, m, and the mesh rule; its Lambda and damping lists unused
  std::vector<double> locality_numbers = {1.0, 3.0, 10.0, 30.0};
  std::vector<fem::FieldCost> costs = {fem::FieldCost::L2, fem::FieldCost::Energy};
  std::vector<DampingModel> damping_models = {DampingModel::none(), DampingModel::modal(5e-5)};
  /// Band half-widths s in units of the predicted width 3.27 L / Lambda (rounded to nodes).
  std::vector<double> band_widths = {0.5, 1.0, 2.0};
  /// The node-local d is searched over [1e-2, 1e2] times the best field d (13 points, then
  /// golden section to 1e-4 relative: gain_scale_search).
  int damping_grid_points = 13;
  control::CareOptions care;  ///< for the control field's coupled CARE

  /// @throws std::invalid_argument on an empty list, a Lambda or band width not finite and
  ///   > 0, fewer than 3 grid points, or as LocalityLawSpec::validate.
  void validate() const;
};

struct CoupledBand {
  double widths = 0.0;        ///< s / (3.27 L / Lambda)
  double half_width_m = 0.0;  ///< s, m (a whole number of node spacings)
  int half_width_nodes = 0;
  bool stabilizing = false;
  double cost_ratio = 0.0;               ///< J / J* (+inf if unstable)
  double cost_ratio_equal_energy = 0.0;  ///< trace(S X0) / trace(P X0), the sweep's covariance
  double closed_loop_max_real = 0.0;     ///< 1/s
};

struct CoupledLawPoint {
  fem::FieldCost cost = fem::FieldCost::L2;
  DampingModel damping;
  double locality_number = 0.0;
  int elements = 0;
  double care_relative_residual = 0.0;  ///< of the control field's CARE
  double J_lqr = 0.0;                   ///< J*, paper's x0 (the same for nodal loads)
  /// J* from the decoupled closed forms on the same mesh (locality_law_study): the coupled
  /// CARE's check.
  double J_decoupled = 0.0;
  double node_local_damping = 0.0;  ///< best d of f = -d diag(M) q', 1/s
  double node_local_cost_ratio = 0.0;
  double node_local_max_real = 0.0;  ///< 1/s
  /// The same over the equal-energy covariance X0 of the sweep (X_i = 1 / (m omega_i^2) on
  /// the first m modal displacements): trace(P X0) and the node-local law at its own best d.
  double J_lqr_equal_energy = 0.0;
  double node_local_damping_equal_energy = 0.0;
  double node_local_cost_ratio_equal_energy = 0.0;
  std::vector<CoupledBand> bands;
};

/// Runs every cost x damping model x Lambda.
/// @throws std::invalid_argument as CoupledLawSpec::validate.
/// @throws beamlqr::NumericalError if a Riccati equation has no stabilizing solution.
[[nodiscard]] std::vector<CoupledLawPoint> run_coupled_law(const CoupledLawSpec& spec);

}  // namespace beamlqr::studies
