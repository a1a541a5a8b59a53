#pragma once
/// @file
/// Localization metrics of a kernel profile xi -> K(x0, xi) sampled on a grid.

#include <Eigen/Core>

namespace beamlqr::analysis {

/// How concentrated a kernel profile is around its diagonal point x0. The profile is read as
/// its piecewise-linear interpolant on the grid; every width is a distance in the grid's unit.
struct KernelProfileMetrics {
  double peak = 0.0;             ///< K(x0, x0)
  double peak_offset = 0.0;      ///< xi* - x0 where |K(x0, xi*)| is largest (0 if the
                                 ///< profile is largest on the diagonal)
  double fwhm = 0.0;             ///< width of the interval around x0 on which K >= peak/2,
                                 ///< crossings interpolated linearly, clipped at the ends
  double main_lobe_width = 0.0;  ///< width of the interval around x0 on which K > 0
  double mass_fraction = 0.0;    ///< int_{|xi-x0|<=radius} |K| / int |K|
  double side_lobe_ratio = 0.0;  ///< max |K| outside the main lobe / peak (0 if none)
  double far_ratio = 0.0;        ///< max |K| at |xi - x0| > radius / peak (Dirichlet-like
                                 ///< tails make it ~ 1/N_tr, while side_lobe_ratio does not
                                 ///< fall: the first side lobe of a sinc stays 0.217 peak)
};

/// Measures the profile `values` = K(x0, points) with `radius` the half width of the window of
/// mass_fraction (0.05 in the study).
/// @pre points strictly increasing, at least 3 of them; x0 is one of the points; K(x0, x0) > 0.
/// @throws std::invalid_argument when a precondition fails or radius <= 0.
[[nodiscard]] KernelProfileMetrics measure_kernel_profile(
    const Eigen::Ref<const Eigen::VectorXd>& points,
    const Eigen::Ref<const Eigen::VectorXd>& values, double x0, double radius);

/// int_a^b |f| for the piecewise-linear interpolant f of (points, values), exact (sign changes
/// inside a cell included), with [a, b] clipped to the grid.
/// @pre points strictly increasing (not checked here; measure_kernel_profile checks).
[[nodiscard]] double integrate_abs_piecewise_linear(const Eigen::Ref<const Eigen::VectorXd>& points,
                                                    const Eigen::Ref<const Eigen::VectorXd>& values,
                                                    double a, double b);

}  // namespace beamlqr::analysis
