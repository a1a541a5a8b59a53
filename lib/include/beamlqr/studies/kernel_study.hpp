#pragma once
/// @file
/// The feedback kernel study of the normalised clamped-clamped beam (unit length,
/// EI = rho A = 1): the paper's kernel (eq. 30), the exact velocity kernel K_v and the exact
/// position kernel K_p for increasing truncation N_tr, with their localization (Section 2,
/// eqs. 26-30, Figure 2). The `kernel` subcommand writes this result.

#include <Eigen/Core>
#include <array>
#include <vector>

#include "beamlqr/analysis/kernel_profile_metrics.hpp"
#include "beamlqr/analytic/feedback_kernel.hpp"
#include "beamlqr/analytic/modal_riccati_gains.hpp"

namespace beamlqr::studies {

/// Half width of the window of mass_fraction and of the first "far" distance (the report's
/// `_005` quantities), in units of the beam length.
inline constexpr double kKernelMassRadius = 0.05;
/// Second distance at which the decay of the regular part K_reg is read (`_025`).
inline constexpr double kKernelFarDistance = 0.25;
/// The modes are validated up to n = 10^6 (analytic/modes.hpp).
inline constexpr int kKernelMaxTruncation = 1'000'000;

/// The kernels every truncation measures, in the order of KernelTruncation::kernels.
inline constexpr std::array<analytic::FeedbackKernel, 3> kKernelStudyKernels = {
    analytic::FeedbackKernel::Paper, analytic::FeedbackKernel::Velocity,
    analytic::FeedbackKernel::Position};

/// What the study computes; the defaults are the paper's Figure 2.
struct KernelStudySpec {
  std::vector<int> truncation_orders = {5, 10, 20, 40, 80, 160};  ///< N_tr, 1..10^6
  std::vector<double> diagonal_points = {0.1, 0.25, 0.5};         ///< x0, each in (0, 1)
  int grid_points = 1001;  ///< uniform grid i / (grid_points - 1) on [0, 1], >= 3
  analytic::CostWeighting cost = analytic::CostWeighting::State;

  /// Bytes at the peak: one mode table (points x max N_tr doubles, points = grid_points + 1
  /// with x0 inserted) and the modal weights, with every profile of the result (three kernels
  /// and their regular parts per x0 and N_tr, and G per x0).
  [[nodiscard]] double estimated_bytes() const;

  /// Checks every field: non-empty lists, 1 <= N_tr <= 10^6, 0 < x0 < 1 and no x0 twice
  /// (each names a profile file), grid_points >= 3.
  /// @throws std::invalid_argument naming the first bad field and its value.
  /// @throws beamlqr::AllocationError (an invalid_argument) if estimated_bytes() exceeds
  ///         beamlqr::allocation_limit(), naming grid_points x max N_tr.
  void validate() const;
};

/// One kernel K(x0, .) truncated at N_tr: its profile, its regular part K_reg = K - w_inf D_N
/// (analytic::ModalKernelWeights) and the distance of K_reg from its Green's function limit.
struct KernelMeasurement {
  analytic::FeedbackKernel kernel = analytic::FeedbackKernel::Paper;
  analysis::KernelProfileMetrics metrics;        ///< of the profile, radius kKernelMassRadius
  double delta_weight = 0.0;                     ///< w_inf
  double green_coefficient = 0.0;                ///< c: K_reg -> c G as N_tr -> infinity
  double regular_max = 0.0;                      ///< max_xi |K_reg(x0, xi)|
  double regular_max_beyond_mass_radius = 0.0;   ///< max over |xi - x0| > kKernelMassRadius
  double regular_max_beyond_far_distance = 0.0;  ///< max over |xi - x0| > kKernelFarDistance
  double regular_green_distance = 0.0;           ///< max_xi |K_reg(x0, xi) - c G(x0, xi)|
  double green_scale = 0.0;                      ///< |c| max_xi |G(x0, xi)|
  Eigen::VectorXd profile;                       ///< K(x0, points)
  Eigen::VectorXd regular_profile;               ///< K_reg(x0, points)
};

/// The three kernels at one truncation order and one x0.
struct KernelTruncation {
  int truncation_order = 0;                  ///< N_tr
  double shortest_half_wavelength = 0.0;     ///< pi / k_{N_tr} of the last mode kept
  std::array<KernelMeasurement, 3> kernels;  ///< in the order of kKernelStudyKernels

  /// The measurement of `kernel`. @throws std::invalid_argument for a kernel not measured.
  [[nodiscard]] const KernelMeasurement& of(analytic::FeedbackKernel kernel) const;
};

/// The profiles through one diagonal point x0.
struct KernelProfiles {
  double x0 = 0.0;
  Eigen::VectorXd points;                     ///< the uniform grid with x0 inserted when not a node
  Eigen::Index diagonal_index = 0;            ///< points(diagonal_index) == x0
  Eigen::VectorXd green;                      ///< G(x0, points), analytic/green_function.hpp
  std::vector<KernelTruncation> truncations;  ///< in the order of spec.truncation_orders
};

/// Every number the kernel study reports.
struct KernelStudyResult {
  KernelStudySpec spec;
  double grid_spacing = 0.0;             ///< 1 / (grid_points - 1)
  std::vector<KernelProfiles> profiles;  ///< in the order of spec.diagonal_points
};

/// Runs the study: for each x0 one mode table (points x max N_tr, unit-norm modes), then for
/// each N_tr and kernel the profile and its regular part as one matrix product each
/// (analytic::modal_kernel_matrix), measured by analysis::measure_kernel_profile.
/// Cost O(points x max N_tr) per x0 for the table and per profile.
/// @throws std::invalid_argument when spec.validate() does.
[[nodiscard]] KernelStudyResult run_kernel_study(const KernelStudySpec& spec = {});

}  // namespace beamlqr::studies
