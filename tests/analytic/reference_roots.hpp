#pragma once
// 50-digit reference roots of the beam frequency equations cos k cosh k = +-1, from the
// textbook form (Boost.Multiprecision cpp_bin_float_50). Near a root cos k ~ +-1 / cosh k,
// so the product loses log10(cosh k) digits: < 28 for the k < 65 (n <= 20) of the tests,
// which leaves > 22 of the 50, more than the 17 a double needs.
#include <boost/math/constants/constants.hpp>
#include <boost/math/tools/toms748_solve.hpp>
#include <boost/multiprecision/cpp_bin_float.hpp>
#include <cstdint>

namespace beamlqr::test {

using Quad50 = boost::multiprecision::cpp_bin_float_50;

/// The root of cos k cosh k = rhs (rhs = 1: clamped-clamped, -1: clamped-free) within
/// pi/4 of its asymptote `asymptote_over_pi` * pi, which brackets it for every n >= 1.
inline Quad50 reference_beam_root(int rhs, const Quad50& asymptote_over_pi) {
  const Quad50 pi = boost::math::constants::pi<Quad50>();
  const Quad50 centre = asymptote_over_pi * pi;
  const auto f = [rhs](const Quad50& k) { return cos(k) * cosh(k) - rhs; };
  std::uintmax_t iterations = 200;
  const auto bracket = boost::math::tools::toms748_solve(
      f, centre - pi / 4, centre + pi / 4, boost::math::tools::eps_tolerance<Quad50>(), iterations);
  return (bracket.first + bracket.second) / 2;
}

}  // namespace beamlqr::test
