#include "beamlqr/analytic/green_function.hpp"

#include <string>
#include <utility>

#include "beamlqr/core/error.hpp"

namespace beamlqr::analytic {

double clamped_clamped_green_function(double x, double xi) {
  require(x >= 0.0 && x <= 1.0 && xi >= 0.0 && xi <= 1.0,
          "clamped_clamped_green_function: x and xi must lie in [0, 1], got x = " +
              std::to_string(x) + ", xi = " + std::to_string(xi));
  if (x > xi) std::swap(x, xi);
  // 3 xi - x (1 + 2 xi) = 2 xi (1 - x) + (xi - x): a sum of non-negative terms, so no factor
  // cancels and G is accurate to a few ulp everywhere.
  const double one_minus_xi = 1.0 - xi;
  const double bracket = 2.0 * xi * (1.0 - x) + (xi - x);
  return one_minus_xi * one_minus_xi * x * x * bracket / 6.0;
}

}  // namespace beamlqr::analytic
