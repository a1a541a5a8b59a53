// Roots of cos k cosh k = 1 (seed paper eq. 8).
//
// Reference values: k_1..k_5, k_100 and k_1000 as restated in the project's foundation
// specification (20 significant digits, the standard tabulated values); k_1..k_20 are also
// recomputed here in 50-digit arithmetic (Boost.Multiprecision cpp_bin_float_50) from the
// textbook form cos k cosh k - 1, where 50 digits leave > 22 after the e^k cancellation
// (reference_roots.hpp).
#include "beamlqr/analytic/spectrum.hpp"

#include <boost/math/constants/constants.hpp>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>

#include "analytic/reference_roots.hpp"
#include "beamlqr/core/allocation_budget.hpp"

namespace {
using beamlqr::analytic::clamped_clamped_root;
using beamlqr::analytic::clamped_clamped_roots;
using beamlqr::analytic::clamped_clamped_sigma;
using beamlqr::test::Quad50;

constexpr double kEps = std::numeric_limits<double>::epsilon();
// A correctly rounded root is within half an ulp of the true one; allow 2 ulp for the
// rounding of the asymptote (n + 1/2) pi and of the final sum.
constexpr double kRootRelTol = 2 * kEps;

// k_n lies within pi/4 of (n + 1/2) pi.
double reference_root(int n) {
  return static_cast<double>(beamlqr::test::reference_beam_root(1, n + Quad50(0.5)));
}
}  // namespace

TEST_CASE("roots match the published reference values", "[analytic][spectrum]") {
  const double published[] = {4.730040744862704026, 7.853204624095837556, 10.99560783800167091,
                              14.13716549125746418, 17.27875965739948144};
  for (int n = 1; n <= 5; ++n) {
    CAPTURE(n);
    CHECK(clamped_clamped_root(n) == Approx(published[n - 1]).epsilon(kRootRelTol));
  }
  CHECK(clamped_clamped_root(100) == Approx(315.7300616857742205).epsilon(kRootRelTol));
  CHECK(clamped_clamped_root(1000) == Approx(3143.163449916588135).epsilon(kRootRelTol));
}

TEST_CASE("roots match a 50-digit recomputation for n = 1..20", "[analytic][spectrum]") {
  for (int n = 1; n <= 20; ++n) {
    CAPTURE(n);
    const double reference = reference_root(n);
    CHECK(clamped_clamped_root(n) == Approx(reference).epsilon(kRootRelTol));
  }
}

TEST_CASE("roots up to n = 10^6 are ordered and hug the asymptote", "[analytic][spectrum]") {
  constexpr double pi = boost::math::constants::pi<double>();
  double previous = 0.0;
  for (int n : {1, 2, 3, 10, 50, 1000, 10000, 100000, 1000000}) {
    CAPTURE(n);
    const double k = clamped_clamped_root(n);
    CHECK(k > previous);
    previous = k;
    // |k_n - (n + 1/2) pi| ~ 2 e^{-k}, below one ulp of k from n ~ 12 on.
    const double asymptote = (n + 0.5) * pi;
    CHECK(std::abs(k - asymptote) <= 2.05 * std::exp(-asymptote) + 2 * kEps * asymptote);
  }
}

TEST_CASE("clamped_clamped_roots returns the roots in order", "[analytic][spectrum]") {
  const std::vector<double> roots = clamped_clamped_roots(30);
  REQUIRE(roots.size() == 30);
  for (std::size_t i = 0; i < roots.size(); ++i)
    CHECK(roots[i] == clamped_clamped_root(static_cast<int>(i) + 1));
}

TEST_CASE("sigma agrees with its textbook form where that form does not cancel",
          "[analytic][spectrum]") {
  for (int n = 1; n <= 6; ++n) {
    const double k = clamped_clamped_root(n);
    const double textbook = (std::cosh(k) - std::cos(k)) / (std::sinh(k) - std::sin(k));
    // The textbook ratio carries relative error ~ 4 eps from its four roundings.
    CHECK(clamped_clamped_sigma(k) == Approx(textbook).epsilon(8 * kEps));
  }
  // At a root, sigma = (cos k - cosh k)/(sin k - sinh k) tends to 1 with e^{-k}.
  CHECK(std::abs(clamped_clamped_sigma(clamped_clamped_root(1000)) - 1.0) <= kEps);
}

TEST_CASE("bad spectrum arguments are rejected with a message", "[analytic][spectrum]") {
  CHECK_THROWS_AS(clamped_clamped_root(0), std::invalid_argument);
  CHECK_THROWS_WITH(clamped_clamped_root(-3), Catch::Contains("n must be >= 1"));
  CHECK_THROWS_AS(clamped_clamped_roots(0), std::invalid_argument);
  CHECK_THROWS_AS(clamped_clamped_sigma(0.5), std::invalid_argument);
  CHECK_THROWS_AS(clamped_clamped_sigma(std::numeric_limits<double>::quiet_NaN()),
                  std::invalid_argument);
}

TEST_CASE("clamped_clamped_roots refuses a count above the allocation limit",
          "[analytic][spectrum]") {
  // 2^31 - 1 roots are 16 GiB of doubles: refused against a 1 GiB limit before any root.
  const beamlqr::ScopedAllocationLimit limit(std::uint64_t{1} << 30);
  CHECK_THROWS_AS(clamped_clamped_roots(std::numeric_limits<int>::max()), beamlqr::AllocationError);
  CHECK_THROWS_WITH(clamped_clamped_roots(std::numeric_limits<int>::max()),
                    Catch::Contains("clamped_clamped_roots: 2147483647 roots") &&
                        Catch::Contains("estimated 16 GiB") && Catch::Contains("limit of 1 GiB"));
  CHECK(clamped_clamped_roots(3).size() == 3);
}
