// The decoupled modal sums and the infinite beam's prediction (analytic/decoupled_modes.hpp,
// analytic/locality_law.hpp): the infinite beam's Gauss-Legendre nodes against an adaptive
// Gauss-Kronrod quadrature of the same closed forms, the best uniform laws against a brute
// force scan, and the limits the derivation predicts.
#include "beamlqr/analytic/locality_law.hpp"

#include <boost/math/constants/constants.hpp>
#include <boost/math/quadrature/gauss_kronrod.hpp>
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "beamlqr/analytic/decoupled_modes.hpp"
#include "beamlqr/analytic/spectrum.hpp"

namespace {
using namespace beamlqr::analytic;
using beamlqr::DampingModel;
constexpr double kEps = std::numeric_limits<double>::epsilon();

NormalisedLawProblem problem_at(double lambda, CostWeighting cost, DampingModel damping,
                                InitialStates states) {
  NormalisedLawProblem p;
  p.cost = cost;
  p.displacement_weight = 1.0;
  p.velocity_weight = 0.01;
  p.control_weight = std::pow(lambda, -8.0);
  p.damping = damping;
  p.initial_states = states;
  return p;
}

// (1/pi) int_pi^{(m+1) pi} X(kappa) s11(kappa) dkappa by adaptive Gauss-Kronrod.
double adaptive_integral(const NormalisedLawProblem& p, double k_gain, double d_gain,
                         bool optimal) {
  const auto integrand = [&](double kappa) {
    const double w = kappa * kappa * kappa * kappa;
    const DampedMode mode{
        w, p.damping.modal_coefficient(kappa * kappa),
        p.cost == CostWeighting::State ? p.displacement_weight : p.displacement_weight * w,
        p.velocity_weight, p.control_weight};
    const double X =
        p.initial_states == InitialStates::EqualAmplitude ? 1.0 : 1.0 / (p.excited_modes * w);
    return X * (optimal ? damped_mode_lqr(mode).p11 : mode_feedback_cost(mode, k_gain, d_gain).s11);
  };
  const double pi = boost::math::constants::pi<double>();
  double error = 0.0;
  const double value = boost::math::quadrature::gauss_kronrod<double, 61>::integrate(
      integrand, pi, (p.excited_modes + 1) * pi, 20, 1e-14, &error);
  return value / pi;
}

}  // namespace

TEST_CASE("the infinite beam's nodes integrate the closed forms", "[locality_law]") {
  for (const double lambda : {1.0, 5.0, 30.0, 100.0}) {
    for (const CostWeighting cost : {CostWeighting::State, CostWeighting::Energy}) {
      for (const DampingModel damping :
           {DampingModel::none(), DampingModel::modal(5e-5), DampingModel::kelvin_voigt(1e-4)}) {
        for (const InitialStates states :
             {InitialStates::EqualAmplitude, InitialStates::EqualEnergy}) {
          const NormalisedLawProblem p = problem_at(lambda, cost, damping, states);
          const DecoupledModes nodes = infinite_beam_modes(p);
          const double d = 0.5 * std::sqrt(p.velocity_weight / p.control_weight) + 1.0;
          // Both quadratures converge to round-off on this smooth integrand: agreement to
          // 1e-12 relative (the adaptive rule's own tolerance is 1e-14).
          CHECK(optimal_cost(nodes) == Approx(adaptive_integral(p, 0.0, 0.0, true)).epsilon(1e-12));
          CHECK(uniform_law_cost(nodes, 0.0, d) ==
                Approx(adaptive_integral(p, 0.0, d, false)).epsilon(1e-12));
        }
      }
    }
  }
}

TEST_CASE("the best uniform damping is the minimum of a brute-force scan", "[locality_law]") {
  for (const double lambda : {1.0, 10.0, 40.0}) {
    const NormalisedLawProblem p = problem_at(
        lambda, CostWeighting::State, DampingModel::modal(5e-5), InitialStates::EqualAmplitude);
    const DecoupledModes modes = clamped_beam_modes(p, 15);
    const UniformLaw best = best_uniform_damping(modes);
    CHECK(best.cost == Approx(uniform_law_cost(modes, 0.0, best.velocity_gain)).epsilon(kEps * 16));
    // No point of a fine scan (200 per decade over 4 decades around d*) does better, to the
    // flatness of the minimum: J(d) - J* ~ J'' (d - d*)^2 / 2 is below 1e-12 J within the
    // Brent tolerance of 2^-40 relative in d.
    for (int j = -400; j <= 400; ++j) {
      const double d = best.velocity_gain * std::pow(10.0, j / 200.0);
      CHECK(uniform_law_cost(modes, 0.0, d) >= best.cost * (1.0 - 1e-12));
    }
    const UniformLaw both = best_uniform_law(modes);
    CHECK(both.cost <= best.cost * (1.0 + 1e-12));  // k = 0 is one of its candidates
    CHECK(both.cost >= optimal_cost(modes) * (1.0 - 1e-12));
  }
}

TEST_CASE("without damping, u = -d w_t is optimal in the limit of costly control",
          "[locality_law]") {
  // Lambda -> 0: every excited mode has omega^4 >> q / c, p12 -> 0 and p22 / c -> sqrt(b / c):
  // the optimal law is u = -sqrt(b/c) w_t, local (derivation Section 4).
  const NormalisedLawProblem p =
      problem_at(1.0, CostWeighting::State, DampingModel::none(), InitialStates::EqualAmplitude);
  const DecoupledModes modes = clamped_beam_modes(p, 15);
  const UniformLaw best = best_uniform_damping(modes);
  CHECK(best.cost / optimal_cost(modes) - 1.0 < 1e-6);
  CHECK(best.velocity_gain ==
        Approx(std::sqrt(p.velocity_weight / p.control_weight)).epsilon(1e-3));
  // And it fails once the regime change k ~ Lambda passes the excited modes.
  const DecoupledModes stiff = clamped_beam_modes(
      problem_at(100.0, CostWeighting::State, DampingModel::none(), InitialStates::EqualAmplitude),
      15);
  CHECK(best_uniform_damping(stiff).cost / optimal_cost(stiff) > 2.0);
}

TEST_CASE("constant modal damping costs the uniform law at small Lambda", "[locality_law]") {
  // With gamma = 2 zeta omega the optimum leaves the damped high modes alone; one uniform d
  // cannot: the excess grows as Lambda falls (derivation Section 4).
  const auto excess = [](double lambda) {
    const DecoupledModes modes =
        clamped_beam_modes(problem_at(lambda, CostWeighting::State, DampingModel::modal(5e-5),
                                      InitialStates::EqualAmplitude),
                           15);
    return best_uniform_damping(modes).cost / optimal_cost(modes) - 1.0;
  };
  CHECK(excess(1.0) > excess(2.0));
  CHECK(excess(2.0) > excess(4.0));
}

TEST_CASE("decoupled modes refuse bad input", "[locality_law]") {
  NormalisedLawProblem p;
  p.control_weight = 0.0;
  CHECK_THROWS_AS(clamped_beam_modes(p, 15), std::invalid_argument);
  p.control_weight = 0.01;
  CHECK_THROWS_AS(clamped_beam_modes(p, 14), std::invalid_argument);
  p.damping.kind = beamlqr::DampingKind::Modal;
  p.damping.ratio = -1.0;
  CHECK_THROWS_AS(infinite_beam_modes(p), std::invalid_argument);
  DecoupledModes modes = clamped_beam_modes(NormalisedLawProblem{}, 15);
  modes.initial_variance.setZero();
  CHECK_THROWS_AS(optimal_cost(modes), std::invalid_argument);
}
