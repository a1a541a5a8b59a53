#pragma once
/// @file
/// What the control studies read off a trajectory: mechanical energy, its settling time,
/// the control effort.

#include <Eigen/Core>
#include <optional>

#include "beamlqr/sim/control_law.hpp"
#include "beamlqr/sim/trajectory.hpp"

namespace beamlqr::sim {

/// E(t_k) = 1/2 (q'^T M q' + q^T K q) for states x = [q; q'] (column k of `states`, 2n rows),
/// M the mass and K the stiffness matrix (n x n) of the same coordinates [J].
/// @throws std::invalid_argument unless mass and stiffness are n x n and states has 2n rows.
[[nodiscard]] Eigen::VectorXd mechanical_energy(const Eigen::Ref<const Eigen::MatrixXd>& states,
                                                const Eigen::Ref<const Eigen::MatrixXd>& mass,
                                                const Eigen::Ref<const Eigen::MatrixXd>& stiffness);

/// The same energy in mass-normalised modal coordinates (Phi^T M Phi = I,
/// Phi^T K Phi = Omega^2): E = 1/2 sum_i (q_i'^2 + (omega_i q_i)^2), omega_i [rad/s].
/// Written with omega_i q_i so that omega^2 is never formed.
/// @throws std::invalid_argument unless states has 2 * omega.size() rows and omega >= 0.
[[nodiscard]] Eigen::VectorXd modal_energy(
    const Eigen::Ref<const Eigen::MatrixXd>& states,
    const Eigen::Ref<const Eigen::VectorXd>& natural_frequencies);

/// First time after which history stays below fraction * history(0) (the 1% settling time of
/// an energy record for fraction = 0.01): t_s with h(t) < fraction h(0) at every sample after
/// t_s. The crossing between the last sample at or above the threshold and the next is
/// found by interpolating log h linearly (exact for an exponential decay; linear
/// interpolation if a bracketing value is 0). Empty if the record never settles.
/// @throws std::invalid_argument on size mismatch, fewer than 1 sample, non-finite values,
///   history(0) <= 0, negative history values, or fraction outside (0, 1).
[[nodiscard]] std::optional<double> settling_time(const Eigen::Ref<const Eigen::VectorXd>& times,
                                                  const Eigen::Ref<const Eigen::VectorXd>& history,
                                                  double fraction = 0.01);

/// u(t_k, x(t_k)) for every sample of a trajectory: an input_count x T matrix.
/// @throws std::invalid_argument if law.input is empty, input_count < 1 or the trajectory's
///   times and states do not conform.
[[nodiscard]] Eigen::MatrixXd input_history(const ControlLaw& law, int input_count,
                                            const Trajectory& trajectory);

/// max_k |u_i(t_k)| for every input i (rows of `inputs`); the overall peak is its maxCoeff().
/// @throws std::invalid_argument if inputs is empty or not finite.
[[nodiscard]] Eigen::VectorXd peak_control_effort(const Eigen::Ref<const Eigen::MatrixXd>& inputs);

}  // namespace beamlqr::sim
