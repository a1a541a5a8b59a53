// Energy, settling time and control effort on records whose answers are known in closed form.
#include "beamlqr/sim/response_metrics.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "beamlqr/sim/control_law.hpp"

namespace {
using beamlqr::sim::settling_time;
constexpr double kEps = std::numeric_limits<double>::epsilon();
}  // namespace

TEST_CASE("mechanical energy with M and K equals the modal form for mass-normalised modes",
          "[sim]") {
  const Eigen::Vector3d omega(2.0, 5.0, 1e5);
  Eigen::MatrixXd states(6, 2);
  states.col(0) << 1.0, -1.0, 1e-5, 0.5, 0.25, -2.0;
  states.col(1) << 0.0, 0.0, 0.0, 1.0, 0.0, 0.0;
  const Eigen::VectorXd modal = beamlqr::sim::modal_energy(states, omega);
  // 1/2 (q'^2 + (w q)^2) summed: (0.25 + 0.0625 + 4 + 4 + 25 + 1) / 2 and 1/2.
  CHECK(modal(0) == Approx(34.3125 / 2).epsilon(4 * kEps));
  CHECK(modal(1) == 0.5);
  const Eigen::MatrixXd mass = Eigen::MatrixXd::Identity(3, 3);
  const Eigen::MatrixXd stiffness = Eigen::MatrixXd(omega.cwiseProduct(omega).asDiagonal());
  const Eigen::VectorXd general = beamlqr::sim::mechanical_energy(states, mass, stiffness);
  CHECK(general(0) == Approx(modal(0)).epsilon(4 * kEps));
  CHECK(general(1) == modal(1));
  // A coupled M and K: E = 1/2 (q'^T M q' + q^T K q) evaluated by hand for one state.
  const Eigen::Matrix2d m = (Eigen::Matrix2d() << 2.0, 1.0, 1.0, 3.0).finished();
  const Eigen::Matrix2d k = (Eigen::Matrix2d() << 4.0, -1.0, -1.0, 1.0).finished();
  const Eigen::MatrixXd one = (Eigen::MatrixXd(4, 1) << 1.0, 2.0, -1.0, 1.0).finished();
  // q^T K q = 4 - 4 + 4 = 4; q'^T M q' = 2 - 2 + 3 = 3.
  CHECK(beamlqr::sim::mechanical_energy(one, m, k)(0) == 3.5);
}

TEST_CASE("settling time of an exponential decay is ln(100) / rate at any sampling", "[sim]") {
  const double rate = 0.7;
  const double expected = std::log(100.0) / rate;
  for (const int samples : {11, 57, 1000}) {
    const Eigen::VectorXd times = Eigen::VectorXd::LinSpaced(samples, 0.0, 20.0);
    const Eigen::VectorXd energy = (-rate * times.array()).exp();
    const std::optional<double> t_s = settling_time(times, energy);
    REQUIRE(t_s.has_value());
    // Log interpolation is exact for e^{-rate t}: what is left is the rounding of exp and
    // log (a few eps relative each) over the O(1) log ratios. 16 eps relative.
    CHECK(std::abs(*t_s - expected) <= 16 * kEps * expected);
  }
  // Another fraction: 5% settling.
  const Eigen::VectorXd times = Eigen::VectorXd::LinSpaced(30, 0.0, 10.0);
  const Eigen::VectorXd energy = (-rate * times.array()).exp();
  CHECK(std::abs(*settling_time(times, energy, 0.05) - std::log(20.0) / rate) <=
        16 * kEps * std::log(20.0) / rate);
}

TEST_CASE("settling time takes the last crossing and reports a record that never settles",
          "[sim]") {
  // Drops below 1% at t = 1, comes back above at t = 2, settles for good after t = 3.
  const Eigen::VectorXd times = (Eigen::VectorXd(6) << 0, 1, 2, 3, 4, 5).finished();
  const Eigen::VectorXd energy =
      (Eigen::VectorXd(6) << 1.0, 0.001, 0.02, 0.02, 0.0, 0.0).finished();
  // Between t = 3 (0.02) and t = 4 (0): linear, (0.02 - 0.01) / 0.02 of the interval.
  CHECK(*settling_time(times, energy) == 3.5);
  const Eigen::VectorXd ringing = (Eigen::VectorXd(6) << 1.0, 0.5, 0.4, 0.3, 0.2, 0.1).finished();
  CHECK_FALSE(settling_time(times, ringing).has_value());
  CHECK_FALSE(settling_time(Eigen::VectorXd::Zero(1), Eigen::VectorXd::Ones(1)).has_value());
  // A value exactly at the threshold is not yet below it.
  const Eigen::VectorXd touching = (Eigen::VectorXd(3) << 1.0, 0.01, 0.0).finished();
  CHECK(*settling_time(Eigen::Vector3d(0, 1, 2), touching) == 1.0);
}

TEST_CASE("peak control effort per input and the input history of a law", "[sim]") {
  const Eigen::MatrixXd inputs =
      (Eigen::MatrixXd(2, 4) << 0.5, -3.0, 1.0, 2.0, 0.0, 0.1, -0.2, 0.05).finished();
  const Eigen::VectorXd peaks = beamlqr::sim::peak_control_effort(inputs);
  CHECK(peaks(0) == 3.0);
  CHECK(peaks(1) == 0.2);

  beamlqr::sim::Trajectory trajectory;
  trajectory.times = Eigen::Vector2d(0.0, 1.0);
  trajectory.states = (Eigen::MatrixXd(2, 2) << 1.0, 2.0, -1.0, 0.5).finished();
  const Eigen::MatrixXd gain = (Eigen::MatrixXd(1, 2) << 2.0, 1.0).finished();
  const Eigen::MatrixXd u =
      beamlqr::sim::input_history(beamlqr::sim::linear_feedback(gain), 1, trajectory);
  CHECK(u(0, 0) == -1.0);  // -(2 * 1 + 1 * -1)
  CHECK(u(0, 1) == -4.5);  // -(2 * 2 + 1 * 0.5)
}

TEST_CASE("response metrics reject bad input", "[sim]") {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const Eigen::MatrixXd states = Eigen::MatrixXd::Ones(4, 3);
  CHECK_THROWS_WITH(beamlqr::sim::modal_energy(states, Eigen::Vector3d::Ones()),
                    Catch::Contains("2 * 3 rows, got 4"));
  CHECK_THROWS_WITH(beamlqr::sim::modal_energy(states, Eigen::Vector2d(1.0, -1.0)),
                    Catch::Contains(">= 0"));
  CHECK_THROWS_AS(beamlqr::sim::modal_energy(states, Eigen::Vector2d(1.0, nan)),
                  std::invalid_argument);
  CHECK_THROWS_WITH(beamlqr::sim::mechanical_energy(states, Eigen::MatrixXd::Identity(2, 3),
                                                    Eigen::MatrixXd::Identity(2, 2)),
                    Catch::Contains("must be n x n"));
  CHECK_THROWS_WITH(beamlqr::sim::mechanical_energy(states, Eigen::MatrixXd::Identity(3, 3),
                                                    Eigen::MatrixXd::Identity(3, 3)),
                    Catch::Contains("2n = 6 rows, got 4"));

  const Eigen::Vector3d times(0.0, 1.0, 2.0);
  const Eigen::Vector3d history(1.0, 0.5, 0.001);
  CHECK_THROWS_WITH(settling_time(times, Eigen::Vector2d(1.0, 0.5)),
                    Catch::Contains("3 times for 2 values"));
  CHECK_THROWS_AS(settling_time(Eigen::VectorXd(0), Eigen::VectorXd(0)), std::invalid_argument);
  CHECK_THROWS_WITH(settling_time(times, Eigen::Vector3d(1.0, nan, 0.0)),
                    Catch::Contains("finite"));
  CHECK_THROWS_WITH(settling_time(times, history, 0.0), Catch::Contains("fraction"));
  CHECK_THROWS_AS(settling_time(times, history, 1.0), std::invalid_argument);
  CHECK_THROWS_WITH(settling_time(times, Eigen::Vector3d(0.0, 0.5, 0.0)),
                    Catch::Contains("history(0) must be positive"));
  CHECK_THROWS_WITH(settling_time(times, Eigen::Vector3d(1.0, -0.5, 0.0)),
                    Catch::Contains("non-negative"));

  CHECK_THROWS_WITH(beamlqr::sim::peak_control_effort(Eigen::MatrixXd(0, 0)),
                    Catch::Contains("non-empty"));
  CHECK_THROWS_WITH(beamlqr::sim::peak_control_effort(Eigen::MatrixXd::Constant(1, 1, nan)),
                    Catch::Contains("finite"));

  beamlqr::sim::Trajectory trajectory;
  trajectory.times = Eigen::Vector2d(0.0, 1.0);
  trajectory.states = Eigen::MatrixXd::Ones(2, 3);
  const beamlqr::sim::ControlLaw law = beamlqr::sim::linear_feedback(Eigen::MatrixXd::Ones(1, 2));
  CHECK_THROWS_WITH(beamlqr::sim::input_history(law, 1, trajectory),
                    Catch::Contains("2 times for 3 states"));
  CHECK_THROWS_WITH(beamlqr::sim::input_history(law, 0, trajectory),
                    Catch::Contains("input_count"));
  CHECK_THROWS_WITH(beamlqr::sim::input_history(beamlqr::sim::ControlLaw{}, 1, trajectory),
                    Catch::Contains("no input function"));
}
