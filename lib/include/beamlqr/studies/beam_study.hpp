#pragma once
/// @file
/// A control study of the finite element beam with every choice the paper leaves open made
/// explicit: boundary condition, actuator layout, cost, modal normalisation. The beam, its
/// modal model, the nodal input matrix and the modal LQR problem, built once and shared by
/// the analyses.

#include <Eigen/Dense>
#include <optional>
#include <vector>

#include "beamlqr/core/damping_model.hpp"
#include "beamlqr/fem/beam_model.hpp"
#include "beamlqr/fem/beam_parameters.hpp"
#include "beamlqr/fem/boundary_condition.hpp"
#include "beamlqr/fem/modal_model.hpp"
#include "beamlqr/studies/actuator_layout.hpp"
#include "beamlqr/studies/lqr_problem.hpp"
#include "beamlqr/studies/study_cost.hpp"

namespace beamlqr::studies {

/// The set-up of one study; the defaults are the paper's distributed case (Section 3.4.1,
/// eq. 43); paper_study_options(PointForces{}) gives Section 3.4.2.
struct BeamStudyOptions {
  fem::BeamParameters parameters;  ///< Table 1, 50 elements
  fem::BoundaryCondition boundary_condition = fem::BoundaryCondition::ClampedClamped;
  ActuatorLayout layout = NodalLoads{};
  StudyCost cost = ModalWeightCost{};
  /// A damping model (core/damping_model.hpp) in place of the parameters' constant modal
  /// ratio, which must then be 0: mode i gets zeta_i = gamma(omega_i) / (2 omega_i). Every
  /// model is diagonal in the undamped modes (Rayleigh alpha M + beta K: Phi^T C Phi =
  /// alpha I + beta Omega^2).
  std::optional<DampingModel> damping;
};

/// The paper's set-up with `layout` on the Table 1 beam: its modal weights with the layout's
/// defaults (ModalWeightCost), NodalLoads{} for Section 3.4.1, PointForces{} (L/3, L/2, 2L/3)
/// for Section 3.4.2.
[[nodiscard]] BeamStudyOptions paper_study_options(const ActuatorLayout& layout);

/// Everything the studies read: all modes are kept, so Phi is square and invertible.
struct BeamStudy {
  fem::BeamModel model;
  fem::ModalModel modal;
  ActuatorLayout layout;
  StudyCost cost;
  Eigen::MatrixXd nodal_input;               ///< L_u, free DOFs x inputs
  std::vector<double> actuator_positions_m;  ///< point force positions (empty otherwise)
  LqrProblem problem;                        ///< modal A, B, Q, R, x0
};

/// Builds the study: the beam with its supports, all modes, L_u of the layout, the modal state
/// space (fem::modal_state_space), the cost on x = (q_m, q_m') and the inputs, and x0 = first
/// min(15, m) modal displacements 1e-5 (paper Section 3.4). ModalWeightCost: Q = diag(I, w I),
/// R = r I. FieldCostSpec: Q = blockdiag(Phi^T Q_q Phi, Phi^T Q_v Phi) of
/// fem::consistent_cost, and R = c M on a control field or c M^-1 on nodal loads.
/// @throws std::invalid_argument if the parameters are invalid, a damping model is given beside
///   a nonzero parameters.damping_ratio or is invalid, a weight is not finite and
///   positive, an actuator position is not strictly inside the beam, or a field cost is asked
///   of point forces (int u^2 dx does not exist for them), naming the value.
[[nodiscard]] BeamStudy make_beam_study(const BeamStudyOptions& options);

/// The problem of make_beam_study(paper_study_options(layout)) on the beam `parameters`
/// (Table 1 defaults; `elements` sets N_e).
/// @throws std::invalid_argument as make_beam_study.
[[nodiscard]] LqrProblem make_lqr_problem(const ActuatorLayout& layout,
                                          const fem::BeamParameters& parameters);

/// Position of each input in node spacings (x / h), where analysis::GainLocality measures a
/// gain row from: the node of its free DOF (nodal loads, control field), or x_i / h of a
/// point force.
[[nodiscard]] Eigen::VectorXd input_node_positions(const BeamStudy& study);

}  // namespace beamlqr::studies
