#pragma once
/// @file
/// The collocated decentralized velocity feedback of paper Section 3.4.3, and a search for the
/// best single scale factor of a static gain.

#include <Eigen/Dense>
#include <vector>

#include "beamlqr/fem/modal_model.hpp"

namespace beamlqr::studies {

/// g_i = F_2[i, :] l_i / ||l_i||^2, l_i column i of the load matrix L_u: the projection of
/// actuator i's nodal velocity-gain row onto its own collocated sensor row l_i^T (at a node,
/// l_i is a unit vector and g_i is the diagonal entry of F_2; paper Section 3.4.3).
/// @throws std::invalid_argument if the sizes do not conform or a load column is zero.
[[nodiscard]] Eigen::VectorXd inherited_collocated_gains(
    const Eigen::Ref<const Eigen::MatrixXd>& nodal_velocity_gain,
    const Eigen::Ref<const Eigen::MatrixXd>& load_matrix);

/// Modal gain of u_i = -g_i l_i^T q' (the velocity dw/dt(x_i) of the Hermite interpolant, read
/// by the sensor that is the transpose of the actuator): F = [0, diag(g) L_u^T Phi] on
/// x = (q_m, q_m'). For g >= 0 the loop adds the damping Phi^T L_u diag(g) L_u^T Phi >= 0:
/// passive, hence stable for a positively damped beam.
/// @throws std::invalid_argument if gains.size() != L_u columns or L_u rows != Phi rows.
[[nodiscard]] Eigen::MatrixXd collocated_modal_gain(
    const Eigen::Ref<const Eigen::VectorXd>& gains,
    const Eigen::Ref<const Eigen::MatrixXd>& load_matrix, const fem::ModalModel& modal);

/// Result of gain_scale_search: J(s) of u = -s F x on the grid, and the refined minimum.
struct GainScaleSearch {
  std::vector<double> scales;  ///< the logarithmic grid
  std::vector<double> costs;   ///< J(s) on the grid (+inf where s F does not stabilize)
  double best_scale = 1.0;
  double best_cost = 0.0;
  int evaluations = 0;  ///< Lyapunov solves, grid and refinement
};

/// Minimises J(s) = x0^T X(s) x0 (control::static_gain_cost of s F) over s in
/// [min_scale, max_scale]: a logarithmic grid of `grid_points`, then golden-section search in
/// log s on the bracket around the best grid point until the bracket is relative_tolerance
/// wide in s. J(s) need not be unimodal globally; the grid makes the bracket local.
/// @throws std::invalid_argument unless 0 < min_scale < max_scale, grid_points >= 3,
///   relative_tolerance > 0, and the matrices conform (as static_gain_cost).
[[nodiscard]] GainScaleSearch gain_scale_search(
    const Eigen::Ref<const Eigen::MatrixXd>& A, const Eigen::Ref<const Eigen::MatrixXd>& B,
    const Eigen::Ref<const Eigen::MatrixXd>& Q, const Eigen::Ref<const Eigen::MatrixXd>& R,
    const Eigen::Ref<const Eigen::MatrixXd>& gain, const Eigen::Ref<const Eigen::VectorXd>& x0,
    double min_scale = 0.01, double max_scale = 100.0, int grid_points = 41,
    double relative_tolerance = 1e-4);

}  // namespace beamlqr::studies
