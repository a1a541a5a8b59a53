#pragma once
/// @file
/// The exponential tail of a kernel profile: decay rate and oscillation of
/// K(x0, x0 + s) ~ A s^(-p) exp(-alpha s) cos(beta s + phase) on one side of the diagonal.

#include <Eigen/Core>

namespace beamlqr::analysis {

/// What the tail fit found on s in [s_min, s_max]; rates are NaN when fewer than three
/// local extrema of |K| above the floor lie in the window (no measurable exponential tail).
struct KernelTail {
  int extrema = 0;            ///< local extrema of |K| used by the fit
  double decay_rate = 0.0;    ///< alpha: least-squares slope of -log(|K_ext| s^p) in s
  double wavenumber = 0.0;    ///< beta = pi (zeros - 1) / (last zero - first zero)
  double fit_residual = 0.0;  ///< rms residual of the log-linear fit (0 for a pure exponential)
};

/// Fits the tail of values = K(x0, points) for points > x0: the local maxima of |K| at
/// offsets s = point - x0 in [s_min, s_max] with |K| >= relative_floor |K(x0, x0)| (below it
/// rounding dominates), fitted as log(|K| s^algebraic_power) = a - alpha s; the sign changes
/// in the window up to the last such extremum give beta. Linear interpolation between grid
/// points.
/// @pre points strictly increasing; x0 one of them.
/// @throws std::invalid_argument when a precondition fails, sizes differ, or
///         0 < s_min < s_max, relative_floor > 0 do not hold.
[[nodiscard]] KernelTail fit_kernel_tail(const Eigen::Ref<const Eigen::VectorXd>& points,
                                         const Eigen::Ref<const Eigen::VectorXd>& values, double x0,
                                         double s_min, double s_max, double algebraic_power,
                                         double relative_floor);

}  // namespace beamlqr::analysis
