#pragma once
/// @file
/// Adaptive integration of x' = A x + B u(t, x) with GSL's odeiv2, for nonlinear control laws
/// and as the independent cross-check of propagate_linear.

#include <Eigen/Core>

#include "beamlqr/sim/control_law.hpp"
#include "beamlqr/sim/trajectory.hpp"

namespace beamlqr::sim {

/// The GSL stepper (Galassi et al., GSL Reference Manual, "Ordinary Differential Equations").
/// Cost per step on an n-state loop: rk8pd 13 evaluations of the right-hand side (2 n^2 flops
/// each for a linear loop), its steps limited by omega_max h; the implicit steppers factor a
/// dense n x n Newton system (2/3 n^3 flops) through GSL's reference BLAS. For the beam,
/// rk8pd is the practical cross-check; the implicit ones suit small systems and nonlinear
/// laws.
enum class OdeMethod {
  RungeKuttaPrinceDormand8,  ///< rk8pd: explicit, order 8(9); steps limited by omega_max * h
  ImplicitGauss4,            ///< rk4imp: 2-stage Gauss-Legendre, A-stable and free of
                             ///< numerical damping (lightly damped modes keep their energy)
  Bdf                        ///< msbdf: variable-order BDF (stiff; damps unresolved modes)
};

struct OdeOptions {
  OdeMethod method = OdeMethod::RungeKuttaPrinceDormand8;
  /// Per-step error control |err_i| <= absolute_tolerance + relative_tolerance |x_i|
  /// (gsl_odeiv2_control_y_new). Set absolute_tolerance to the scale of the smallest state
  /// component that matters: the beam's modal displacements are ~1e-5.
  double absolute_tolerance = 1e-12;
  double relative_tolerance = 1e-10;
  /// First trial step [s]; 0 means 1e-3 of the first output interval.
  double initial_step = 0.0;
  /// Total accepted-or-rejected step budget over the whole horizon; reaching it stops the
  /// integration with info = NoConvergence.
  long max_steps = 10'000'000;
};

/// Integrates x' = A x + B u(t, x), u from `law`, from x(times(0)) = x0, sampling every times(k).
/// GSL's default error handler (which aborts) is switched off process-wide on first use; its
/// codes become `info`: NoConvergence at the step budget, NumericalIssue when the step size
/// collapses or the right-hand side is not finite (message names the time and the GSL reason).
/// @throws std::invalid_argument on non-conforming or non-finite A, B, x0, bad times (as
///   propagate_linear), invalid options, a missing law.input, or an implicit method
///   without law.input_jacobian.
/// @throws whatever law.input or law.input_jacobian throws (rethrown after GSL returns).
[[nodiscard]] Trajectory integrate_ode(const Eigen::Ref<const Eigen::MatrixXd>& A,
                                       const Eigen::Ref<const Eigen::MatrixXd>& B,
                                       const ControlLaw& law,
                                       const Eigen::Ref<const Eigen::VectorXd>& x0,
                                       const Eigen::Ref<const Eigen::VectorXd>& times,
                                       const OdeOptions& options = {});

}  // namespace beamlqr::sim
