#pragma once
/// @file
/// The paper's two halves joined: the FEM LQR of the normalised clamped-clamped beam with a
/// control field and a consistent cost, read as a feedback kernel K_h(x, xi)
/// (fem/feedback_kernel.hpp), against the untruncated PDE kernels
/// (analytic/feedback_kernel_limit.hpp) as the mesh is refined. The `convergence` subcommand
/// writes this result with that of kernel_width_study.hpp.

#include <Eigen/Core>
#include <limits>
#include <vector>

#include "beamlqr/analytic/feedback_kernel.hpp"
#include "beamlqr/fem/consistent_cost.hpp"

namespace beamlqr::studies {

/// The structural LQR is dense O(n^3) in the 2 N_e DOFs.
inline constexpr int kConvergenceMaxElements = 4000;

/// What the convergence study computes; the defaults are those of the report.
struct KernelConvergenceSpec {
  std::vector<int> elements = {10, 20, 40, 80, 160, 320};  ///< strictly increasing, >= 2
  /// Diagonal points x0 in (0, 1): 1/2 is a node of every even mesh, 1/3 of none.
  std::vector<double> positions = {0.5, 1.0 / 3.0};
  std::vector<fem::FieldCost> costs = {fem::FieldCost::L2, fem::FieldCost::Energy};
  /// N_tr of the analytic limit; the result also reports its change from N_tr / 2.
  int truncation = 400;
  /// Gauss-Legendre points per cell of the error quadrature (cells: the finest mesh's
  /// elements, split at x0).
  int quadrature_points = 4;
  int profile_points = 401;  ///< uniform grid of the written profiles (x0 inserted)
  /// This run's own memory limit, bytes (> 0): it can lower beamlqr::allocation_limit()
  /// (core/allocation_budget.hpp), never raise it; +infinity, the default, leaves that alone.
  double memory_limit_bytes = std::numeric_limits<double>::infinity();

  /// Bytes the run needs at its peak: the structural LQR of the finest mesh (about 40 dense
  /// n x n matrices, n = 2 N_e) or the analytic mode table (error points x N_tr doubles).
  [[nodiscard]] double estimated_bytes() const;

  /// Non-empty lists, meshes strictly increasing in [2, kConvergenceMaxElements], positions
  /// in (0, 1), 1 <= truncation <= 10^6, 1 <= quadrature_points <= 20, profile_points >= 3,
  /// memory_limit_bytes > 0.
  /// @throws std::invalid_argument naming the first bad field and its value.
  /// @throws beamlqr::AllocationError (an invalid_argument) if estimated_bytes() exceeds the
  ///         smaller of memory_limit_bytes and beamlqr::allocation_limit(), naming the finest
  ///         mesh, the mode table and both sizes in GiB.
  void validate() const;
};

/// One mesh of one series.
struct KernelErrorSample {
  int elements = 0;
  double element_length = 0.0;    ///< h = 1 / N_e
  double max_error = 0.0;         ///< max over the quadrature points of |K_reg,h - K_reg|
  double l2_error = 0.0;          ///< (int |K_reg,h(x0, xi) - K_reg(x0, xi)|^2 dxi)^(1/2)
  double max_error_offset = 0.0;  ///< xi* - x0 at the largest error, in units of h
  /// The error that rounding alone leaves, eps (r S + sqrt(n) |w_inf| D_h(x0, x0)): the
  /// structural LQR's SVD of B L^-T (fem::stiffness_factor) is backward stable, so omega_1
  /// and the first mode's weight carry a relative error eps r, r = omega_max / omega_1, and
  /// the kernel moves by that times S = |h_1(x0)| max|h_1| (|gamma df/dgamma| + |q df/dq|) at
  /// mode 1; removing the delta part w_inf I from a gain block of n DOFs leaves a random-walk
  /// rounding of sqrt(n) eps w_inf times the discrete identity's scale.
  double rounding_level = 0.0;
  double fitted_delta_weight = 0.0;  ///< fem::FemFeedbackKernel::fitted_delta_weight
  double delta_weight_error = 0.0;   ///< |fitted - w_inf|
  bool in_fit = false;               ///< max_error > rounding_level: used by the order fits
};

/// One kernel (position or velocity), cost and diagonal point over every mesh.
struct KernelConvergenceSeries {
  fem::FieldCost cost = fem::FieldCost::L2;
  analytic::FeedbackKernel kernel = analytic::FeedbackKernel::Position;
  double x0 = 0.0;
  double delta_weight = 0.0;     ///< w_inf, exact; K_reg = K - w_inf delta
  double reference_scale = 0.0;  ///< max |K_reg(x0, .)| over the quadrature points
  /// max |K_reg at N_tr - K_reg at N_tr / 2|: the analytic limit's own convergence.
  double limit_change = 0.0;
  std::vector<KernelErrorSample> samples;  ///< in the order of spec.elements
  double max_error_order = 0.0;  ///< fem::fitted_convergence_order of max_error (NaN: < 2 in fit)
  double l2_error_order = 0.0;
  /// Over every mesh: the fitted weight's error, O(h^4), stays far above its rounding.
  double delta_weight_order = 0.0;
  Eigen::VectorXd profile_points;     ///< the uniform profile grid with x0 inserted
  Eigen::VectorXd reference_profile;  ///< K_reg(x0, profile points)
  Eigen::MatrixXd fem_profiles;       ///< K_reg,h(x0, profile points), one column per mesh
};

/// Seconds spent on one mesh (both costs), measured with the process CPU clock.
struct MeshTiming {
  int elements = 0;
  double lqr_seconds = 0.0;     ///< fem::consistent_cost + control::structural_lqr
  double kernel_seconds = 0.0;  ///< the kernels and their evaluation at every point
};

struct KernelConvergenceResult {
  KernelConvergenceSpec spec;
  std::vector<KernelConvergenceSeries> series;  ///< cost-major, then x0, then position/velocity
  std::vector<MeshTiming> timings;              ///< in the order of spec.elements
  double analytic_seconds = 0.0;                ///< every analytic limit
  double max_relative_residual = 0.0;           ///< worst structural LQR residual of the run
};

/// Runs the study: per cost and mesh one structural LQR (closed form: the control field and a
/// consistent cost decouple in the FEM modes), the kernels of both gain blocks, their regular
/// parts K_h - w_inf D_h at every quadrature point and profile point, and their errors.
/// @throws std::invalid_argument when spec.validate() does.
/// @throws beamlqr::NumericalError if an LQR or a factorization fails.
[[nodiscard]] KernelConvergenceResult run_kernel_convergence_study(
    const KernelConvergenceSpec& spec = {});

/// The analytic module's weighting of a consistent field cost with unit weights: L2 is the
/// state cost, Energy the energy cost.
[[nodiscard]] analytic::CostWeighting analytic_weighting(fem::FieldCost cost) noexcept;

}  // namespace beamlqr::studies
