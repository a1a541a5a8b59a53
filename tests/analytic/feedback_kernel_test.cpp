// Truncated feedback kernels of the normalised clamped-clamped beam (seed paper eqs. 26-30).
//
// References: the paper's eq. 30 as written (alpha_n with the paper's normalisation) against
// its unit-norm form; nested scalar sums against the table product; the closed-form Green's
// function G (green_function.hpp, itself checked against its defining properties) against
// the modal sums sum h^_n h^_n / gamma_n = G and K_p = sum p12 h^_n h^_n -> G/2, with the
// truncation bound derived below; the series of the regular weights in 1/gamma (by hand,
// checked with a computer algebra system).
//
// Truncation bound. With C = sup_{n, x} |h^_n(x)| and k_n >= n pi (so gamma_n >= (n pi)^4),
//   |sum_{n > N} h^_n(x) h^_n(xi) / gamma_n| <= C^2 sum_{n > N} 1/(n pi)^4 <= C^2 / (3 pi^4 N^3),
// and since |p12 - 1/(2 gamma)| <= 1/(8 gamma^3),
//   |K_p,N - G/2| <= C^2 [ 1/(6 pi^4 N^3) + sum_{n <= N} 1/(8 gamma_n^3) ].
#include "beamlqr/analytic/feedback_kernel.hpp"

#include <Eigen/Core>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "beamlqr/analytic/green_function.hpp"
#include "beamlqr/analytic/modal_riccati_gains.hpp"
#include "beamlqr/analytic/modes.hpp"
#include "beamlqr/analytic/spectrum.hpp"
#include "beamlqr/core/allocation_budget.hpp"

namespace {
using beamlqr::analytic::clamped_clamped_green_function;
using beamlqr::analytic::clamped_clamped_mode_table;
using beamlqr::analytic::ClampedClampedMode;
using beamlqr::analytic::CostWeighting;
using beamlqr::analytic::feedback_kernel_weights;
using beamlqr::analytic::FeedbackKernel;
using beamlqr::analytic::modal_kernel_matrix;
using beamlqr::analytic::ModalKernelWeights;
using beamlqr::analytic::ModeNormalization;

constexpr double kEps = std::numeric_limits<double>::epsilon();
constexpr double kPi = 3.14159265358979323846;
// sup |h^_n| over n and x: measured 1.5881 (n = 1, at x ~ 0.5) and 1.5124 for every n >= 2
// (the profile near the ends is n-independent up to e^{-k_n}); checked below for n <= 300.
constexpr double kModeBound = 1.6;

double gamma_of_mode(int n) {
  const double k = beamlqr::analytic::clamped_clamped_root(n);
  return (k * k) * (k * k);
}

// Rounding of an N-term sum of terms bounded by C^2 / (2 gamma_1), and of G (a few eps/192).
double kernel_rounding(int ntr) {
  return 4 * ntr * kEps * kModeBound * kModeBound / (2 * gamma_of_mode(1)) + 16 * kEps / 192;
}

// Bound on |K_p,N - G/2| (file header), plus rounding.
double position_kernel_bound(int ntr) {
  double sum_cubes = 0;
  for (int n = 1; n <= ntr; ++n) sum_cubes += 1 / (8 * std::pow(gamma_of_mode(n), 3));
  const double truncation =
      kModeBound * kModeBound * (1 / (6 * std::pow(kPi, 4) * std::pow(ntr, 3)) + sum_cubes);
  return truncation + kernel_rounding(ntr);
}

Eigen::VectorXd sample_points() {
  Eigen::VectorXd points(6);
  points << 0.0, 0.1, 0.25, 1.0 / 3, 0.5, 0.9;
  return points;
}
}  // namespace

TEST_CASE("unit-norm modes are bounded by kModeBound", "[analytic][kernel]") {
  const Eigen::VectorXd grid = Eigen::VectorXd::LinSpaced(4001, 0, 1);
  const Eigen::MatrixXd table = clamped_clamped_mode_table(grid, 300);
  const double sup = table.cwiseAbs().maxCoeff();
  CHECK(sup <= kModeBound);
  CHECK(sup >= 1.58);  // h^_1 reaches 1.5881: the bound is not loose by much
}

TEST_CASE("paper eq. 30 (alpha_n, paper normalisation) equals sum beta_n h^_n h^_n",
          "[analytic][kernel]") {
  const int ntr = 40;
  const Eigen::VectorXd points = sample_points();
  const ModalKernelWeights paper = feedback_kernel_weights(
      FeedbackKernel::Paper, ntr, CostWeighting::State, ModeNormalization::Paper);
  const ModalKernelWeights unit = feedback_kernel_weights(FeedbackKernel::Paper, ntr);
  for (int n = 1; n <= ntr; ++n) {
    const ClampedClampedMode mode(n, ModeNormalization::Paper);
    const double alpha = std::pow(mode.norm_squared(), -1.5);  // eq. 27: 1 / ||h_n||^3
    const double beta = std::pow(mode.norm_squared(), -0.5);   // eq. 26: 1 / ||h_n||
    CHECK(std::abs(paper.weights(n - 1) / alpha - 1) <= 8 * kEps);
    CHECK(std::abs(unit.weights(n - 1) / beta - 1) <= 8 * kEps);
  }
  const Eigen::MatrixXd paper_kernel = modal_kernel_matrix(
      clamped_clamped_mode_table(points, ntr, ModeNormalization::Paper),
      clamped_clamped_mode_table(points, ntr, ModeNormalization::Paper), paper.weights);
  const Eigen::MatrixXd unit_kernel =
      modal_kernel_matrix(clamped_clamped_mode_table(points, ntr),
                          clamped_clamped_mode_table(points, ntr), unit.weights);
  // Each of the N terms carries a few eps of relative rounding of magnitude <= C^2 beta_1.
  const double tolerance = 16 * ntr * kEps * kModeBound * kModeBound;
  CHECK((paper_kernel - unit_kernel).cwiseAbs().maxCoeff() <= tolerance);
}

TEST_CASE("the table product equals the nested modal sum", "[analytic][kernel]") {
  const int ntr = 12;
  const Eigen::VectorXd points = sample_points();
  const Eigen::MatrixXd table = clamped_clamped_mode_table(points, ntr);
  for (const FeedbackKernel kernel : {FeedbackKernel::Paper, FeedbackKernel::Velocity,
                                      FeedbackKernel::Position, FeedbackKernel::Green}) {
    const ModalKernelWeights w = feedback_kernel_weights(kernel, ntr, CostWeighting::Energy);
    const Eigen::MatrixXd product = modal_kernel_matrix(table, table, w.weights);
    for (Eigen::Index i = 0; i < points.size(); ++i) {
      for (Eigen::Index j = 0; j < points.size(); ++j) {
        double sum = 0;
        for (int n = 1; n <= ntr; ++n) {
          const ClampedClampedMode mode(n);
          sum += w.weights(n - 1) * mode.value(points(i)) * mode.value(points(j));
        }
        CHECK(std::abs(product(i, j) - sum) <= 8 * ntr * kEps * kModeBound * kModeBound * 2);
      }
    }
  }
}

TEST_CASE("weights are the modal Riccati gains; delta + regular parts add up",
          "[analytic][kernel]") {
  const int ntr = 30;
  for (const CostWeighting cost : {CostWeighting::State, CostWeighting::Energy}) {
    const ModalKernelWeights velocity =
        feedback_kernel_weights(FeedbackKernel::Velocity, ntr, cost);
    const ModalKernelWeights position =
        feedback_kernel_weights(FeedbackKernel::Position, ntr, cost);
    const ModalKernelWeights green = feedback_kernel_weights(FeedbackKernel::Green, ntr, cost);
    for (int n = 1; n <= ntr; ++n) {
      const double gamma = gamma_of_mode(n);
      const auto gains = beamlqr::analytic::modal_riccati_gains(gamma, cost);
      CHECK(velocity.weights(n - 1) == gains.p22);
      CHECK(position.weights(n - 1) == gains.p12);
      CHECK(std::abs(green.weights(n - 1) * gamma - 1) <= 2 * kEps);
      for (const ModalKernelWeights* w : {&velocity, &position, &green}) {
        const double sum = w->delta_weight + w->regular_weights(n - 1);
        CHECK(std::abs(sum - w->weights(n - 1)) <= 4 * kEps * w->weights(n - 1));
      }
    }
  }
  CHECK(feedback_kernel_weights(FeedbackKernel::Paper, 1).delta_weight == 1);
  CHECK(feedback_kernel_weights(FeedbackKernel::Velocity, 1).delta_weight == 1);
  CHECK(feedback_kernel_weights(FeedbackKernel::Position, 1).delta_weight == 0);
  CHECK(feedback_kernel_weights(FeedbackKernel::Velocity, 1, CostWeighting::Energy).delta_weight ==
        std::sqrt(2.0));
  CHECK(feedback_kernel_weights(FeedbackKernel::Position, 1, CostWeighting::Energy).delta_weight ==
        0.5);
}

TEST_CASE("regular weights keep full accuracy when they are 1e-26", "[analytic][kernel]") {
  // gamma r_n -> c with r_n = c / gamma + O(1/gamma^2): c = 1/2 for the paper, velocity and
  // position gains of the state cost, -1/8 (position) and -1/(8 sqrt 2) (velocity) for the
  // energy cost, 1 for G. At n = 5000 (gamma ~ 6e16) |gamma r_n / c - 1| <= 1/gamma is
  // below eps, so gamma r_n must equal c to rounding; w_n - w_inf would lose every digit.
  struct Case {
    FeedbackKernel kernel;
    CostWeighting cost;
    double coefficient;
  };
  const Case cases[] = {
      {FeedbackKernel::Paper, CostWeighting::State, 0.5},
      {FeedbackKernel::Velocity, CostWeighting::State, 0.5},
      {FeedbackKernel::Position, CostWeighting::State, 0.5},
      {FeedbackKernel::Velocity, CostWeighting::Energy, -1 / (8 * std::sqrt(2.0))},
      {FeedbackKernel::Position, CostWeighting::Energy, -0.125},
      {FeedbackKernel::Green, CostWeighting::State, 1.0}};
  const int ntr = 5000;
  const double gamma = gamma_of_mode(ntr);
  for (const Case& c : cases) {
    const ModalKernelWeights w = feedback_kernel_weights(c.kernel, ntr, c.cost);
    CAPTURE(beamlqr::analytic::to_string(c.kernel));
    CHECK(std::abs(gamma * w.regular_weights(ntr - 1) / c.coefficient - 1) <=
          1 / gamma + 16 * kEps);
    CHECK(w.green_coefficient == c.coefficient);
  }
}

TEST_CASE("sum h^_n h^_n / gamma_n converges to G within the truncation bound",
          "[analytic][kernel]") {
  const Eigen::VectorXd points = sample_points();
  const Eigen::MatrixXd table = clamped_clamped_mode_table(points, 320);
  for (const int ntr : {5, 20, 80, 320}) {
    const ModalKernelWeights green = feedback_kernel_weights(FeedbackKernel::Green, ntr);
    const Eigen::MatrixXd sum =
        modal_kernel_matrix(table.leftCols(ntr), table.leftCols(ntr), green.weights);
    // Twice the K_p bound's truncation term (the full 1/gamma tail instead of half of it).
    const double bound = 2 * position_kernel_bound(ntr);
    for (Eigen::Index i = 0; i < points.size(); ++i)
      for (Eigen::Index j = 0; j < points.size(); ++j) {
        CAPTURE(ntr, points(i), points(j));
        CHECK(std::abs(sum(i, j) - clamped_clamped_green_function(points(i), points(j))) <= bound);
      }
  }
}

TEST_CASE("the position kernel tends to half the Green's function", "[analytic][kernel]") {
  const Eigen::VectorXd points = sample_points();
  const Eigen::MatrixXd table = clamped_clamped_mode_table(points, 160);
  double previous_error = std::numeric_limits<double>::infinity();
  for (const int ntr : {5, 10, 20, 40, 80, 160}) {
    const ModalKernelWeights position = feedback_kernel_weights(FeedbackKernel::Position, ntr);
    const Eigen::MatrixXd kernel =
        modal_kernel_matrix(table.leftCols(ntr), table.leftCols(ntr), position.weights);
    double error = 0;
    for (Eigen::Index i = 0; i < points.size(); ++i)
      for (Eigen::Index j = 0; j < points.size(); ++j)
        error = std::max(error, std::abs(kernel(i, j) - 0.5 * clamped_clamped_green_function(
                                                                  points(i), points(j))));
    CAPTURE(ntr, error);
    CHECK(error <= position_kernel_bound(ntr));
    CHECK(error < previous_error);
    previous_error = error;
  }
}

TEST_CASE("the regular part of the paper's kernel at N_tr = 2000 is G/2 within its bound",
          "[analytic][kernel]") {
  // beta_n - 1 = 1/(2 gamma_n) + e_n with |e_n| <= 1/(8 gamma_n^2), so
  // |K_reg,N - G/2| <= C^2 [ sum_n 1/(8 gamma_n^2) + 1/(6 pi^4 N^3) ] plus rounding. The modes
  // up to k_2000 ~ 6285 enter: a textbook-form evaluation (error ~ eps e^k) would be garbage.
  const int ntr = 2000;
  const Eigen::VectorXd points = sample_points();
  const Eigen::MatrixXd table = clamped_clamped_mode_table(points, ntr);
  const ModalKernelWeights paper = feedback_kernel_weights(FeedbackKernel::Paper, ntr);
  const Eigen::MatrixXd regular = modal_kernel_matrix(table, table, paper.regular_weights);
  double sum_squares = 0;
  for (int n = 1; n <= ntr; ++n) sum_squares += 1 / (8 * std::pow(gamma_of_mode(n), 2));
  const double bound =
      kModeBound * kModeBound * (sum_squares + 1 / (6 * std::pow(kPi, 4) * std::pow(ntr, 3))) +
      kernel_rounding(ntr);
  for (Eigen::Index i = 0; i < points.size(); ++i)
    for (Eigen::Index j = 0; j < points.size(); ++j) {
      CAPTURE(points(i), points(j));
      CHECK(std::abs(regular(i, j) - 0.5 * clamped_clamped_green_function(points(i), points(j))) <=
            bound);
    }
}

TEST_CASE("kernel functions reject bad sizes and points", "[analytic][kernel]") {
  const Eigen::VectorXd points = sample_points();
  CHECK_THROWS_AS(feedback_kernel_weights(FeedbackKernel::Paper, 0), std::invalid_argument);
  CHECK_THROWS_AS(clamped_clamped_mode_table(points, 0), std::invalid_argument);
  Eigen::VectorXd outside = points;
  outside(2) = 1.5;
  CHECK_THROWS_AS(clamped_clamped_mode_table(outside, 3), std::invalid_argument);
  const Eigen::MatrixXd table = clamped_clamped_mode_table(points, 3);
  CHECK_THROWS_AS(modal_kernel_matrix(table, table, Eigen::VectorXd::Ones(4)),
                  std::invalid_argument);
  CHECK_THROWS_AS(modal_kernel_matrix(table, table.leftCols(2), Eigen::VectorXd::Ones(3)),
                  std::invalid_argument);
  CHECK(std::string(beamlqr::analytic::to_string(FeedbackKernel::Position)) == "position");
  CHECK(std::string(beamlqr::analytic::to_string(FeedbackKernel::Green)) == "green");
  CHECK(std::string(beamlqr::analytic::to_string(FeedbackKernel::Paper)) == "paper");
  CHECK(std::string(beamlqr::analytic::to_string(FeedbackKernel::Velocity)) == "velocity");
}

TEST_CASE("kernel tables above the allocation limit are refused before they exist",
          "[analytic][kernel]") {
  // Against a 16 GiB machine: each request is estimated from its shape, as doubles, and
  // refused before its first entry is computed (none of these could be computed in a test).
  constexpr std::uint64_t kGib = std::uint64_t{1} << 30;
  const beamlqr::ScopedAllocationLimit machine(16 * kGib);
  using beamlqr::AllocationError;
  using Catch::Matchers::Contains;
  // 100001 points x 100000 modes: 8e10 bytes, 74.5 GiB.
  const Eigen::VectorXd points = Eigen::VectorXd::LinSpaced(100'001, 0.0, 1.0);
  CHECK_THROWS_AS(clamped_clamped_mode_table(points, 100'000), AllocationError);
  CHECK_THROWS_WITH(clamped_clamped_mode_table(points, 100'000),
                    Contains("clamped_clamped_mode_table: 100001 points x 100000 modes") &&
                        Contains("estimated 74.5 GiB") && Contains("limit of 16 GiB"));
  // 3 x (2^31 - 1) doubles: 48 GiB.
  CHECK_THROWS_WITH(
      feedback_kernel_weights(FeedbackKernel::Velocity, std::numeric_limits<int>::max()),
      Contains("feedback_kernel_weights: 2147483647 modes") && Contains("estimated 48 GiB"));
  // A 100001 x 100001 kernel from one mode: the tables are small, the product is not.
  const Eigen::MatrixXd one_mode = clamped_clamped_mode_table(points, 1);
  CHECK_THROWS_WITH(modal_kernel_matrix(one_mode, one_mode, Eigen::VectorXd::Ones(1)),
                    Contains("modal_kernel_matrix: a 100001 x 100001 kernel from 1 modes") &&
                        Contains("estimated 74.5 GiB"));
  // Within the limit, the same functions run: the check refuses only what exceeds it.
  CHECK(modal_kernel_matrix(one_mode.topRows(3), one_mode, Eigen::VectorXd::Ones(1)).cols() ==
        100'001);
}
