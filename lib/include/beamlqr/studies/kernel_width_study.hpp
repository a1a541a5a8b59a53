#pragma once
/// @file
/// What sets the width of the optimal feedback: the position kernel of the L2 LQR with
/// control weight c (J = int int (w^2 + w_t^2 + c u^2)), measured on the clamped beam by the
/// analytic module and by the FEM, against the infinite beam's prediction
/// (analytic/infinite_beam_kernel.hpp) over many decades of c.

#include <Eigen/Core>
#include <limits>
#include <vector>

#include "beamlqr/analysis/kernel_tail.hpp"
#include "beamlqr/analytic/infinite_beam_kernel.hpp"
#include "beamlqr/studies/kernel_convergence_study.hpp"

namespace beamlqr::studies {

/// Tail extrema below this fraction of the peak are not fitted (rounding of the kernels). The
/// analytic kernel's floor is raised further to its own rounding: it is c_G G + sum s_n h_n h_n,
/// a difference of terms as large as c_G G(x0, x0) = G(x0, x0) / (2c), each rounded to eps,
/// accumulated over N_tr terms (10 sqrt(N_tr) eps c_G G(x0, x0) / peak).
inline constexpr double kWidthTailFloor = 1e-9;
/// The tails are fitted from this many FWHM off the diagonal (lambda s >= 10, where the
/// s^(-3/2) law of the branch point holds to 1 %).
inline constexpr double kWidthTailStart = 3.0;
/// The tails are fitted on offsets up to this fraction of the distance from x0 to the nearer
/// clamp: the clamps' reflections grow towards it.
inline constexpr double kWidthClampMargin = 0.6;

struct KernelWidthSpec {
  /// c, each finite and positive; the default spans 24 decades, lambda = c^(-1/8) from 1000
  /// to 1.
  std::vector<double> control_weights = {1e-24, 1e-22, 1e-20, 1e-18, 1e-16, 1e-14, 1e-12,
                                         1e-10, 1e-8,  1e-6,  1e-4,  1e-2,  1.0};
  double x0 = 0.5;          ///< in (0, 1)
  int fem_elements = 320;   ///< 2..kConvergenceMaxElements
  int grid_points = 10001;  ///< uniform grid on [0, 1] (x0 inserted), >= 3
  /// This run's own memory limit, bytes, as KernelConvergenceSpec::memory_limit_bytes.
  double memory_limit_bytes = std::numeric_limits<double>::infinity();

  /// N_tr of the analytic kernel for c: ceil(4 lambda) + 40 modes, past the transition
  /// k ~ lambda by a factor 4, where the neglected weights are O((lambda / k)^12).
  [[nodiscard]] static int truncation(double control_weight);

  /// Bytes at the peak: the FEM basis on the grid (grid x 2 N_e doubles), alive through the
  /// sweep, with the larger of the structural LQR (40 dense 2 N_e x 2 N_e matrices) and the
  /// analytic mode table (grid x N_tr of the smallest c), and the two profile tables.
  [[nodiscard]] double estimated_bytes() const;

  /// @throws std::invalid_argument naming the first bad field: an empty or non-positive c,
  ///         x0 outside (0, 1), a mesh or grid out of range, memory_limit_bytes <= 0.
  /// @throws beamlqr::AllocationError (an invalid_argument) if estimated_bytes() exceeds the
  ///         smaller of memory_limit_bytes and beamlqr::allocation_limit(), naming the grid,
  ///         the mesh, N_tr and both sizes in GiB.
  void validate() const;
};

/// A measured position kernel K_p(x0, .).
struct KernelShape {
  double peak = 0.0;  ///< K_p(x0, x0)
  double fwhm = 0.0;  ///< analysis::measure_kernel_profile
  /// right of x0, from kWidthTailStart FWHM to kWidthClampMargin of the distance to the clamp
  analysis::KernelTail tail;
};

struct KernelWidthSample {
  double control_weight = 0.0;
  analytic::InfiniteBeamKernelScales predicted;
  int truncation = 0;  ///< N_tr of the analytic kernel
  KernelShape analytic;
  KernelShape fem;
};

struct KernelWidthResult {
  KernelWidthSpec spec;
  std::vector<KernelWidthSample> samples;  ///< in the order of spec.control_weights
  Eigen::VectorXd points;                  ///< the grid
  Eigen::MatrixXd analytic_profiles;       ///< K_p(x0, points), one column per c
  Eigen::MatrixXd fem_profiles;
  double analytic_seconds = 0.0;  ///< process CPU time
  double fem_seconds = 0.0;
};

/// @throws std::invalid_argument when spec.validate() does.
/// @throws beamlqr::NumericalError if an LQR or a quadrature fails.
[[nodiscard]] KernelWidthResult run_kernel_width_study(const KernelWidthSpec& spec = {});

}  // namespace beamlqr::studies
