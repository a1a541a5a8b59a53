#include "beamlqr/studies/kernel_study.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <stdexcept>
#include <string>

#include "beamlqr/analytic/green_function.hpp"
#include "beamlqr/analytic/spectrum.hpp"
#include "beamlqr/core/allocation_budget.hpp"
#include "beamlqr/core/error.hpp"

namespace beamlqr::studies {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Shortest round-trip text of a double, for the messages.
std::string to_text(double value) {
  char buffer[32];
  const std::to_chars_result end = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, end.ptr);
}

// The uniform grid i / (grid - 1) with x0 inserted when it is not a node.
Eigen::VectorXd grid_with_point(int grid, double x0) {
  std::vector<double> points;
  for (int i = 0; i < grid; ++i) points.push_back(static_cast<double>(i) / (grid - 1));
  if (std::find(points.begin(), points.end(), x0) == points.end())
    points.insert(std::upper_bound(points.begin(), points.end(), x0), x0);
  return Eigen::Map<const Eigen::VectorXd>(points.data(), static_cast<Eigen::Index>(points.size()));
}

double max_abs_beyond(const Eigen::VectorXd& points, const Eigen::VectorXd& values, double x0,
                      double distance) {
  double largest = 0.0;
  for (Eigen::Index i = 0; i < points.size(); ++i)
    if (std::abs(points(i) - x0) > distance) largest = std::max(largest, std::abs(values(i)));
  return largest;
}

ByteCount kernel_study_peak(const KernelStudySpec& spec) {
  const std::int64_t points = std::int64_t{spec.grid_points} + 1;  // x0 may be inserted
  const std::int64_t max_ntr =
      spec.truncation_orders.empty()
          ? 0
          : *std::max_element(spec.truncation_orders.begin(), spec.truncation_orders.end());
  const auto kernels = static_cast<std::uint64_t>(kKernelStudyKernels.size());
  // Per x0 and N_tr: each kernel's profile and regular part; per x0: G and the points.
  const std::uint64_t profiles_per_x0 = 2 * kernels * spec.truncation_orders.size() + 2;
  // The weights (full and regular, per kernel) and the roots each computes, the table's row at
  // x0 and the profile's temporaries.
  const std::int64_t modal_vectors = 3 * static_cast<std::int64_t>(kernels) + 2;
  return ByteCount::dense_matrix(points, std::max<std::int64_t>(max_ntr, 0)) +
         ByteCount::doubles(points) * spec.diagonal_points.size() * profiles_per_x0 +
         ByteCount::doubles(modal_vectors * std::max<std::int64_t>(max_ntr, 0) + points);
}

}  // namespace

double KernelStudySpec::estimated_bytes() const { return kernel_study_peak(*this).to_double(); }

void KernelStudySpec::validate() const {
  require(!truncation_orders.empty(), "KernelStudySpec: truncation_orders (N_tr) is empty");
  for (const int ntr : truncation_orders)
    require(ntr >= 1 && ntr <= kKernelMaxTruncation,
            "KernelStudySpec: truncation_orders (N_tr) = " + std::to_string(ntr) +
                " outside 1..10^6, the range in which the modes are validated");
  require(!diagonal_points.empty(), "KernelStudySpec: diagonal_points (x0) is empty");
  for (std::size_t i = 0; i < diagonal_points.size(); ++i) {
    const double x0 = diagonal_points[i];
    require(x0 > 0.0 && x0 < 1.0,
            "KernelStudySpec: diagonal_points (x0) = " + to_text(x0) + " outside (0, 1)");
    // Each point names its own profile file.
    require(std::find(diagonal_points.begin(), diagonal_points.begin() + i, x0) ==
                diagonal_points.begin() + i,
            "KernelStudySpec: diagonal_points (x0) = " + to_text(x0) + " is given twice");
  }
  require(grid_points >= 3,
          "KernelStudySpec: grid_points = " + std::to_string(grid_points) + ", need at least 3");
  const int max_ntr = *std::max_element(truncation_orders.begin(), truncation_orders.end());
  require_allocation("KernelStudySpec: the mode tables of grid_points x max truncation_orders = " +
                         std::to_string(grid_points) + " x " + std::to_string(max_ntr) +
                         " and the profiles of " + std::to_string(diagonal_points.size()) +
                         " x0 and " + std::to_string(truncation_orders.size()) + " N_tr",
                     kernel_study_peak(*this));
}

const KernelMeasurement& KernelTruncation::of(analytic::FeedbackKernel kernel) const {
  for (const KernelMeasurement& measurement : kernels)
    if (measurement.kernel == kernel) return measurement;
  throw std::invalid_argument(std::string("KernelTruncation::of: kernel '") +
                              analytic::to_string(kernel) + "' is not measured by the study");
}

KernelStudyResult run_kernel_study(const KernelStudySpec& spec) {
  spec.validate();
  KernelStudyResult result;
  result.spec = spec;
  result.grid_spacing = 1.0 / (spec.grid_points - 1);
  const int max_ntr =
      *std::max_element(spec.truncation_orders.begin(), spec.truncation_orders.end());

  std::array<analytic::ModalKernelWeights, kKernelStudyKernels.size()> weights;
  for (std::size_t k = 0; k < kKernelStudyKernels.size(); ++k)
    weights[k] = analytic::feedback_kernel_weights(kKernelStudyKernels[k], max_ntr, spec.cost);

  for (const double x0 : spec.diagonal_points) {
    KernelProfiles profiles;
    profiles.x0 = x0;
    profiles.points = grid_with_point(spec.grid_points, x0);
    const Eigen::VectorXd& points = profiles.points;
    profiles.diagonal_index =
        std::find(points.data(), points.data() + points.size(), x0) - points.data();
    const Eigen::MatrixXd table = analytic::clamped_clamped_mode_table(points, max_ntr);
    profiles.green.resize(points.size());
    for (Eigen::Index i = 0; i < points.size(); ++i)
      profiles.green(i) = analytic::clamped_clamped_green_function(x0, points(i));
    const double green_max = profiles.green.cwiseAbs().maxCoeff();

    for (const int ntr : spec.truncation_orders) {
      KernelTruncation truncation;
      truncation.truncation_order = ntr;
      truncation.shortest_half_wavelength = kPi / analytic::clamped_clamped_root(ntr);
      const Eigen::MatrixXd row = table.row(profiles.diagonal_index).head(ntr);
      for (std::size_t k = 0; k < kKernelStudyKernels.size(); ++k) {
        KernelMeasurement& m = truncation.kernels[k];
        m.kernel = kKernelStudyKernels[k];
        // K(x0, xi) = sum_n w_n h_n(x0) h_n(xi) (eq. 30), K_reg with r_n = w_n - w_inf.
        m.profile =
            analytic::modal_kernel_matrix(row, table.leftCols(ntr), weights[k].weights.head(ntr))
                .transpose();
        m.regular_profile = analytic::modal_kernel_matrix(row, table.leftCols(ntr),
                                                          weights[k].regular_weights.head(ntr))
                                .transpose();
        m.metrics = analysis::measure_kernel_profile(points, m.profile, x0, kKernelMassRadius);
        m.delta_weight = weights[k].delta_weight;
        m.green_coefficient = weights[k].green_coefficient;
        m.regular_max = m.regular_profile.cwiseAbs().maxCoeff();
        m.regular_max_beyond_mass_radius =
            max_abs_beyond(points, m.regular_profile, x0, kKernelMassRadius);
        m.regular_max_beyond_far_distance =
            max_abs_beyond(points, m.regular_profile, x0, kKernelFarDistance);
        m.regular_green_distance =
            (m.regular_profile - m.green_coefficient * profiles.green).cwiseAbs().maxCoeff();
        m.green_scale = std::abs(m.green_coefficient) * green_max;
      }
      profiles.truncations.push_back(std::move(truncation));
    }
    result.profiles.push_back(std::move(profiles));
  }
  return result;
}

}  // namespace beamlqr::studies
