// Spectra of the cantilever (cos k cosh k = -1) and of the pinned-pinned beam (k = n pi).
//
// Reference values: k_1..k_20 of the cantilever recomputed here in 50-digit arithmetic from
// the textbook form cos k cosh k + 1 (reference_roots.hpp); k_1 = 1.8751040687119611664 is
// also the standard tabulated value (e.g. Blevins 1979, Formulas for Natural Frequency,
// table 8-1).
#include "beamlqr/analytic/beam_spectra.hpp"

#include <boost/math/constants/constants.hpp>
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "analytic/reference_roots.hpp"

namespace {
using beamlqr::analytic::clamped_free_root;
using beamlqr::analytic::pinned_pinned_root;
using beamlqr::test::Quad50;

constexpr double kEps = std::numeric_limits<double>::epsilon();
// Half an ulp for a correctly rounded root, plus the rounding of (n - 1/2) pi and the sum.
constexpr double kRootRelTol = 2 * kEps;

// The cantilever's k_n lies within pi/4 of (n - 1/2) pi.
double reference_cantilever_root(int n) {
  return static_cast<double>(beamlqr::test::reference_beam_root(-1, n - Quad50(0.5)));
}
}  // namespace

TEST_CASE("cantilever roots match the tabulated and 50-digit values", "[analytic]") {
  CHECK(clamped_free_root(1) == Approx(1.8751040687119611664).epsilon(kRootRelTol));
  for (int n = 1; n <= 20; ++n) {
    CAPTURE(n);
    const double reference = reference_cantilever_root(n);
    CHECK(clamped_free_root(n) == Approx(reference).epsilon(kRootRelTol));
  }
}

TEST_CASE("cantilever roots approach (n - 1/2) pi and stay finite for huge n", "[analytic]") {
  const double pi = boost::math::constants::pi<double>();
  // k_n - (n - 1/2) pi ~ (-1)^(n+1) 2 e^{-k_n}: below 1e-40 from n = 30 on.
  CHECK(clamped_free_root(30) == Approx(29.5 * pi).epsilon(kRootRelTol));
  CHECK(clamped_free_root(1'000'000) == Approx((1'000'000 - 0.5) * pi).epsilon(kRootRelTol));
  for (int n = 1; n < 40; ++n) CHECK(clamped_free_root(n + 1) > clamped_free_root(n));
}

TEST_CASE("pinned-pinned roots are n pi", "[analytic]") {
  CHECK(pinned_pinned_root(1) == boost::math::constants::pi<double>());
  CHECK(pinned_pinned_root(7) == 7 * boost::math::constants::pi<double>());
}

TEST_CASE("beam spectra reject n < 1", "[analytic]") {
  CHECK_THROWS_AS(clamped_free_root(0), std::invalid_argument);
  CHECK_THROWS_AS(clamped_free_root(-3), std::invalid_argument);
  CHECK_THROWS_AS(pinned_pinned_root(0), std::invalid_argument);
}
