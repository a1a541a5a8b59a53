// fitted_convergence_order: exact on power laws, and its error paths.
#include "beamlqr/fem/convergence.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

using beamlqr::fem::fitted_convergence_order;

TEST_CASE("fitted_convergence_order recovers the exponent of a power law", "[fem]") {
  const std::vector<double> h = {0.2, 0.1, 0.05, 0.025};
  std::vector<double> error;
  for (double x : h) error.push_back(3.0 * std::pow(x, 4));
  // A few roundings in each logarithm, divided by a log-spread of ~2: 64 eps is ample.
  CHECK(fitted_convergence_order(h, error) ==
        Approx(4.0).epsilon(64 * std::numeric_limits<double>::epsilon()));
  CHECK(fitted_convergence_order({1.0, 2.0}, {1.0, 0.5}) == Approx(-1.0));
}

TEST_CASE("fitted_convergence_order rejects bad data", "[fem]") {
  CHECK_THROWS_AS(fitted_convergence_order({0.1}, {1e-3}), std::invalid_argument);
  CHECK_THROWS_AS(fitted_convergence_order({0.1, 0.2}, {1e-3}), std::invalid_argument);
  CHECK_THROWS_AS(fitted_convergence_order({0.1, 0.2}, {1e-3, 0.0}), std::invalid_argument);
  CHECK_THROWS_AS(fitted_convergence_order({-0.1, 0.2}, {1e-3, 1e-2}), std::invalid_argument);
  CHECK_THROWS_AS(fitted_convergence_order({0.1, 0.1}, {1e-3, 1e-2}), std::invalid_argument);
}
