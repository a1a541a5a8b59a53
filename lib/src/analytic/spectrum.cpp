#include "beamlqr/analytic/spectrum.hpp"

#include <boost/math/constants/constants.hpp>
#include <cmath>
#include <string>

#include "asymptotic_offset_root.hpp"
#include "beamlqr/core/allocation_budget.hpp"
#include "beamlqr/core/error.hpp"

namespace beamlqr::analytic {

double clamped_clamped_root(int n) {
  require(n >= 1, "clamped_clamped_root: n must be >= 1, got " + std::to_string(n));
  constexpr double pi = boost::math::constants::pi<double>();
  // cos((n + 1/2) pi + d) = -(-1)^n sin d, so cos k = sech k is sin d = (-1)^(n+1) sech k.
  const double sign = (n % 2 == 1) ? 1.0 : -1.0;
  return detail::asymptotic_offset_root((n + 0.5) * pi, sign, "clamped_clamped_root", n);
}

std::vector<double> clamped_clamped_roots(int count) {
  require(count >= 1, "clamped_clamped_roots: count must be >= 1, got " + std::to_string(count));
  require_allocation("clamped_clamped_roots: " + std::to_string(count) + " roots (doubles)",
                     ByteCount::doubles(count));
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
