// Exact modal Riccati gains of the normalised clamped-clamped beam and the paper's gains
// (seed paper eqs. 26-27).
//
// References: (1) the stabilizing solution of the same 2x2 CARE computed here independently
// from the stable invariant subspace of its Hamiltonian (Eigen's EigenSolver), P = X2 X1^-1;
// (2) the textbook forms sqrt(gamma^2 + q) - gamma, sqrt(1 + 1/gamma), ... evaluated in
// 100-digit arithmetic (Boost.Multiprecision cpp_bin_float_100), where the cancellation of
// at most 2 log10(gamma) <= 53 digits (gamma <= 1e26) still leaves > 45; (3) the series of
// beta - p22 in 1/gamma, expanded by hand and checked with a computer algebra system:
// beta - p22 = 1/(8 gamma^3) - 1/(16 gamma^4) - ...
#include "beamlqr/analytic/modal_riccati_gains.hpp"

#include <Eigen/Dense>
#include <boost/multiprecision/cpp_bin_float.hpp>
#include <catch2/catch.hpp>
#include <cmath>
#include <complex>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "beamlqr/analytic/spectrum.hpp"

namespace {
using beamlqr::analytic::CostWeighting;
using beamlqr::analytic::modal_riccati_gains;
using beamlqr::analytic::ModalRiccatiGains;
using beamlqr::analytic::paper_kernel_coefficient;
using beamlqr::analytic::paper_velocity_gain;
using Big = boost::multiprecision::cpp_bin_float_100;

constexpr double kEps = std::numeric_limits<double>::epsilon();
// The closed forms are a handful (<= 6) of correctly rounded operations on O(1) quantities
// without cancellation: 8 eps of relative error covers them.
constexpr double kClosedFormRelTol = 8 * kEps;

double gamma_of_mode(int n) {
  const double k = beamlqr::analytic::clamped_clamped_root(n);
  return (k * k) * (k * k);
}

Eigen::Matrix2d closed_form_matrix(const ModalRiccatiGains& gains) {
  Eigen::Matrix2d p;
  p << gains.p11, gains.p12, gains.p12, gains.p22;
  return p;
}

// Stabilizing CARE solution from the Hamiltonian's stable eigenvectors (Laub 1979).
Eigen::Matrix2d hamiltonian_care(double gamma, double q_pos) {
  Eigen::Matrix4d hamiltonian;
  hamiltonian << 0, 1, 0, 0,  //
      -gamma, 0, 0, -1,       //
      -q_pos, 0, 0, gamma,    //
      0, -1, -1, 0;
  const Eigen::EigenSolver<Eigen::Matrix4d> solver(hamiltonian);
  Eigen::Matrix<std::complex<double>, 4, 2> stable;
  int count = 0;
  for (int i = 0; i < 4; ++i)
    if (solver.eigenvalues()(i).real() < 0) stable.col(count++) = solver.eigenvectors().col(i);
  REQUIRE(count == 2);
  const Eigen::Matrix2cd x1 = stable.topRows<2>();
  const Eigen::Matrix2cd x2 = stable.bottomRows<2>();
  return (x2 * x1.inverse()).real();
}
}  // namespace

TEST_CASE("modal gains solve the 2x2 CARE found from the Hamiltonian", "[analytic][riccati]") {
  for (const CostWeighting cost : {CostWeighting::State, CostWeighting::Energy}) {
    for (const double gamma : {0.25, 1.0, 4.0, gamma_of_mode(1), gamma_of_mode(2)}) {
      CAPTURE(gamma, static_cast<int>(cost));
      const double q_pos = cost == CostWeighting::State ? 1.0 : gamma;
      const Eigen::Matrix2d closed = closed_form_matrix(modal_riccati_gains(gamma, cost));
      const Eigen::Matrix2d numerical = hamiltonian_care(gamma, q_pos);
      // The stable eigenvalues -p22/2 +- i sqrt(gamma) sit O(1) from their mirror images while
      // ||H|| ~ gamma, and X1 = [v1 v2] has condition ~ sqrt(gamma): the eigenvector-based P
      // has normwise forward error ~ eps gamma^1.5 ||P|| (measured: 6x below that at gamma_2).
      // Normwise only: it does not resolve the small p12 ~ 1/(2 gamma) beyond gamma ~ 1e3,
      // which the entrywise residual test below does.
      const double tolerance = 64 * std::pow(1 + gamma, 1.5) * kEps * closed.norm();
      CHECK((numerical - closed).norm() <= tolerance);
      // The closed form is symmetric positive definite and closes a stable loop.
      CHECK(closed.llt().info() == Eigen::Success);
      CHECK(closed(0, 0) > 0);
    }
  }
}

TEST_CASE("modal gains satisfy each ARE entry to rounding up to n = 10^6", "[analytic][riccati]") {
  for (const CostWeighting cost : {CostWeighting::State, CostWeighting::Energy}) {
    for (const int n : {1, 3, 10, 100, 10'000, 1'000'000}) {
      const double gamma = gamma_of_mode(n);
      const double q_pos = cost == CostWeighting::State ? 1.0 : gamma;
      const ModalRiccatiGains g = modal_riccati_gains(gamma, cost);
      CAPTURE(n, gamma);
      // Each entry is a sum of three terms; its residual is bounded by 8 eps times their
      // magnitudes (kClosedFormRelTol on each term), a scale-free check at any gamma.
      const double r11 = -2 * gamma * g.p12 - g.p12 * g.p12 + q_pos;
      const double r22 = 2 * g.p12 - g.p22 * g.p22 + 1;
      const double r12 = g.p11 - gamma * g.p22 - g.p12 * g.p22;
      CHECK(std::abs(r11) <= kClosedFormRelTol * (2 * gamma * g.p12 + g.p12 * g.p12 + q_pos));
      CHECK(std::abs(r22) <= kClosedFormRelTol * (2 * g.p12 + g.p22 * g.p22 + 1));
      CHECK(std::abs(r12) <= kClosedFormRelTol * (g.p11 + gamma * g.p22 + g.p12 * g.p22));
      // Stabilizing: closed loop [[0, 1], [-(gamma + p12), -p22]] is Hurwitz.
      CHECK(gamma + g.p12 > 0);
      CHECK(g.p22 > 0);
    }
  }
}

TEST_CASE("modal gains match 100-digit textbook forms without cancellation",
          "[analytic][riccati]") {
  for (const int n : {1, 2, 5, 50, 1000, 1'000'000}) {
    const double gamma = gamma_of_mode(n);
    const Big g = gamma;
    CAPTURE(n);
    for (const CostWeighting cost : {CostWeighting::State, CostWeighting::Energy}) {
      const Big q = cost == CostWeighting::State ? Big(1) : g;
      const Big p12 = sqrt(g * g + q) - g;
      const Big p22 = sqrt(1 + 2 * p12);
      const Big p11 = p22 * (g + p12);
      const ModalRiccatiGains gains = modal_riccati_gains(gamma, cost);
      CHECK(std::abs(gains.p12 / static_cast<double>(p12) - 1) <= kClosedFormRelTol);
      CHECK(std::abs(gains.p22 / static_cast<double>(p22) - 1) <= kClosedFormRelTol);
      CHECK(std::abs(gains.p11 / static_cast<double>(p11) - 1) <= kClosedFormRelTol);
    }
    const Big beta = sqrt(1 + 1 / g);
    CHECK(std::abs(paper_velocity_gain(gamma) / static_cast<double>(beta) - 1) <=
          kClosedFormRelTol);
    CHECK(std::abs(paper_kernel_coefficient(gamma) / static_cast<double>(beta * beta * beta) - 1) <=
          kClosedFormRelTol);
  }
}

TEST_CASE("the paper's velocity gain differs from the exact one by 1/(8 gamma^3)",
          "[analytic][riccati]") {
  for (int n = 1; n <= 5; ++n) {
    const Big g = gamma_of_mode(n);
    const Big p12 = sqrt(g * g + 1) - g;
    const Big difference = sqrt(1 + 1 / g) - sqrt(1 + 2 * p12);
    const double scaled = static_cast<double>(8 * g * g * g * difference);
    CAPTURE(n, scaled);
    // Series: 8 gamma^3 (beta - p22) = 1 - 1/(2 gamma) - 1/(8 gamma^2) + ...
    CHECK(std::abs(scaled - 1) <= 1 / static_cast<double>(g));
  }
}

TEST_CASE("energy-weighted gains tend to p12 = 1/2 and p22 = sqrt 2", "[analytic][riccati]") {
  for (const int n : {1, 10, 1000}) {
    const double gamma = gamma_of_mode(n);
    const ModalRiccatiGains g = modal_riccati_gains(gamma, CostWeighting::Energy);
    // p12 = 1/2 - 1/(8 gamma) + 1/(16 gamma^2) - ...: the remainder after two terms is below
    // 1/(16 gamma^2), plus rounding.
    CHECK(std::abs(g.p12 - (0.5 - 1 / (8 * gamma))) <= 1 / (16 * gamma * gamma) + 4 * kEps);
    CHECK(std::abs(g.p22 - std::sqrt(2.0)) <= 1 / (8 * gamma) + 4 * kEps);
  }
}

TEST_CASE("gain functions reject a non-positive or non-finite stiffness", "[analytic][riccati]") {
  for (const double bad : {0.0, -1.0, std::numeric_limits<double>::infinity(),
                           std::numeric_limits<double>::quiet_NaN()}) {
    CHECK_THROWS_AS(modal_riccati_gains(bad), std::invalid_argument);
    CHECK_THROWS_AS(paper_velocity_gain(bad), std::invalid_argument);
    CHECK_THROWS_AS(paper_kernel_coefficient(bad), std::invalid_argument);
  }
  CHECK(std::string(beamlqr::analytic::to_string(CostWeighting::State)) == "state");
  CHECK(std::string(beamlqr::analytic::to_string(CostWeighting::Energy)) == "energy");
}
