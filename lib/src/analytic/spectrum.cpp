#include "beamlqr/analytic/spectrum.hpp"

#include <boost/math/constants/constants.hpp>
#include <boost/math/tools/roots.hpp>
#include <boost/math/tools/toms748_solve.hpp>
#include <cmath>
#include <cstdint>
#include <string>
#include <utility>

#include "beamlqr/core/error.hpp"

namespace beamlqr::analytic {

double clamped_clamped_root(int n) {
  require(n >= 1, "clamped_clamped_root: n must be >= 1, got " + std::to_string(n));
  constexpr double pi = boost::math::constants::pi<double>();
  const double asymptote = (n + 0.5) * pi;
  // cos(asymptote + d) = -(-1)^n sin d, so cos k = sech k becomes sin d = (-1)^(n+1) sech k.
  const double sign = (n % 2 == 1) ? 1.0 : -1.0;
  const auto offset_equation = [&](double d) {
    return std::sin(d) - sign / std::cosh(asymptote + d);  // 1/cosh underflows to 0, fine
  };
  const double half_width = pi / 4;
  const double f_low = offset_equation(-half_width);
  const double f_high = offset_equation(half_width);
  // sech((n+1/2)pi + d) <= sech(pi) < sin(pi/4), so the bracket always changes sign.
  if (!(f_low < 0.0 && f_high > 0.0))
    throw NumericalError("clamped_clamped_root: no sign change for n = " + std::to_string(n));

  constexpr std::uintmax_t kMaxIterations = 100;
  std::uintmax_t iterations = kMaxIterations;
  const std::pair<double, double> bracket = boost::math::tools::toms748_solve(
      offset_equation, -half_width, half_width, f_low, f_high,
      boost::math::tools::eps_tolerance<double>(), iterations);
  if (iterations >= kMaxIterations)
    throw NumericalError("clamped_clamped_root: TOMS 748 did not converge for n = " +
                         std::to_string(n));
  const double offset = 0.5 * (bracket.first + bracket.second);
  return asymptote + offset;
}

std::vector<double> clamped_clamped_roots(int count) {
  require(count >= 1, "clamped_clamped_roots: count must be >= 1, got " + std::to_string(count));
  std::vector<double> roots;
  roots.reserve(static_cast<std::size_t>(count));
  for (int n = 1; n <= count; ++n) roots.push_back(clamped_clamped_root(n));
  return roots;
}

double clamped_clamped_sigma(double k) {
  require(std::isfinite(k) && k >= 1.0,
          "clamped_clamped_sigma: k must be finite and >= 1, got " + std::to_string(k));
  const double e1 = std::exp(-k);
  const double e2 = e1 * e1;
  return (1.0 + e2 - 2.0 * e1 * std::cos(k)) / (1.0 - e2 - 2.0 * e1 * std::sin(k));
}

}  // namespace beamlqr::analytic
