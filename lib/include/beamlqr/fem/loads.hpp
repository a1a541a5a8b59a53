#pragma once
/// @file
/// Input and output localisation: nodal actuators, point forces and collocated sensors.

#include <Eigen/Core>
#include <vector>

#include "beamlqr/fem/beam_model.hpp"

namespace beamlqr::fem {

/// L_u of the distributed case (paper Section 3.2): a force and a torque at every free
/// node, one input per free DOF, so L_u is the identity (free DOFs x free DOFs).
[[nodiscard]] Eigen::MatrixXd distributed_actuator_matrix(const BeamModel& model);

/// L_u for unit point forces at `positions_m` (free DOFs x n): column j is the consistent
/// nodal load of a unit force at x_j, the Hermite shape functions of the element holding
/// x_j (hermite_shape_functions), restricted to the free DOFs. At a node it is exactly a
/// unit vector. Its transpose is the collocated sensor matrix L_y: row j maps the free DOF
/// values to w(x_j) (and the nodal velocities to dw/dt at x_j).
/// @throws std::invalid_argument if a position is not finite, outside [0, L], or at an end
///         whose support holds w (a clamped or pinned end: the force goes to the support).
[[nodiscard]] Eigen::MatrixXd point_force_matrix(const BeamModel& model,
                                                 const std::vector<double>& positions_m);

/// w(x) at `positions_m` of the Hermite interpolant of the free DOF values `dofs` (removed
/// DOFs are zero); unlike point_force_matrix, the supported ends x = 0 and x = L are allowed.
/// @throws std::invalid_argument if dofs.size() != free DOFs, or a position is not finite or
///         is outside [0, L].
[[nodiscard]] Eigen::VectorXd interpolate_deflection(const BeamModel& model,
                                                     const Eigen::Ref<const Eigen::VectorXd>& dofs,
                                                     const std::vector<double>& positions_m);

/// The Hermite basis on the free DOFs at `positions_m` (positions x free DOFs): row i holds
/// psi_j(x_i), so that w(x_i) = row_i . dofs. The supported ends are allowed (their rows
/// vanish where the support holds w).
/// @throws std::invalid_argument if a position is not finite or is outside [0, L].
[[nodiscard]] Eigen::MatrixXd deflection_basis_matrix(const BeamModel& model,
                                                      const std::vector<double>& positions_m);

}  // namespace beamlqr::fem
