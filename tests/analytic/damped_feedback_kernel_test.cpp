// The damped modal kernel weights of the normalised clamped beam (damped_feedback_kernel.hpp).
//
// References: the undamped weights of feedback_kernel.hpp; the high-mode limits of
// derivations/locality-law.md Section 4 with the rates of approach derived below; the FEM
// comparison is in tests/fem/damped_feedback_kernel_fem_test.cpp (it needs fem and control).
//
// Rates of approach (Omega = k_n^4, R = b + 2 p12 -> R_inf, coef = lim Omega (p12 - lim p12) =
// a/2 (State) or -a^2/(8c) (Energy), S_inf = sqrt(alpha^2 + R_inf/c)). Each weight is its
// limit times a product of factors 1 + O(.), bounded as follows (first order; the checks allow
// twice the bound):
// * Position, State: Omega w = (a/c) 2 / (1 + sqrt(1 + a/(c Omega^2))): deviation <= a/(4 c
//   Omega^2). Energy: Omega r / (-a^2/(8c^2)) = 4/(1 + s)^2, s = sqrt(1 + a/(c Omega)):
//   deviation <= s - 1 <= a/(2 c Omega).
// * Velocity, bounded damping: r = (2 (p12 - lim p12)/c) / (S_n + S_inf); the numerator is as
//   the position gain, and |S_n - S_inf| <= 2 |coef| / (c Omega S_inf), so the denominator adds
//   at most |coef| / (c Omega S_inf^2).
// * Velocity, Kelvin-Voigt / Rayleigh (g = alpha + beta Omega):
//   Omega w / (R_inf/(2 c beta)) = (R/R_inf) (beta Omega/g) 2/(1 + sqrt(1 + R/(c g^2))):
//   deviation <= 2 |coef| / (Omega R_inf) + alpha/(beta Omega) + R/(4 c beta^2 Omega^2).
// * Velocity, modal (g = 2 zeta k^2): k^2 w / (R_inf/(4 c zeta)) = (R/R_inf) 2/(1 + sqrt(1 +
//   R/(c g^2))): deviation <= 2 |coef| / (Omega R_inf) + R/(16 c zeta^2 Omega).
#include "beamlqr/analytic/damped_feedback_kernel.hpp"

#include <Eigen/Core>
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "beamlqr/analytic/spectrum.hpp"
#include "beamlqr/core/error.hpp"

namespace {
using beamlqr::DampingKind;
using beamlqr::DampingModel;
using beamlqr::analytic::clamped_clamped_root;
using beamlqr::analytic::CostWeighting;
using beamlqr::analytic::damped_feedback_kernel_weights;
using beamlqr::analytic::feedback_kernel_weights;
using beamlqr::analytic::FeedbackKernel;
using beamlqr::analytic::ModalKernelWeights;
using beamlqr::analytic::ModeNormalization;

constexpr double kEps = std::numeric_limits<double>::epsilon();

double relative_difference(double value, double reference) {
  return std::abs(value - reference) / std::abs(reference);
}

// Non-unit weights, so that a, b and c cannot be swapped unnoticed.
constexpr double kA = 1.5;
constexpr double kB = 0.5;
constexpr double kC = 2.0;
constexpr double kAlpha = 0.3;
constexpr double kBeta = 0.01;
constexpr double kZeta = 0.02;

std::vector<DampingModel> damping_models() {
  return {DampingModel::none(), DampingModel::modal(kZeta), DampingModel::external(kAlpha),
          DampingModel::kelvin_voigt(kBeta), DampingModel::rayleigh(kAlpha, kBeta)};
}

struct Case {
  FeedbackKernel kernel;
  CostWeighting cost;
  DampingModel damping;
};

double coef(CostWeighting cost) {
  return cost == CostWeighting::State ? kA / 2 : -kA * kA / (8 * kC);
}
double r_inf(CostWeighting cost) { return cost == CostWeighting::State ? kB : kA + kB; }

// The numerator's deviation: the position gain's (header).
double position_deviation(CostWeighting cost, double omega2) {
  return cost == CostWeighting::State ? kA / (4 * kC * omega2 * omega2) : kA / (2 * kC * omega2);
}

// The limit and the rate of one case (file header): r_n ~ leading / k_n^power.
struct Expected {
  double delta;
  double leading;  // r_n ~ leading / k_n^power
  int power;
  double green;
  double deviation;  // first-order bound on |r_n k^power / leading - 1| at this mode
};

Expected expected(const Case& c, double k) {
  const double omega2 = std::pow(k, 4);
  const double alpha = c.damping.alpha;
  const double beta = c.damping.beta;
  const double r = r_inf(c.cost);
  if (c.kernel == FeedbackKernel::Position) {
    const double delta = c.cost == CostWeighting::State ? 0.0 : kA / (2 * kC);
    return {delta, coef(c.cost) / kC, 4, coef(c.cost) / kC, position_deviation(c.cost, omega2)};
  }
  switch (c.damping.kind) {
    case DampingKind::None:
    case DampingKind::External: {
      const double s_inf = std::sqrt(alpha * alpha + r / kC);
      const double leading = coef(c.cost) / (kC * s_inf);
      return {s_inf - alpha, leading, 4, leading,
              position_deviation(c.cost, omega2) +
                  std::abs(coef(c.cost)) / (kC * omega2 * s_inf * s_inf)};
    }
    case DampingKind::KelvinVoigt:
    case DampingKind::Rayleigh: {
      const double leading = r / (2 * kC * beta);
      const double g = alpha + beta * omega2;
      return {0.0, leading, 4, leading,
              2 * std::abs(coef(c.cost)) / (omega2 * r) + alpha / (beta * omega2) +
                  (r + 2 * std::abs(coef(c.cost)) / omega2) / (4 * kC * g * g)};
    }
    case DampingKind::Modal:
      break;
  }
  const double leading = r / (4 * kC * kZeta);
  return {0.0, leading, 2, 0.0,
          2 * std::abs(coef(c.cost)) / (omega2 * r) +
              (r + 2 * std::abs(coef(c.cost)) / omega2) / (16 * kC * kZeta * kZeta * omega2)};
}

}  // namespace

TEST_CASE("without damping and a = b = 1 the damped weights are the undamped ones",
          "[analytic][kernel][damping]") {
  const int ntr = 3000;
  for (const FeedbackKernel kernel : {FeedbackKernel::Velocity, FeedbackKernel::Position}) {
    for (const CostWeighting cost : {CostWeighting::State, CostWeighting::Energy}) {
      for (const double c : {1.0, 0.01, 7.0}) {
        INFO(beamlqr::analytic::to_string(kernel)
             << " " << beamlqr::analytic::to_string(cost) << " c = " << c);
        const ModalKernelWeights damped =
            damped_feedback_kernel_weights(kernel, cost, 1.0, 1.0, c, DampingModel::none(), ntr);
        const ModalKernelWeights reference =
            feedback_kernel_weights(kernel, ntr, cost, ModeNormalization::MassNormalized, c);
        REQUIRE(damped.weights.size() == ntr);
        REQUIRE(damped.regular_weights.size() == ntr);
        // Two evaluations of the same closed forms (hypot and sqrt in a different order): a
        // few eps apart, the regular parts relative to themselves.
        double worst = 0.0;
        double worst_regular = 0.0;
        for (int i = 0; i < ntr; ++i) {
          worst = std::max(worst, relative_difference(damped.weights(i), reference.weights(i)));
          worst_regular = std::max(
              worst_regular,
              relative_difference(damped.regular_weights(i), reference.regular_weights(i)));
        }
        CHECK(worst <= 4 * kEps);
        CHECK(worst_regular <= 16 * kEps);
        if (reference.delta_weight == 0.0)
          CHECK(damped.delta_weight == 0.0);
        else
          CHECK(relative_difference(damped.delta_weight, reference.delta_weight) <= 2 * kEps);
        CHECK(relative_difference(damped.green_coefficient, reference.green_coefficient) <=
              2 * kEps);
      }
    }
  }
}

TEST_CASE("the damped weights approach their delta weight at the derived rate",
          "[analytic][kernel][damping]") {
  const int ntr = 100000;
  const std::vector<int> modes = {10, 100, 1000, 10000, 100000};
  for (const DampingModel& damping : damping_models()) {
    for (const FeedbackKernel kernel : {FeedbackKernel::Velocity, FeedbackKernel::Position}) {
      for (const CostWeighting cost : {CostWeighting::State, CostWeighting::Energy}) {
        INFO(beamlqr::to_string(damping) << " " << beamlqr::analytic::to_string(kernel) << " "
                                         << beamlqr::analytic::to_string(cost));
        const Case c{kernel, cost, damping};
        const ModalKernelWeights w =
            damped_feedback_kernel_weights(kernel, cost, kA, kB, kC, damping, ntr);
        const Expected limit = expected(c, clamped_clamped_root(1));
        CHECK(std::abs(w.delta_weight - limit.delta) <= 4 * kEps * limit.delta);
        CHECK(std::abs(w.green_coefficient - limit.green) <= 2 * kEps * std::abs(limit.green));
        // The split holds at every mode to the rounding of one addition.
        double worst_split = 0.0;
        for (int i = 0; i < ntr; ++i)
          worst_split =
              std::max(worst_split, std::abs(w.regular_weights(i) + w.delta_weight - w.weights(i)) /
                                        (std::abs(w.weights(i)) + w.delta_weight));
        CHECK(worst_split <= 4 * kEps);
        for (const int n : modes) {
          const double k = clamped_clamped_root(n);
          const Expected e = expected(c, k);
          const double scaled = w.regular_weights(n - 1) * std::pow(k, e.power) / e.leading;
          INFO("n = " << n << ": k^p r_n / leading - 1 = " << scaled - 1 << ", bound "
                      << e.deviation);
          // The rate itself, and the full weight against delta + leading / k^p.
          CHECK(std::abs(scaled - 1) <= 2 * e.deviation + 64 * kEps);
          const double predicted = e.delta + e.leading / std::pow(k, e.power);
          CHECK(std::abs(w.weights(n - 1) - predicted) <=
                2 * e.deviation * std::abs(e.leading) / std::pow(k, e.power) +
                    4 * kEps * std::abs(predicted));
        }
      }
    }
  }
}

TEST_CASE("the position weights do not depend on the damping", "[analytic][kernel][damping]") {
  for (const CostWeighting cost : {CostWeighting::State, CostWeighting::Energy}) {
    const ModalKernelWeights reference = damped_feedback_kernel_weights(
        FeedbackKernel::Position, cost, kA, kB, kC, DampingModel::none(), 200);
    for (const DampingModel& damping : damping_models()) {
      const ModalKernelWeights w =
          damped_feedback_kernel_weights(FeedbackKernel::Position, cost, kA, kB, kC, damping, 200);
      CHECK(w.weights == reference.weights);
      CHECK(w.regular_weights == reference.regular_weights);
      CHECK(w.delta_weight == reference.delta_weight);
      CHECK(w.green_coefficient == reference.green_coefficient);
    }
  }
}

TEST_CASE("degenerate damping models fall back to the bounded limits",
          "[analytic][kernel][damping]") {
  // zeta = 0 and beta = 0 leave gamma_n = 0 (modal, Kelvin-Voigt) or alpha (Rayleigh).
  const auto velocity = [](const DampingModel& damping) {
    return damped_feedback_kernel_weights(FeedbackKernel::Velocity, CostWeighting::State, kA, kB,
                                          kC, damping, 50);
  };
  const ModalKernelWeights none = velocity(DampingModel::none());
  const ModalKernelWeights external = velocity(DampingModel::external(kAlpha));
  for (const DampingModel& damping : {DampingModel::modal(0.0), DampingModel::kelvin_voigt(0.0)}) {
    const ModalKernelWeights w = velocity(damping);
    CHECK(w.delta_weight == none.delta_weight);
    CHECK(w.weights == none.weights);
    CHECK(w.green_coefficient == none.green_coefficient);
  }
  const ModalKernelWeights rayleigh = velocity(DampingModel::rayleigh(kAlpha, 0.0));
  CHECK(rayleigh.delta_weight == external.delta_weight);
  CHECK(rayleigh.weights == external.weights);

  // State cost, b = 0, no damping: w_n ~ sqrt(a / c) / k^2, no delta part, no Green's
  // coefficient; with external damping a Green's coefficient a / (2 c alpha).
  const ModalKernelWeights bare = damped_feedback_kernel_weights(
      FeedbackKernel::Velocity, CostWeighting::State, kA, 0.0, kC, DampingModel::none(), 2000);
  CHECK(bare.delta_weight == 0.0);
  CHECK(bare.green_coefficient == 0.0);
  CHECK(bare.regular_weights == bare.weights);
  const double k = clamped_clamped_root(2000);
  CHECK(relative_difference(bare.weights(1999) * k * k / std::sqrt(kA / kC), 1.0) <= 1e-12);
  const ModalKernelWeights damped =
      damped_feedback_kernel_weights(FeedbackKernel::Velocity, CostWeighting::State, kA, 0.0, kC,
                                     DampingModel::external(kAlpha), 10);
  CHECK(damped.delta_weight == 0.0);
  CHECK(relative_difference(damped.green_coefficient, kA / (2 * kC * kAlpha)) <= 2 * kEps);
}

TEST_CASE("damped_feedback_kernel_weights rejects invalid input naming the value",
          "[analytic][kernel][damping]") {
  const DampingModel none = DampingModel::none();
  const auto call = [&](FeedbackKernel kernel, double a, double b, double c,
                        const DampingModel& damping, int ntr) {
    return damped_feedback_kernel_weights(kernel, CostWeighting::State, a, b, c, damping, ntr);
  };
  using Catch::Contains;
  const FeedbackKernel v = FeedbackKernel::Velocity;
  CHECK_THROWS_AS(call(FeedbackKernel::Paper, 1, 1, 1, none, 5), std::invalid_argument);
  CHECK_THROWS_WITH(call(FeedbackKernel::Paper, 1, 1, 1, none, 5), Contains("'paper'"));
  CHECK_THROWS_WITH(call(FeedbackKernel::Green, 1, 1, 1, none, 5), Contains("'green'"));
  CHECK_THROWS_WITH(call(v, 1, 1, 1, none, 0), Contains("ntr must be >= 1, got 0"));
  CHECK_THROWS_WITH(call(v, -1, 1, 1, none, 5), Contains("displacement weight a"));
  CHECK_THROWS_WITH(call(v, -1, 1, 1, none, 5), Contains("-1"));
  CHECK_THROWS_WITH(call(v, std::nan(""), 1, 1, none, 5), Contains("nan"));
  CHECK_THROWS_WITH(call(v, 1, -0.5, 1, none, 5), Contains("velocity weight b"));
  CHECK_THROWS_WITH(call(v, 1, std::numeric_limits<double>::infinity(), 1, none, 5),
                    Contains("inf"));
  CHECK_THROWS_WITH(call(v, 1, 1, 0, none, 5), Contains("control weight c"));
  CHECK_THROWS_WITH(call(v, 1, 1, -2, none, 5), Contains("-2"));
  CHECK_THROWS_WITH(call(v, 1, 1, std::nan(""), none, 5), Contains("control weight c"));
  DampingModel negative;
  negative.kind = DampingKind::External;
  negative.alpha = -0.25;
  CHECK_THROWS_AS(call(v, 1, 1, 1, negative, 5), std::invalid_argument);
  CHECK_THROWS_WITH(call(v, 1, 1, 1, negative, 5), Contains("invalid damping model"));
  CHECK_THROWS_WITH(call(v, 1, 1, 1, negative, 5), Contains("-0.25"));
  DampingModel stray;  // kind None with an alpha it does not use
  stray.alpha = 0.5;
  CHECK_THROWS_WITH(call(v, 1, 1, 1, stray, 5), Contains("alpha"));
  // An undamped mode the cost does not see has no stabilizing solution.
  CHECK_THROWS_AS(call(v, 0, 0, 1, none, 5), beamlqr::NumericalError);
}
