// The untruncated feedback kernels: against long plain truncations, their symmetry and
// boundary values, and the modal gains with a control weight.
#include "beamlqr/analytic/feedback_kernel_limit.hpp"

#include <Eigen/Dense>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <limits>

#include "beamlqr/analytic/modal_riccati_gains.hpp"
#include "beamlqr/analytic/spectrum.hpp"
#include "beamlqr/core/allocation_budget.hpp"

using namespace beamlqr::analytic;

namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();

Eigen::VectorXd grid(int n) { return Eigen::VectorXd::LinSpaced(n, 0.0, 1.0); }

}  // namespace

TEST_CASE("modal gains with a control weight solve the 2x2 ARE with R = c", "[analytic]") {
  for (const CostWeighting cost : {CostWeighting::State, CostWeighting::Energy})
    for (const double c : {1e-20, 1e-8, 1e-2, 1.0, 1e4})
      for (const double gamma : {500.564, 1e4, 1e12}) {
        const ModalRiccatiGains g = modal_riccati_gains(gamma, cost, c);
        // P = c [[p11, p12], [p12, p22]] solves A^T P + P A - P B B^T P / c + Q = 0.
        Eigen::Matrix2d A, P, Q;
        A << 0, 1, -gamma, 0;
        P << g.p11, g.p12, g.p12, g.p22;
        P *= c;
        Q << (cost == CostWeighting::State ? 1.0 : gamma), 0, 0, 1;
        const Eigen::Vector2d B(0, 1);
        const Eigen::Matrix2d residual =
            A.transpose() * P + P * A - P * B * B.transpose() * P / c + Q;
        // Each entry is a sum of terms as large as |A| |P| + |P|^2 / c + |Q|: rounding of a
        // few eps of that scale.
        const double scale = A.norm() * P.norm() + P.squaredNorm() / c + Q.norm();
        CHECK(residual.cwiseAbs().maxCoeff() <= 16 * kEps * scale);
      }
  CHECK_THROWS_WITH(modal_riccati_gains(1.0, CostWeighting::State, 0.0),
                    Catch::Contains("control weight c must be finite and positive"));
  CHECK_THROWS_WITH(modal_riccati_gains(1.0, CostWeighting::State, std::nan("")),
                    Catch::Contains("control weight"));
}

TEST_CASE("the Green's coefficient and delta weight are the limits of the modal weights",
          "[analytic]") {
  for (const CostWeighting cost : {CostWeighting::State, CostWeighting::Energy})
    for (const FeedbackKernel kernel : {FeedbackKernel::Position, FeedbackKernel::Velocity})
      for (const double c : {1e-8, 1.0, 100.0}) {
        const int n = 20000;
        const ModalKernelWeights w =
            feedback_kernel_weights(kernel, n, cost, ModeNormalization::MassNormalized, c);
        const double gamma = std::pow(clamped_clamped_root(n), 4);
        // w_n -> w_inf and gamma r_n -> c_G, each with a relative correction O(1 / (c gamma)).
        const double correction = 10.0 / (c * gamma) + 1e-12;
        CHECK(std::abs(w.weights(n - 1) - w.delta_weight - w.regular_weights(n - 1)) <=
              4 * kEps * std::abs(w.weights(n - 1)));
        CHECK(std::abs(gamma * w.regular_weights(n - 1) / w.green_coefficient - 1.0) <= correction);
      }
}

TEST_CASE("the kernel limit agrees with long plain truncations and is symmetric", "[analytic]") {
  const Eigen::VectorXd points = grid(101);
  for (const CostWeighting cost : {CostWeighting::State, CostWeighting::Energy})
    for (const FeedbackKernel kernel : {FeedbackKernel::Position, FeedbackKernel::Velocity}) {
      const double x0 = 0.37;
      const FeedbackKernelLimit limit = feedback_kernel_limit(kernel, cost, 1.0, x0, points, 100);
      const FeedbackKernelLimit longer = feedback_kernel_limit(kernel, cost, 1.0, x0, points, 200);
      const double scale = limit.regular.cwiseAbs().maxCoeff();
      // The neglected weights are O(N^-8): N = 100 is already converged to rounding.
      CHECK((limit.regular - longer.regular).cwiseAbs().maxCoeff() <= 100 * kEps * scale);

      // A plain truncation at N converges like |c_G| sum_{n > N} max|h|^2 / gamma_n
      // <= |c_G| 2.6 / (3 pi^4 N^3) (|h_n| <= 1.62, k_n > (n + 1/2) pi).
      const int n = 2000;
      const ModalKernelWeights w =
          feedback_kernel_weights(kernel, n, cost, ModeNormalization::MassNormalized, 1.0);
      const Eigen::MatrixXd table = clamped_clamped_mode_table(points, n);
      const Eigen::MatrixXd at_x0 = clamped_clamped_mode_table(Eigen::VectorXd::Constant(1, x0), n);
      const Eigen::VectorXd plain = modal_kernel_matrix(table, at_x0, w.regular_weights);
      const double tail = std::abs(w.green_coefficient) * 2.6 / (3 * std::pow(M_PI, 4) * n * n * n);
      CHECK((plain - limit.regular).cwiseAbs().maxCoeff() <= tail + 1000 * kEps * scale);
      CHECK((plain - limit.regular).cwiseAbs().maxCoeff() > 0.0);

      // K_reg(x0, xi) = K_reg(xi, x0), and zero at the clamps.
      const FeedbackKernelLimit at_other = feedback_kernel_limit(
          kernel, cost, 1.0, points(80), Eigen::VectorXd::Constant(1, x0), 100);
      const Eigen::Index i = 80;
      CHECK(std::abs(at_other.regular(0) - limit.regular(i)) <= 100 * kEps * scale);
      CHECK(limit.regular(0) == Approx(0.0).margin(100 * kEps * scale));
      CHECK(limit.regular(100) == Approx(0.0).margin(100 * kEps * scale));
    }
}

TEST_CASE("feedback_kernel_limit rejects what it cannot evaluate", "[analytic]") {
  const Eigen::VectorXd points = grid(5);
  CHECK_THROWS_WITH(
      feedback_kernel_limit(FeedbackKernel::Paper, CostWeighting::State, 1.0, 0.5, points, 10),
      Catch::Contains("velocity or position"));
  CHECK_THROWS_WITH(
      feedback_kernel_limit(FeedbackKernel::Position, CostWeighting::State, 1.0, 1.5, points, 10),
      Catch::Contains("x0 must lie in [0, 1]"));
  CHECK_THROWS_WITH(
      feedback_kernel_limit(FeedbackKernel::Position, CostWeighting::State, -1.0, 0.5, points, 10),
      Catch::Contains("control weight"));
  CHECK_THROWS_WITH(
      feedback_kernel_limit(FeedbackKernel::Position, CostWeighting::State, 1.0, 0.5, points, 0),
      Catch::Contains("ntr must be >= 1"));
}

TEST_CASE("feedback_kernel_limit refuses a mode table above the allocation limit", "[analytic]") {
  // 100001 points x 10^6 modes: 745 GiB of mode table, refused before the weights exist.
  const beamlqr::ScopedAllocationLimit machine(std::uint64_t{16} << 30);
  CHECK_THROWS_AS(feedback_kernel_limit(FeedbackKernel::Position, CostWeighting::State, 1.0, 0.5,
                                        grid(100'001), 1'000'000),
                  beamlqr::AllocationError);
  CHECK_THROWS_WITH(feedback_kernel_limit(FeedbackKernel::Position, CostWeighting::State, 1.0, 0.5,
                                          grid(100'001), 1'000'000),
                    Catch::Contains("feedback_kernel_limit: 100001 points x 1000000 modes") &&
                        Catch::Contains("estimated 745 GiB") && Catch::Contains("limit of 16 GiB"));
}
