#pragma once
/// @file
/// First-order modal state space of the damped beam.

#include <Eigen/Core>

#include "beamlqr/fem/modal_model.hpp"

namespace beamlqr::fem {

/// dx/dt = A x + B u in modal coordinates, x = (q_m, dq_m/dt).
struct ModalStateSpace {
  Eigen::MatrixXd A;  ///< 2m x 2m
  Eigen::MatrixXd B;  ///< 2m x inputs
};

/// The modal state space of paper eqs. 36-39. With M_m = diag(modal_mass),
/// K_m = M_m Omega^2 and modal damping C_m = 2 zeta Omega M_m (eq. 37):
///   A = [[0, I], [-M_m^{-1} K_m, -M_m^{-1} C_m]],   B = [[0], [M_m^{-1} Phi^T L_u]].
/// Paper eq. 39 prints the (2,1) block as -M_m^{-1} K (the nodal stiffness, a typo); it is
/// the modal -M_m^{-1} K_m = -Omega^2. Valid for either normalisation of the shapes.
/// @param nodal_input L_u, free DOFs x inputs (distributed_actuator_matrix, point_force_matrix).
/// @throws std::invalid_argument if nodal_input.rows() differs from the shapes' rows, or the
///         modal model is empty, inconsistent in size, or has a non-positive modal mass.
[[nodiscard]] ModalStateSpace modal_state_space(
    const ModalModel& modal, const Eigen::Ref<const Eigen::MatrixXd>& nodal_input);

}  // namespace beamlqr::fem
