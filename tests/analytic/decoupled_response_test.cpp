// Settling time and peak effort of a law on decoupled modes (analytic/decoupled_response.hpp)
// against the closed-form response of an underdamped oscillator.
#include "beamlqr/analytic/decoupled_response.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <stdexcept>

using namespace beamlqr::analytic;

TEST_CASE("decoupled_response matches the damped oscillator in closed form",
          "[decoupled_response]") {
  DecoupledModes modes;
  modes.stiffness = Eigen::VectorXd::Constant(1, 4.0);  // omega = 2
  modes.damping = Eigen::VectorXd::Constant(1, 0.1);
  modes.displacement_weight = Eigen::VectorXd::Ones(1);
  modes.velocity_weight = 0.0;
  modes.control_weight = 1.0;
  modes.initial_variance = Eigen::VectorXd::Constant(1, 0.25);  // x(0) = 0.5
  const double d = 0.3;
  const DecoupledResponseSummary r = decoupled_response(modes, uniform_modal_law(modes, 0.0, d));
  // x'' + 0.4 x' + 4 x = 0: sigma = 0.2, omega_d = sqrt(4 - 0.04).
  const double sigma = 0.2, wd = std::sqrt(4.0 - sigma * sigma), x0 = 0.5;
  const auto energy = [&](double t) {
    const double e = std::exp(-sigma * t);
    const double x = x0 * e * (std::cos(wd * t) + sigma / wd * std::sin(wd * t));
    const double v = -x0 * 4.0 / wd * e * std::sin(wd * t);
    return 4.0 * x * x + v * v;
  };
  // The last grid time with E > 1 % E(0), from the closed form on the same grid.
  double expected = 0.0;
  for (double t = r.time_step; t <= r.horizon + 0.5 * r.time_step; t += r.time_step)
    if (energy(t) > 0.01 * energy(0.0)) expected = t;
  // The grid times are accumulated here and multiplied there: one step of slack.
  CHECK(std::abs(r.settling_time - expected) <= 1.01 * r.time_step);
  CHECK(r.settling_time > 0.0);
  // Peak effort |d x'|: x' peaks where tan(omega_d t) = omega_d / sigma; the grid (20 steps
  // per period) samples the peak to 1 - cos(pi / 20) ~ 1.2 % below.
  const double t_peak = std::atan(wd / sigma) / wd;
  const double peak = d * x0 * 4.0 / wd * std::exp(-sigma * t_peak) * std::sin(wd * t_peak);
  CHECK(r.peak_effort <= peak * (1.0 + 1e-12));
  CHECK(r.peak_effort >= peak * (1.0 - 0.013));
}

TEST_CASE("decoupled_response refuses an unstable law", "[decoupled_response]") {
  DecoupledModes modes;
  modes.stiffness = Eigen::VectorXd::Constant(1, 1.0);
  modes.damping = Eigen::VectorXd::Zero(1);
  modes.displacement_weight = Eigen::VectorXd::Ones(1);
  modes.velocity_weight = 1.0;
  modes.control_weight = 1.0;
  modes.initial_variance = Eigen::VectorXd::Ones(1);
  CHECK_THROWS_AS(decoupled_response(modes, uniform_modal_law(modes, 0.0, 0.0)),
                  std::invalid_argument);
  CHECK_THROWS_AS(decoupled_response(modes, ModalLaw{}), std::invalid_argument);
}
