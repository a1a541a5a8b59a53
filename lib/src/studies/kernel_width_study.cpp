#include "beamlqr/studies/kernel_width_study.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "beamlqr/analysis/kernel_profile_metrics.hpp"
#include "beamlqr/analytic/feedback_kernel_limit.hpp"
#include "beamlqr/analytic/green_function.hpp"
#include "beamlqr/core/allocation_budget.hpp"
#include "beamlqr/core/error.hpp"
#include "beamlqr/fem/feedback_kernel.hpp"
#include "beamlqr/fem/loads.hpp"
#include "kernel_study_support.hpp"
#include "proven_solution.hpp"

namespace beamlqr::studies {
namespace {

using detail::cpu_seconds;
using detail::exact_text;

using detail::kDenseMatricesAtPeak;
/// The tails are read as K ~ s^(-3/2) exp(-alpha s): a square-root branch point of the symbol.
constexpr double kBranchPointPower = 1.5;

KernelShape measure_shape(const Eigen::VectorXd& points, const Eigen::VectorXd& profile, double x0,
                          double rounding) {
  KernelShape shape;
  // The mass window of measure_kernel_profile is not used here; any radius in (0, 1) will do.
  const analysis::KernelProfileMetrics metrics =
      analysis::measure_kernel_profile(points, profile, x0, 0.05);
  shape.peak = metrics.peak;
  shape.fwhm = metrics.fwhm;
  const double clamp = std::min(x0, 1.0 - x0);
  const double s_max = kWidthClampMargin * clamp;
  const double s_min = std::min(kWidthTailStart * metrics.fwhm, s_max / 2.0);
  const double floor = std::max(kWidthTailFloor, rounding / std::abs(metrics.peak));
  shape.tail =
      analysis::fit_kernel_tail(points, profile, x0, s_min, s_max, kBranchPointPower, floor);
  return shape;
}

// N_tr of the smallest c, which sets the largest analytic table.
int largest_truncation(const KernelWidthSpec& spec) {
  double smallest = 1.0;
  for (const double c : spec.control_weights) smallest = std::min(smallest, c);
  return spec.control_weights.empty() ? 1 : KernelWidthSpec::truncation(smallest);
}

ByteCount width_peak(const KernelWidthSpec& spec) {
  const std::int64_t grid = std::int64_t{spec.grid_points} + 1;  // x0 may be inserted
  const std::int64_t dofs = 2 * std::int64_t{spec.fem_elements};
  const std::int64_t profiles = 2 * static_cast<std::int64_t>(spec.control_weights.size());
  return ByteCount::dense_matrix(grid, dofs) +
         larger(kDenseMatricesAtPeak * ByteCount::dense_matrix(dofs, dofs),
                ByteCount::dense_matrix(grid, largest_truncation(spec))) +
         ByteCount::dense_matrix(grid, profiles);
}

}  // namespace

int KernelWidthSpec::truncation(double control_weight) {
  return static_cast<int>(std::ceil(4.0 * std::pow(control_weight, -0.125))) + 40;
}

double KernelWidthSpec::estimated_bytes() const { return width_peak(*this).to_double(); }

void KernelWidthSpec::validate() const {
  const std::string where = "kernel width study: ";
  require(!control_weights.empty(), where + "the list of control weights c is empty");
  for (const double c : control_weights) {
    require(std::isfinite(c) && c > 0.0,
            where + "every control weight c must be finite and positive, got " + exact_text(c));
    require(truncation(c) <= 1'000'000,
            where + "c = " + exact_text(c) + " needs more than 10^6 modes (c >= 1e-42)");
  }
  require(std::isfinite(x0) && x0 > 0.0 && x0 < 1.0,
          where + "x0 must lie in (0, 1), got " + exact_text(x0));
  require(fem_elements >= 2 && fem_elements <= kConvergenceMaxElements,
          where + "the mesh needs 2.." + std::to_string(kConvergenceMaxElements) +
              " elements, got " + std::to_string(fem_elements));
  require(grid_points >= 3, where + "grid_points must be >= 3, got " + std::to_string(grid_points));
  const AllocationLimit limit =
      allocation_limit_at_most(memory_limit_bytes, where + "memory_limit_bytes");
  require_allocation(where + "the FEM basis and kernels on " + std::to_string(grid_points) +
                         " grid points of a " + std::to_string(fem_elements) +
                         "-element mesh, and the analytic mode table of N_tr = " +
                         std::to_string(largest_truncation(*this)) + " modes",
                     width_peak(*this), limit);
}

KernelWidthResult run_kernel_width_study(const KernelWidthSpec& spec) {
  spec.validate();
  KernelWidthResult result;
  result.spec = spec;
  const std::vector<double> grid = detail::grid_with_point(spec.grid_points, spec.x0);
  result.points = detail::as_vector(grid);
  const auto columns = static_cast<Eigen::Index>(spec.control_weights.size());
  result.analytic_profiles.resize(result.points.size(), columns);
  result.fem_profiles.resize(result.points.size(), columns);

  const fem::BeamModel model(fem::normalized_beam_parameters(spec.fem_elements));
  const Eigen::MatrixXd basis = fem::deflection_basis_matrix(model, grid);
  const Eigen::MatrixXd at_x0 = fem::deflection_basis_matrix(model, {spec.x0});
  // The modal basis does not depend on c: one eigenproblem for every weight.
  const double basis_start = cpu_seconds();
  const control::StructuralLqrFactorization factorization(detail::control_field_system(model));
  result.fem_seconds += cpu_seconds() - basis_start;

  for (Eigen::Index j = 0; j < columns; ++j) {
    const double c = spec.control_weights[static_cast<std::size_t>(j)];
    KernelWidthSample sample;
    sample.control_weight = c;
    sample.predicted = analytic::infinite_beam_kernel_scales(c);
    sample.truncation = KernelWidthSpec::truncation(c);

    const double analytic_start = cpu_seconds();
    result.analytic_profiles.col(j) =
        analytic::feedback_kernel_limit(analytic::FeedbackKernel::Position,
                                        analytic::CostWeighting::State, c, spec.x0, result.points,
                                        sample.truncation)
            .regular;
    const double rounding = 10.0 * std::sqrt(static_cast<double>(sample.truncation)) *
                            std::numeric_limits<double>::epsilon() / (2.0 * c) *
                            analytic::clamped_clamped_green_function(spec.x0, spec.x0);
    sample.analytic =
        measure_shape(result.points, result.analytic_profiles.col(j), spec.x0, rounding);
    const double fem_start = cpu_seconds();
    result.analytic_seconds += fem_start - analytic_start;

    const control::StructuralLqrResult lqr = factorization.solve(
        detail::control_field_cost(model, fem::FieldCost::L2, fem::FieldCostWeights{1.0, 1.0, c}));
    detail::require_proven(lqr.care, "kernel width study");
    const fem::FemFeedbackKernel kernel = fem::fem_feedback_kernel(model, lqr.displacement_gain);
    result.fem_profiles.col(j) = basis * (at_x0 * kernel.coefficients).transpose();
    sample.fem = measure_shape(result.points, result.fem_profiles.col(j), spec.x0, 0.0);
    result.fem_seconds += cpu_seconds() - fem_start;
    result.samples.push_back(sample);
  }
  return result;
}

}  // namespace beamlqr::studies
