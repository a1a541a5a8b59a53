#pragma once
/// @file
/// Where a study's actuators act on the beam, as a type: nodal forces and torques, a
/// distributed control field, or point forces.

#include <Eigen/Core>
#include <string>
#include <variant>
#include <vector>

#include "beamlqr/fem/beam_model.hpp"

namespace beamlqr::studies {

/// A force and a torque at every free node (paper Section 3.4.1): one input per free DOF,
/// L_u = I, inputs in N and N m.
struct NodalLoads {};

/// A control field u(x) = sum_j u_j psi_j(x) in the Hermite basis, a force per unit mass
/// (m/s^2): rho A w_tt + EI w_xxxx = rho A u, nodal load M u (fem/consistent_cost.hpp).
struct ControlField {};

/// Point forces at fractions of the length (paper Section 3.4.2), N.
struct PointForces {
  std::vector<double> fractions = {1.0 / 3.0, 1.0 / 2.0, 2.0 / 3.0};
};

using ActuatorLayout = std::variant<NodalLoads, ControlField, PointForces>;

/// "nodal", "field" or "point": the layout's name table (core/name_table.hpp), one name per
/// alternative.
[[nodiscard]] const char* to_string(const ActuatorLayout& layout) noexcept;

/// Inverse of to_string(ActuatorLayout): "nodal", "field", or "point" with the paper's
/// positions (other positions: PointForces{...}).
/// @throws std::invalid_argument naming the text.
[[nodiscard]] ActuatorLayout parse_actuator_layout(const std::string& text);

/// L_u (free DOFs x inputs) of the layout on `model`: I, M, or fem::point_force_matrix.
/// @throws std::invalid_argument if a point fraction is not strictly inside (0, 1), there is
///   none, or the support at that end holds w.
[[nodiscard]] Eigen::MatrixXd nodal_input_matrix(const fem::BeamModel& model,
                                                 const ActuatorLayout& layout);

/// Point force positions in m (empty for the other layouts).
[[nodiscard]] std::vector<double> actuator_positions_m(const fem::BeamModel& model,
                                                       const ActuatorLayout& layout);

}  // namespace beamlqr::studies
