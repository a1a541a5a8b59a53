#pragma once
/// @file
/// Sensors and process noise of the modal state space: the output y = C x + v and the noise
/// input G w of x' = A x + B u + G w, with the noise intensities V and W of a Kalman filter.
///
/// Point sensors read the Hermite interpolant of the nodal DOFs at x, the transpose of the
/// point loads' consistency (loads.hpp): w(x) = psi(x)^T q, w'(x) = psi'(x)^T q, w_t(x) =
/// psi(x)^T q_t, q = Phi q_m. A piezoelectric patch on [x1, x2] integrates the curvature,
/// int w'' dx = w'(x2) - w'(x1). A sensing field and a force-noise field are the duals of the
/// control field and its consistent cost (consistent_cost.hpp): the field's white noise in the
/// rho A-weighted L2 product gives the Galerkin coefficients the intensity v M (resp. w M),
/// not v I.

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "beamlqr/fem/beam_model.hpp"
#include "beamlqr/fem/modal_model.hpp"

namespace beamlqr::fem {

/// What a point sensor reads at its position.
enum class SensorQuantity {
  Displacement,  ///< w(x), m
  Slope,         ///< dw/dx(x), rad
  Velocity,      ///< dw/dt(x), m/s
};

/// Every SensorQuantity, in the order of the enum: the name table of to_string and
/// parse_sensor_quantity.
inline constexpr std::array<SensorQuantity, 3> kSensorQuantities = {
    SensorQuantity::Displacement, SensorQuantity::Slope, SensorQuantity::Velocity};

/// "displacement", "slope" or "velocity".
[[nodiscard]] const char* to_string(SensorQuantity quantity) noexcept;

/// Inverse of to_string(SensorQuantity). @throws std::invalid_argument naming the text.
[[nodiscard]] SensorQuantity parse_sensor_quantity(const std::string& text);

/// A sensor at one point, with the intensity of its white noise (units of the reading
/// squared times seconds).
struct PointSensor {
  SensorQuantity quantity = SensorQuantity::Displacement;
  double position_m = 0.0;
  double noise_intensity = 1.0;
};

/// A curvature (strain) patch on [start_m, end_m]: it reads w'(end) - w'(start), rad.
struct PatchSensor {
  double start_m = 0.0;
  double end_m = 0.0;
  double noise_intensity = 1.0;
};

/// The sensors of a filter: point sensors first, then patches, in the order given, with
/// independent noises (V diagonal) unless noise_covariance is given.
struct SensorLayout {
  std::vector<PointSensor> points;
  std::vector<PatchSensor> patches;
  /// Empty, or the full p x p sensor noise intensity V (correlated sensors), which then
  /// replaces the sensors' noise_intensity; must be symmetric positive definite.
  Eigen::MatrixXd noise_covariance;
};

/// y = C x + v on the modal state x = (q_m, dq_m/dt) of modal_state_space, E[v v^T] = V delta.
struct SensorOutput {
  Eigen::MatrixXd C;  ///< p x 2m
  Eigen::MatrixXd V;  ///< p x p, symmetric positive definite
};

/// The noise input G w of the modal state space, E[w w^T] = W delta.
struct ProcessNoise {
  Eigen::MatrixXd G;  ///< 2m x q: [0; M_m^-1 Phi^T L_d] (the B of modal_state_space for L_d)
  Eigen::MatrixXd W;  ///< q x q, symmetric positive definite
};

/// Nodal rows of point sensors (positions x free DOFs): psi(x_i)^T for Displacement and
/// Velocity (the latter applied to the nodal velocities), psi'(x_i)^T for Slope, the Hermite
/// functions of the element holding x_i. At a node the row is exactly a unit vector.
/// @throws std::invalid_argument if a position is not finite, outside [0, L], repeated, or at
///         an end whose support holds the quantity (the reading would be identically zero).
[[nodiscard]] Eigen::MatrixXd point_sensor_matrix(const BeamModel& model, SensorQuantity quantity,
                                                  const std::vector<double>& positions_m);

/// The nodal row of a patch: psi'(end)^T - psi'(start)^T (1 x free DOFs).
/// @throws std::invalid_argument unless 0 <= start < end <= L (finite), or if both ends are
///         ends of the beam whose supports hold the slope (the reading would vanish).
[[nodiscard]] Eigen::RowVectorXd patch_sensor_row(const BeamModel& model, double start_m,
                                                  double end_m);

/// C and V of `layout` for the modal model `modal` of `model`: each row of C is the nodal row
/// times Phi in the displacement (Displacement, Slope, patches) or velocity (Velocity) half.
/// O(p n m) flops for n free DOFs and m modes.
/// @throws std::invalid_argument on an empty layout, a bad position (as above), a point sensor
///         of one quantity repeated at one position or a repeated patch, a noise intensity that
///         is not finite and > 0, a noise_covariance that is not p x p, finite, symmetric and
///         positive definite (singular), or shapes that do not have model.free_dofs() rows.
[[nodiscard]] SensorOutput sensor_output(const BeamModel& model, const ModalModel& modal,
                                         const SensorLayout& layout);

/// A displacement or velocity field measured everywhere, y(x) = w(x) (or w_t(x)) + n(x),
/// with n white with intensity `noise_intensity` in the rho A-weighted L2 product, read as its
/// Galerkin coefficients z = int rho A psi y dx: C = [M Phi, 0] (or [0, M Phi]), V = v M
/// (free DOFs outputs; the dual of the control field's L_u = M and R = c M).
/// @throws std::invalid_argument if quantity is Slope, noise_intensity is not finite and
///         > 0, or the shapes do not have model.free_dofs() rows.
[[nodiscard]] SensorOutput sensing_field(const BeamModel& model, const ModalModel& modal,
                                         SensorQuantity quantity, double noise_intensity);

/// Point force disturbances at `positions_m` with independent white intensities
/// `intensities` (N^2 s): G = [0; M_m^-1 Phi^T L_d], L_d = point_force_matrix, W = diag.
/// @throws std::invalid_argument on no position, sizes that differ, a bad position (as
///         point_force_matrix), a repeated position, or an intensity that is not finite and > 0.
[[nodiscard]] ProcessNoise point_disturbances(const BeamModel& model, const ModalModel& modal,
                                              const std::vector<double>& positions_m,
                                              const std::vector<double>& intensities);

/// A distributed force field rho A d(x, t) with d white with intensity `intensity` in the
/// rho A-weighted L2 product: its nodal load f = int rho A psi d dx has E[f f^T] = w M, so
/// G = [0; M_m^-1 Phi^T] (2m x free DOFs) and W = w M (dense); in mass-normalised modes
/// G W G^T = w diag(0, I).
/// @throws std::invalid_argument unless intensity is finite and > 0.
[[nodiscard]] ProcessNoise force_noise_field(const BeamModel& model, const ModalModel& modal,
                                             double intensity);

}  // namespace beamlqr::fem
