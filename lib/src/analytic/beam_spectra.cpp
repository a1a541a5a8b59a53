#include "beamlqr/analytic/beam_spectra.hpp"

#include <boost/math/constants/constants.hpp>
#include <string>

#include "asymptotic_offset_root.hpp"
#include "beamlqr/core/error.hpp"

namespace beamlqr::analytic {

double clamped_free_root(int n) {
  require(n >= 1, "clamped_free_root: n must be >= 1, got " + std::to_string(n));
  constexpr double pi = boost::math::constants::pi<double>();
  // cos((n - 1/2) pi + d) = (-1)^n sin d, so cos k = -sech k is sin d = (-1)^(n+1) sech k.
  const double sign = (n % 2 == 1) ? 1.0 : -1.0;
  return detail::asymptotic_offset_root((n - 0.5) * pi, sign, "clamped_free_root", n);
}

double pinned_pinned_root(int n) {
  require(n >= 1, "pinned_pinned_root: n must be >= 1, got " + std::to_string(n));
  return n * boost::math::constants::pi<double>();
}

}  // namespace beamlqr::analytic
