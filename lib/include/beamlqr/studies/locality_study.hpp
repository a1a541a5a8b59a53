#pragma once
/// @file
/// Is the optimal feedback local, for every cost a user could defend? For each cost and
/// actuator layout and each mesh: the LQR, its banded truncations (both gain blocks, only
/// the displacement gains, only the velocity gains), the locality of its gain rows in
/// physical length, and the fully decentralized law u = -c w_t alone.

#include <optional>
#include <string>
#include <vector>

#include "beamlqr/control/care.hpp"
#include "beamlqr/studies/beam_study.hpp"
#include "beamlqr/studies/closed_loop_study.hpp"
#include "beamlqr/studies/gain_maps.hpp"

namespace beamlqr::studies {

/// One cost and layout of the sweep, named for the tables.
struct LocalityCase {
  std::string name;        ///< e.g. "paper/nodal", "l2/field"
  BeamStudyOptions setup;  ///< its parameters.elements is replaced by each mesh of the sweep
};

/// The paper's cost with nodal loads and with point forces, and the L2 and energy costs with
/// nodal loads and with a control field: every pair where the cost applies.
[[nodiscard]] std::vector<LocalityCase> default_locality_cases();

struct LocalityStudySpec {
  std::vector<LocalityCase> cases = default_locality_cases();
  std::vector<int> elements = {50, 100, 200};
  std::vector<int> half_widths = {0, 1, 2, 4, 8, 16, 32};
  control::CareOptions care;
  /// The decentralized damping c is searched (studies::gain_scale_search) over
  /// [min, max] times c_0, c_0 making the modal rate gain of u = -c_0 w_t as large (Frobenius
  /// norm) as the LQR's: a scale-free range, far from the overdamped limit whose slow real
  /// poles make the Lyapunov operator singular.
  double damping_min_scale = 1e-3;
  double damping_max_scale = 1e3;
  int damping_grid_points = 13;              ///< half a decade apart
  double damping_relative_tolerance = 1e-3;  ///< of the golden-section bracket in c
  /// The responses that state each controller's 1 % settling time and peak effort (exact
  /// propagation from the paper's x0; a settling time beyond the horizon is not reached).
  ResponseOptions response{10.0, 4001, 0.01};
};

/// How fast a controller is and what it asks of the actuators: the numbers every comparison
/// of controllers states beside J.
struct ControllerSpeed {
  double slowest_decay_rate = 0.0;        ///< -max Re lambda(A - B F), 1/s
  std::optional<double> settling_time_s;  ///< 1 % of the initial energy; empty if not reached
  double peak_control_effort = 0.0;       ///< max_{i,k} |u_i(t_k)| on the response's grid
};

/// u = -c w_t alone, with the best c: each actuator feeds back only the velocity at itself.
struct DecentralizedDamping {
  /// c, in the layout's units: 1/s for nodal loads and a control field (the modal damping it
  /// adds), N s/m for point forces.
  double best_damping = 0.0;
  double cost_ratio = 0.0;  ///< J(c) / J_LQR
  double closed_loop_max_real = 0.0;
  ControllerSpeed speed;  ///< of u = -c w_t with the best c
};

/// The results of one case on one mesh.
struct LocalityRow {
  std::string case_name;
  int elements = 0;
  double node_spacing_m = 0.0;
  double care_relative_residual = 0.0;
  double J_lqr = 0.0;
  ControllerSpeed lqr_speed;            ///< of the LQR
  std::vector<BandedGainResult> bands;  ///< one per half width
  LocalitySummary displacement;         ///< of F_1 (all inputs, all free DOFs)
  LocalitySummary velocity;             ///< of F_2
  /// ||F_1 - F_1^T|| / ||F_1||, one input per free DOF only (NaN otherwise): how far the
  /// gain is from the symmetric kernel of a self-adjoint problem.
  double displacement_asymmetry = 0.0;
  DecentralizedDamping decentralized;
};

/// Runs every case on every mesh.
/// @throws std::invalid_argument on an empty case list or mesh list, a mesh below 2 elements,
///   a negative half width, or an invalid damping range (and as make_beam_study).
/// @throws beamlqr::NumericalError if a Riccati equation has no stabilizing solution.
[[nodiscard]] std::vector<LocalityRow> run_locality_study(const LocalityStudySpec& spec);

/// The nodal rate gain of u = -c w_t for c = 1 (inputs x free DOFs): I for a control field
/// (u = -w_t in the Hermite basis), M for nodal loads (the loads of that field), L_u^T for
/// point forces (the collocated velocity).
[[nodiscard]] Eigen::MatrixXd decentralized_rate_gain(const BeamStudy& study);

}  // namespace beamlqr::studies
