#include "beamlqr/studies/kernel_convergence_study.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>

#include "beamlqr/analytic/feedback_kernel_limit.hpp"
#include "beamlqr/analytic/modes.hpp"
#include "beamlqr/analytic/spectrum.hpp"
#include "beamlqr/control/structural_lqr.hpp"
#include "beamlqr/core/allocation_budget.hpp"
#include "beamlqr/core/error.hpp"
#include "beamlqr/fem/beam_model.hpp"
#include "beamlqr/fem/convergence.hpp"
#include "beamlqr/fem/feedback_kernel.hpp"
#include "beamlqr/fem/loads.hpp"
#include "gauss_legendre.hpp"
#include "kernel_study_support.hpp"

namespace beamlqr::studies {
namespace {

using detail::as_vector;
using detail::cpu_seconds;
using detail::exact_text;

constexpr double kEpsilon = std::numeric_limits<double>::epsilon();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr int kMaxTruncation = 1'000'000;
using detail::kDenseMatricesAtPeak;

constexpr std::array<analytic::FeedbackKernel, 2> kKernels = {analytic::FeedbackKernel::Position,
                                                              analytic::FeedbackKernel::Velocity};

// The error quadrature: cells are the finest mesh's elements, the one holding x0 split there;
// `points` lists every cell end and the Gauss points, ascending, `weights` the Gauss weights
// (0 at cell ends, which only enter the maximum).
struct ErrorQuadrature {
  std::vector<double> points;
  Eigen::VectorXd weights;
};

ErrorQuadrature error_quadrature(int elements, double x0, int order) {
  const std::vector<double> ends = detail::grid_with_point(elements + 1, x0);
  const GaussLegendreRule rule = gauss_legendre_rule(order);
  ErrorQuadrature q;
  std::vector<double> weights;
  for (std::size_t c = 0; c + 1 < ends.size(); ++c) {
    const double a = ends[c];
    const double half = (ends[c + 1] - a) / 2.0;
    q.points.push_back(a);
    weights.push_back(0.0);
    for (Eigen::Index g = 0; g < rule.nodes.size(); ++g) {
      q.points.push_back(a + half * (rule.nodes(g) + 1.0));
      weights.push_back(half * rule.weights(g));
    }
  }
  q.points.push_back(1.0);
  weights.push_back(0.0);
  q.weights =
      Eigen::Map<const Eigen::VectorXd>(weights.data(), static_cast<Eigen::Index>(weights.size()));
  return q;
}

// The order p of error ~ C h^p over the samples marked in_fit (every sample when
// `all_samples`); NaN with fewer than two.
double fitted_order(const std::vector<KernelErrorSample>& samples, double KernelErrorSample::*error,
                    bool all_samples = false) {
  std::vector<double> lengths;
  std::vector<double> errors;
  for (const KernelErrorSample& s : samples)
    if ((all_samples || s.in_fit) && s.*error > 0.0) {
      lengths.push_back(s.element_length);
      errors.push_back(s.*error);
    }
  if (lengths.size() < 2) return kNaN;
  return fem::fitted_convergence_order(lengths, errors);
}

// One series' analytic side: the limit at the quadrature and profile points.
struct Reference {
  ErrorQuadrature quadrature;
  Eigen::VectorXd at_quadrature;
  Eigen::VectorXd at_profile;
  double delta_weight = 0.0;
  double limit_change = 0.0;
};

Reference analytic_reference(const KernelConvergenceSpec& spec, fem::FieldCost cost,
                             analytic::FeedbackKernel kernel, double x0,
                             const std::vector<double>& profile) {
  Reference ref;
  ref.quadrature = error_quadrature(spec.elements.back(), x0, spec.quadrature_points);
  const Eigen::VectorXd points = as_vector(ref.quadrature.points);
  const analytic::CostWeighting weighting = analytic_weighting(cost);
  const analytic::FeedbackKernelLimit limit =
      analytic::feedback_kernel_limit(kernel, weighting, 1.0, x0, points, spec.truncation);
  const analytic::FeedbackKernelLimit half = analytic::feedback_kernel_limit(
      kernel, weighting, 1.0, x0, points, std::max(1, spec.truncation / 2));
  ref.at_quadrature = limit.regular;
  ref.delta_weight = limit.delta_weight;
  ref.limit_change = (limit.regular - half.regular).cwiseAbs().maxCoeff();
  ref.at_profile = analytic::feedback_kernel_limit(kernel, weighting, 1.0, x0, as_vector(profile),
                                                   spec.truncation)
                       .regular;
  return ref;
}

// |h_1(x0)| max|h_1| (|gamma dw/dgamma| + |q dw/dq|) for the first mode's gain w(gamma, q)
// (position p12 = q / (hypot(gamma, sqrt q) + gamma), velocity sqrt(1 + 2 p12); q = 1 for L2,
// gamma for energy), by central differences of relative step 1e-6.
double first_mode_sensitivity(fem::FieldCost cost, analytic::FeedbackKernel kernel, double x0) {
  const double k1 = analytic::clamped_clamped_root(1);
  const double gamma = std::pow(k1, 4);
  const double q = cost == fem::FieldCost::L2 ? 1.0 : gamma;
  const auto gain = [kernel](double g, double qq) {
    const double p12 = qq / (std::hypot(g, std::sqrt(qq)) + g);
    return kernel == analytic::FeedbackKernel::Position ? p12 : std::sqrt(1.0 + 2.0 * p12);
  };
  const double step = 1e-6;
  const double d_gamma = (gain(gamma * (1 + step), q) - gain(gamma * (1 - step), q)) / (2 * step);
  const double d_q = (gain(gamma, q * (1 + step)) - gain(gamma, q * (1 - step))) / (2 * step);
  const analytic::ClampedClampedMode mode(1);
  return std::abs(mode.value(x0)) * std::abs(mode.value(0.5))  // h_1 peaks at 1/2
         * (std::abs(d_gamma) + std::abs(d_q));
}

// The two peaks of the run, which are never alive together.
struct ConvergencePeaks {
  std::int64_t finest = 0;  // elements of the finest mesh
  std::int64_t points = 0;  // of the larger analytic table
  ByteCount lqr, table;
};

ConvergencePeaks convergence_peaks(const KernelConvergenceSpec& spec) {
  ConvergencePeaks peaks;
  peaks.finest = spec.elements.empty() ? 0 : std::max(spec.elements.back(), 0);
  const std::int64_t dofs = 2 * peaks.finest;
  peaks.lqr = kDenseMatricesAtPeak * ByteCount::dense_matrix(dofs, dofs);
  // The error quadrature's points (cell ends and Gauss points) or the profile grid with x0.
  const std::int64_t error_points = peaks.finest * (std::max(spec.quadrature_points, 0) + 1) + 2;
  peaks.points = std::max<std::int64_t>(error_points, std::int64_t{spec.profile_points} + 1);
  peaks.table = ByteCount::dense_matrix(peaks.points, std::max(spec.truncation, 1));
  return peaks;
}

}  // namespace

analytic::CostWeighting analytic_weighting(fem::FieldCost cost) noexcept {
  return cost == fem::FieldCost::L2 ? analytic::CostWeighting::State
                                    : analytic::CostWeighting::Energy;
}

double KernelConvergenceSpec::estimated_bytes() const {
  const ConvergencePeaks peaks = convergence_peaks(*this);
  return larger(peaks.lqr, peaks.table).to_double();
}

void KernelConvergenceSpec::validate() const {
  const std::string where = "kernel convergence study: ";
  require(!elements.empty(), where + "the list of meshes is empty");
  for (std::size_t i = 0; i < elements.size(); ++i) {
    require(elements[i] >= 2 && elements[i] <= kConvergenceMaxElements,
            where + "every mesh needs 2.." + std::to_string(kConvergenceMaxElements) +
                " elements, got " + std::to_string(elements[i]));
    if (i > 0)
      require(elements[i] > elements[i - 1],
              where + "the meshes must be strictly increasing, got " +
                  std::to_string(elements[i - 1]) + " before " + std::to_string(elements[i]));
  }
  require(!positions.empty(), where + "the list of positions x0 is empty");
  for (const double x0 : positions)
    require(std::isfinite(x0) && x0 > 0.0 && x0 < 1.0,
            where + "every position x0 must lie in (0, 1), got " + exact_text(x0));
  require(!costs.empty(), where + "the list of costs is empty");
  require(truncation >= 1 && truncation <= kMaxTruncation,
          where + "the truncation N_tr must be in 1..10^6, got " + std::to_string(truncation));
  require(quadrature_points >= 1 && quadrature_points <= 20,
          where + "quadrature_points must be in 1..20, got " + std::to_string(quadrature_points));
  require(profile_points >= 3,
          where + "profile_points must be >= 3, got " + std::to_string(profile_points));
  const AllocationLimit limit =
      allocation_limit_at_most(memory_limit_bytes, where + "memory_limit_bytes");
  const ConvergencePeaks peaks = convergence_peaks(*this);
  require_allocation(where + "the structural LQR of the finest mesh, " +
                         std::to_string(peaks.finest) + " elements (" +
                         std::to_string(kDenseMatricesAtPeak) + " dense matrices of " +
                         std::to_string(2 * peaks.finest) + " DOFs), or the mode table of " +
                         std::to_string(peaks.points) +
                         " points x N_tr = " + std::to_string(truncation) + " modes",
                     larger(peaks.lqr, peaks.table), limit);
}

KernelConvergenceResult run_kernel_convergence_study(const KernelConvergenceSpec& spec) {
  spec.validate();
  KernelConvergenceResult result;
  result.spec = spec;

  // Analytic references, one per (cost, x0, kernel), in the order of result.series.
  const double analytic_start = cpu_seconds();
  std::vector<std::vector<double>> profiles;
  for (const double x0 : spec.positions)
    profiles.push_back(detail::grid_with_point(spec.profile_points, x0));
  std::vector<Reference> references;
  for (const fem::FieldCost cost : spec.costs)
    for (std::size_t p = 0; p < spec.positions.size(); ++p)
      for (const analytic::FeedbackKernel kernel : kKernels) {
        references.push_back(
            analytic_reference(spec, cost, kernel, spec.positions[p], profiles[p]));
        KernelConvergenceSeries series;
        series.cost = cost;
        series.kernel = kernel;
        series.x0 = spec.positions[p];
        series.delta_weight = references.back().delta_weight;
        series.reference_scale = references.back().at_quadrature.cwiseAbs().maxCoeff();
        series.limit_change = references.back().limit_change;
        series.profile_points = as_vector(profiles[p]);
        series.reference_profile = references.back().at_profile;
        series.fem_profiles.resize(series.reference_profile.size(),
                                   static_cast<Eigen::Index>(spec.elements.size()));
        result.series.push_back(std::move(series));
      }
  result.analytic_seconds = cpu_seconds() - analytic_start;

  for (std::size_t m = 0; m < spec.elements.size(); ++m) {
    const int elements = spec.elements[m];
    MeshTiming timing;
    timing.elements = elements;
    const fem::BeamModel model(fem::normalized_beam_parameters(elements));
    // D_h(x0, x0) for every x0: the scale of the delta part that F - w_inf I removes.
    const Eigen::MatrixXd identity = fem::discrete_identity_coefficients(model);
    const auto identity_at_x0 = [&](std::size_t p) {
      const Eigen::MatrixXd psi = fem::deflection_basis_matrix(model, {spec.positions[p]});
      return (psi * identity * psi.transpose())(0, 0);
    };
    std::size_t index = 0;
    for (const fem::FieldCost cost : spec.costs) {
      const double lqr_start = cpu_seconds();
      const control::StructuralLqrResult lqr =
          detail::control_field_lqr(model, cost, fem::FieldCostWeights{});
      result.max_relative_residual =
          std::max(result.max_relative_residual, lqr.care.relative_residual);
      const double kernel_start = cpu_seconds();
      timing.lqr_seconds += kernel_start - lqr_start;

      const std::array<const Eigen::MatrixXd*, 2> gains = {&lqr.displacement_gain,
                                                           &lqr.velocity_gain};
      for (std::size_t p = 0; p < spec.positions.size(); ++p) {
        const double x0 = spec.positions[p];
        const Eigen::MatrixXd at_x0 = fem::deflection_basis_matrix(model, {x0});
        for (std::size_t k = 0; k < kKernels.size(); ++k, ++index) {
          KernelConvergenceSeries& series = result.series[index];
          const Reference& ref = references[index];
          // K_reg,h(x0, .) = psi(x0)^T rho A (F - w_inf I) M^-1 psi(.)
          const Eigen::RowVectorXd row =
              at_x0 * fem::regular_kernel_coefficients(model, *gains[k], series.delta_weight);
          const Eigen::VectorXd values =
              fem::deflection_basis_matrix(model, ref.quadrature.points) * row.transpose();
          series.fem_profiles.col(static_cast<Eigen::Index>(m)) =
              fem::deflection_basis_matrix(model, profiles[p]) * row.transpose();

          KernelErrorSample sample;
          sample.elements = elements;
          sample.element_length = 1.0 / elements;
          const Eigen::VectorXd error = values - ref.at_quadrature;
          Eigen::Index worst = 0;
          sample.max_error = error.cwiseAbs().maxCoeff(&worst);
          sample.l2_error = std::sqrt(ref.quadrature.weights.dot(error.cwiseAbs2()));
          sample.max_error_offset =
              (ref.quadrature.points[static_cast<std::size_t>(worst)] - x0) * elements;
          sample.rounding_level =
              kEpsilon * (lqr.frequencies.maxCoeff() / lqr.frequencies(0) *
                              first_mode_sensitivity(cost, kKernels[k], x0) +
                          std::sqrt(static_cast<double>(model.free_dofs())) *
                              std::abs(series.delta_weight) * identity_at_x0(p));
          sample.in_fit = sample.max_error > sample.rounding_level;
          sample.fitted_delta_weight =
              fem::fem_feedback_kernel(model, *gains[k]).fitted_delta_weight;
          sample.delta_weight_error = std::abs(sample.fitted_delta_weight - series.delta_weight);
          series.samples.push_back(sample);
        }
      }
      timing.kernel_seconds += cpu_seconds() - kernel_start;
    }
    result.timings.push_back(timing);
  }

  for (KernelConvergenceSeries& series : result.series) {
    series.max_error_order = fitted_order(series.samples, &KernelErrorSample::max_error);
    series.l2_error_order = fitted_order(series.samples, &KernelErrorSample::l2_error);
    series.delta_weight_order =
        fitted_order(series.samples, &KernelErrorSample::delta_weight_error, true);
  }
  return result;
}

}  // namespace beamlqr::studies
