#pragma once
/// @file
/// A control study of the finite element beam with every choice the paper leaves open made
/// explicit: actuator layout, weights, modal normalisation. The beam, its modal model, the
/// nodal input matrix and the modal LQR problem, built once and shared by the analyses.

#include <Eigen/Dense>
#include <optional>
#include <vector>

#include "beamlqr/fem/beam_model.hpp"
#include "beamlqr/fem/beam_parameters.hpp"
#include "beamlqr/fem/modal_model.hpp"
#include "beamlqr/studies/lqr_scenario.hpp"

namespace beamlqr::studies {

/// The set-up of one study; the defaults are the paper's (Section 3.4, eqs. 43 and 45).
struct BeamStudyOptions {
  LqrScenario scenario = LqrScenario::Distributed;
  fem::BeamParameters parameters;  ///< Table 1, 50 elements
  /// Velocity weight w in Q = diag(I, w I); empty: the scenario's (0.01 or 0.1).
  std::optional<double> velocity_weight;
  /// r in R = r I; empty: the scenario's (0.01 or 0.1).
  std::optional<double> input_weight;
  /// Point force positions as fractions of L (Point only); exactly 1/3, 1/2, 2/3 by default.
  std::vector<double> actuator_fractions = {1.0 / 3.0, 1.0 / 2.0, 2.0 / 3.0};
  /// Scaling of the modes: Q = diag(I, w I) acts on modal coordinates, so a different
  /// normalisation is a different optimal control problem (the paper does not say which).
  fem::ModeNormalization normalization = fem::ModeNormalization::MassNormalized;
};

/// Everything the studies read: all modes are kept, so Phi is square and invertible.
struct BeamStudy {
  fem::BeamModel model;
  fem::ModalModel modal;
  Eigen::MatrixXd nodal_input;               ///< L_u, free DOFs x inputs
  std::vector<double> actuator_positions_m;  ///< point force positions (empty: distributed)
  LqrProblem problem;                        ///< modal A, B, Q, R, x0
};

/// Builds the study: clamped-clamped beam, all modes, L_u of the scenario, modal state space
/// (fem::modal_state_space), Q = diag(I_m, w I_m), R = r I, x0 = first min(15, m) modal
/// displacements 1e-5 (paper Section 3.4).
/// @throws std::invalid_argument if the parameters are invalid, a weight given is not finite and
/// positive,
///   or an actuator fraction is not strictly inside (0, 1) (naming the value).
[[nodiscard]] BeamStudy make_beam_study(const BeamStudyOptions& options);

}  // namespace beamlqr::studies
