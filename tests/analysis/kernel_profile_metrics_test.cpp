// Localization metrics of kernel profiles.
//
// References: closed forms of piecewise-linear and sinc profiles: a hat of half width w has
// FWHM w, main lobe 2w and mass fraction 1 - (1 - r/w)^2 inside |xi - x0| <= r; the first
// side lobe of sin(pi t)/(pi t) is 0.2172336 of its peak (at t = 1.4303, the root of
// tan(pi t) = pi t), and beyond |t| > T its largest value lies in [1/(pi (T + 1)), 1/(pi T)].
#include "beamlqr/analysis/kernel_profile_metrics.hpp"

#include <Eigen/Core>
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace {
using beamlqr::analysis::integrate_abs_piecewise_linear;
using beamlqr::analysis::KernelProfileMetrics;
using beamlqr::analysis::measure_kernel_profile;

constexpr double kEps = std::numeric_limits<double>::epsilon();
constexpr double kPi = 3.14159265358979323846;
// Sums of <= 10^4 terms of size <= 1 and one interpolation per crossing: 1e4 eps covers it.
constexpr double kSumTol = 1e4 * kEps;

Eigen::VectorXd uniform_grid(int size) { return Eigen::VectorXd::LinSpaced(size, 0, 1); }
}  // namespace

TEST_CASE("integral of |f| is exact for piecewise-linear f with sign changes", "[analysis]") {
  const Eigen::VectorXd grid = uniform_grid(11);
  const Eigen::VectorXd values = grid.array() - 0.33;  // zero inside the cell [0.3, 0.4]
  const double exact = 0.5 * 0.33 * 0.33 + 0.5 * 0.67 * 0.67;
  CHECK(std::abs(integrate_abs_piecewise_linear(grid, values, 0, 1) - exact) <= kSumTol);
  // A sub-interval with both ends inside cells: int_0.25^0.55 |x - 0.33|.
  const double partial = 0.5 * 0.08 * 0.08 + 0.5 * 0.22 * 0.22;
  CHECK(std::abs(integrate_abs_piecewise_linear(grid, values, 0.25, 0.55) - partial) <= kSumTol);
  // Clipped to the grid, empty when reversed.
  CHECK(std::abs(integrate_abs_piecewise_linear(grid, values, -1, 2) - exact) <= kSumTol);
  CHECK(integrate_abs_piecewise_linear(grid, values, 0.6, 0.4) == 0);
}

TEST_CASE("a hat profile has the closed-form metrics", "[analysis]") {
  const Eigen::VectorXd grid = uniform_grid(1001);
  const double x0 = 0.4, half_width = 0.1;
  const Eigen::VectorXd hat = (1 - (grid.array() - x0).abs() / half_width).max(0.0).matrix() * 3.0;
  const KernelProfileMetrics m = measure_kernel_profile(grid, hat, x0, 0.05);
  CHECK(std::abs(m.peak - 3) <= kSumTol);
  CHECK(m.peak_offset == 0);
  CHECK(std::abs(m.fwhm - half_width) <= kSumTol);
  CHECK(std::abs(m.main_lobe_width - 2 * half_width) <= 0.001 + kSumTol);  // grid spacing
  CHECK(std::abs(m.mass_fraction - (1 - 0.25)) <= kSumTol);
  CHECK(m.side_lobe_ratio == 0);
  CHECK(std::abs(m.far_ratio - 0.5) <= 0.01 + kSumTol);  // largest value just beyond r = 0.05
}

TEST_CASE("a sinc profile keeps its first side lobe while its far tail falls like 1/N",
          "[analysis]") {
  const Eigen::VectorXd grid = uniform_grid(20001);
  const double x0 = 0.5;
  for (const double bandwidth : {40.0, 160.0}) {
    Eigen::VectorXd sinc(grid.size());
    for (Eigen::Index i = 0; i < grid.size(); ++i) {
      const double t = bandwidth * (grid(i) - x0);
      sinc(i) = t == 0 ? bandwidth : std::sin(kPi * t) / (kPi * (grid(i) - x0));
    }
    const KernelProfileMetrics m = measure_kernel_profile(grid, sinc, x0, 0.05);
    CAPTURE(bandwidth);
    // Sampling error of the side lobe maximum: spacing 5e-5 in x is 0.008 in t at N = 160,
    // a relative error below (0.008)^2 * pi^2 / 2 < 4e-4.
    CHECK(std::abs(m.side_lobe_ratio - 0.2172336) <= 4e-4);
    // The main lobe is |t| < 1 and the half maximum is at t = +-0.60335 (sin(pi t) = pi t / 2).
    CHECK(std::abs(m.main_lobe_width - 2 / bandwidth) <= 1e-6);
    CHECK(std::abs(m.fwhm - 2 * 0.6033545 / bandwidth) <= 2e-5 / bandwidth * 60);
    CHECK(m.far_ratio <= 1 / (kPi * bandwidth * 0.05));
    // [T, T + 1] (T = 0.05 N) contains a half-integer t where |sin(pi t)| = 1.
    CHECK(m.far_ratio >= 1 / (kPi * (bandwidth * 0.05 + 1)));
  }
}

TEST_CASE("a profile largest away from x0 reports the offset", "[analysis]") {
  const Eigen::VectorXd grid = uniform_grid(101);
  const Eigen::VectorXd ramp = grid.array() + 0.1;  // largest at xi = 1
  const KernelProfileMetrics m = measure_kernel_profile(grid, ramp, 0.2, 0.05);
  CHECK(std::abs(m.peak_offset - 0.8) <= kSumTol);
  // K >= 0.15 on [0.05, 1]: the half-maximum interval is clipped at the right end.
  CHECK(std::abs(m.fwhm - 0.95) <= kSumTol);
  CHECK(std::abs(m.main_lobe_width - 1) <= kSumTol);
}

TEST_CASE("profile metrics reject bad input", "[analysis]") {
  const Eigen::VectorXd grid = uniform_grid(11);
  const Eigen::VectorXd ones = Eigen::VectorXd::Ones(11);
  CHECK_THROWS_AS(measure_kernel_profile(grid.head(2), ones.head(2), 0, 0.05),
                  std::invalid_argument);
  CHECK_THROWS_AS(measure_kernel_profile(grid, ones.head(10), 0.5, 0.05), std::invalid_argument);
  CHECK_THROWS_AS(measure_kernel_profile(grid, ones, 0.55, 0.05), std::invalid_argument);
  CHECK_THROWS_AS(measure_kernel_profile(grid, ones, 1.5, 0.05), std::invalid_argument);
  CHECK_THROWS_AS(measure_kernel_profile(grid, ones, 0.5, 0), std::invalid_argument);
  CHECK_THROWS_AS(measure_kernel_profile(grid, -ones, 0.5, 0.05), std::invalid_argument);
  Eigen::VectorXd unsorted = grid;
  unsorted(3) = unsorted(2);
  CHECK_THROWS_AS(measure_kernel_profile(unsorted, ones, 0.5, 0.05), std::invalid_argument);
  Eigen::VectorXd not_finite = ones;
  not_finite(4) = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_AS(measure_kernel_profile(grid, not_finite, 0.5, 0.05), std::invalid_argument);
}
