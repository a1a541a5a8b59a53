// Green's function of d^4/dx^4 with clamped ends on [0, 1].
//
// References: its defining properties (cubic in x on each side of xi, G = G' = 0 at both
// ends, a unit jump of G''' at x = xi, symmetry) checked directly, and the value
// G(1/2, 1/2) = 1/192, the textbook mid-span deflection P L^3 / (192 EI) of a clamped beam.
// The modal expansion sum h^_n h^_n / k_n^4 = G is tested in feedback_kernel_test.cpp.
#include "beamlqr/analytic/green_function.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace {
using beamlqr::analytic::clamped_clamped_green_function;

constexpr double kEps = std::numeric_limits<double>::epsilon();
// G is a product of five factors <= 1 with no cancellation: a few ulp of G's scale 1/192.
constexpr double kValueTol = 16 * kEps / 192;

// Third derivative of a cubic from four equally spaced samples: the third difference is exact
// for cubics; rounding of the O(1/192) samples, amplified by 8/h^3, dominates.
double third_derivative(double x0, double h, double xi) {
  const double f0 = clamped_clamped_green_function(x0, xi);
  const double f1 = clamped_clamped_green_function(x0 + h, xi);
  const double f2 = clamped_clamped_green_function(x0 + 2 * h, xi);
  const double f3 = clamped_clamped_green_function(x0 + 3 * h, xi);
  return (f3 - 3 * f2 + 3 * f1 - f0) / (h * h * h);
}
}  // namespace

TEST_CASE("Green's function is symmetric, non-negative and 1/192 at mid-span",
          "[analytic][green]") {
  CHECK(std::abs(clamped_clamped_green_function(0.5, 0.5) - 1.0 / 192) <= kValueTol);
  for (double x = 0; x <= 1; x += 0.05) {
    for (double xi = 0; xi <= 1; xi += 0.05) {
      CHECK(clamped_clamped_green_function(x, xi) == clamped_clamped_green_function(xi, x));
      CHECK(clamped_clamped_green_function(x, xi) >= 0);
      CHECK(clamped_clamped_green_function(x, xi) <= 1.0 / 192 + kValueTol);
    }
  }
}

TEST_CASE("Green's function meets the clamped boundary conditions", "[analytic][green]") {
  for (const double xi : {0.1, 0.3, 0.5, 0.9}) {
    CHECK(clamped_clamped_green_function(0, xi) == 0);
    CHECK(clamped_clamped_green_function(1, xi) == 0);
    // G = O(x^2) at x = 0 and O((1-x)^2) at x = 1: zero slope. The ratio G(h)/h^2 stays
    // bounded (by G's second derivative/2 <= 1/2) as h -> 0.
    for (const double h : {1e-3, 1e-5}) {
      CHECK(clamped_clamped_green_function(h, xi) / (h * h) <= 0.5);
      CHECK(clamped_clamped_green_function(1 - h, xi) / (h * h) <= 0.5);
    }
  }
}

TEST_CASE("G'''' = delta: cubic pieces with a unit jump of the third derivative",
          "[analytic][green]") {
  const double h = 0.02;
  // 8 roundings of size eps/192 each, divided by h^3.
  const double tolerance = 64 * kEps / 192 / (h * h * h);
  for (const double xi : {0.3, 0.5, 0.7}) {
    CAPTURE(xi);
    const double left_a = third_derivative(0.05, h, xi);
    const double left_b = third_derivative(xi - 3 * h - 0.01, h, xi);
    const double right_a = third_derivative(xi + 0.01, h, xi);
    const double right_b = third_derivative(0.9, h, xi);
    CHECK(std::abs(left_a - left_b) <= tolerance);    // one cubic on [0, xi]
    CHECK(std::abs(right_a - right_b) <= tolerance);  // another on [xi, 1]
    CHECK(std::abs((right_a - left_a) - 1) <= tolerance);
  }
}

TEST_CASE("Green's function rejects points outside [0, 1]", "[analytic][green]") {
  CHECK_THROWS_AS(clamped_clamped_green_function(-0.1, 0.5), std::invalid_argument);
  CHECK_THROWS_AS(clamped_clamped_green_function(0.5, 1.5), std::invalid_argument);
  CHECK_THROWS_AS(clamped_clamped_green_function(std::nan(""), 0.5), std::invalid_argument);
}
