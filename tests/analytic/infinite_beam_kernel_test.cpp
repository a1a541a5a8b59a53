// The infinite beam's position kernel: closed forms of its moments and its predicted tails.
#include "beamlqr/analytic/infinite_beam_kernel.hpp"

#include <Eigen/Core>
#include <boost/math/special_functions/gamma.hpp>
#include <catch2/catch.hpp>
#include <cmath>

#include "beamlqr/analysis/kernel_tail.hpp"

using namespace beamlqr::analytic;

namespace {

// int_{-inf}^{inf} sigma^p kappa(sigma) d sigma by the trapezoidal rule of step 0.01 on [0, 90]
// (|kappa| < 1e-15 beyond). kappa is even and smooth, so the rule's error is its aliasing
// (Poisson summation): 2 sum_m d^p g(2 pi m / step), about 2 g(628) = 6e-12 for p = 0.
constexpr double kStep = 0.01;

double moment(int power) {
  const double step = kStep;
  double sum = 0.0;
  for (int i = 1; i * step <= 90.0; ++i)
    sum += std::pow(i * step, power) * universal_position_kernel(i * step);
  const double at_zero = power == 0 ? universal_position_kernel(0.0) : 0.0;
  return 2.0 * step * (sum + at_zero / 2.0);
}

}  // namespace

TEST_CASE("kappa(0) has its closed form and the quadrature agrees with it", "[analytic]") {
  const double exact =
      boost::math::tgamma(0.125) * boost::math::tgamma(0.375) / (10 * std::pow(M_PI, 1.5));
  CHECK(universal_position_kernel(0.0) == Approx(exact).epsilon(1e-15));
  // kappa is smooth and even: kappa(1e-6) = kappa(0) + O(1e-12); the quadrature resolves it.
  CHECK(universal_position_kernel(1e-6) == Approx(exact).epsilon(1e-11));
  CHECK(universal_position_kernel(-0.7) == universal_position_kernel(0.7));
}

TEST_CASE("kappa's moments are the symbol's Taylor coefficients", "[analytic]") {
  // g(t) = sqrt(t^8 + 1) - t^4 = 1 - t^4 + t^8/2 + ...: int kappa = g(0) = 1, and the second
  // moment -g''(0) = 0 (the kernel changes sign). Aliasing 6e-12 (above) plus 1e-14 per
  // evaluation times the 9000 evaluations and the weight sigma^2 <= 8100 of the second moment.
  CHECK(moment(0) == Approx(1.0).epsilon(2e-11));
  CHECK(std::abs(moment(2)) < 9000 * kStep * 8100 * 1e-14 * 2);
}

TEST_CASE("kappa's tail decays at sin(pi/8) and oscillates at cos(pi/8)", "[analytic]") {
  // The branch points exp(+-i pi/8) of g: kappa ~ sigma^(-3/2) exp(-sin(pi/8) sigma)
  // cos(cos(pi/8) sigma + phase). Fitted on sigma in [10, 60] (down to 1e-12 of the peak).
  const int n = 6001;
  Eigen::VectorXd points = Eigen::VectorXd::LinSpaced(n, 0.0, 60.0);
  Eigen::VectorXd values(n);
  for (int i = 0; i < n; ++i) values(i) = universal_position_kernel(points(i));
  const beamlqr::analysis::KernelTail tail =
      beamlqr::analysis::fit_kernel_tail(points, values, 0.0, 10.0, 60.0, 1.5, 1e-12);
  REQUIRE(tail.extrema >= 5);
  // The s^(-3/2) law holds up to O(1/sigma) corrections: 1% at sigma >= 10.
  CHECK(tail.decay_rate == Approx(std::sin(M_PI / 8)).epsilon(0.01));
  CHECK(tail.wavenumber == Approx(std::cos(M_PI / 8)).epsilon(0.01));
}

TEST_CASE("the scales follow lambda = c^(-1/8)", "[analytic]") {
  const InfiniteBeamKernelScales unit = infinite_beam_kernel_scales(1.0);
  CHECK(unit.lambda == 1.0);
  CHECK(unit.peak == universal_position_kernel(0.0));
  // kappa(W/2) = kappa(0)/2 at the full width at half maximum.
  CHECK(universal_position_kernel(unit.fwhm / 2) == Approx(unit.peak / 2).epsilon(1e-12));
  const InfiniteBeamKernelScales small = infinite_beam_kernel_scales(1e-16);
  CHECK(small.lambda == Approx(100.0).epsilon(1e-15));
  CHECK(small.fwhm == Approx(unit.fwhm / 100).epsilon(1e-14));
  CHECK(small.decay_rate == Approx(100 * std::sin(M_PI / 8)).epsilon(1e-14));
  CHECK(infinite_beam_position_kernel(0.01, 1e-16) ==
        Approx(1e10 * universal_position_kernel(1.0)).epsilon(1e-13));
  CHECK_THROWS_WITH(infinite_beam_kernel_scales(0.0), Catch::Contains("finite and positive"));
  CHECK_THROWS_WITH(infinite_beam_kernel_scales(INFINITY), Catch::Contains("finite and positive"));
  CHECK_THROWS_WITH(universal_position_kernel(INFINITY), Catch::Contains("finite"));
}
