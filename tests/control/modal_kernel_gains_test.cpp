// The Galerkin-truncated modal Riccati equation of the PDE beam (kernel study, specification of the
// analytic kernels): with N_tr = 10 unit-norm modes the state (q_n, q_n') decouples into
// q_n'' = -gamma_n q_n + u_n with Q = I, R = I, gamma_n = k_n^4, so the numerical CARE of
// the 20-state system must reproduce the closed-form 2x2 gains of analytic::modal_riccati_gains.
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>

#include "beamlqr/analytic/modal_riccati_gains.hpp"
#include "beamlqr/analytic/spectrum.hpp"
#include "beamlqr/control/care.hpp"

TEST_CASE("CARE of the truncated modal beam reproduces the closed-form kernel gains",
          "[control][analytic]") {
  constexpr int kModes = 10;
  constexpr int n = 2 * kModes;
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n, n);
  Eigen::MatrixXd B = Eigen::MatrixXd::Zero(n, kModes);
  Eigen::VectorXd gamma(kModes);
  for (int i = 0; i < kModes; ++i) {
    const double k = beamlqr::analytic::clamped_clamped_root(i + 1);
    gamma(i) = k * k * k * k;
    A(i, kModes + i) = 1.0;        // x = (q, q')
    A(kModes + i, i) = -gamma(i);  // q'' = -gamma q + u
    B(kModes + i, i) = 1.0;
  }
  const Eigen::MatrixXd Q = Eigen::MatrixXd::Identity(n, n);
  const Eigen::MatrixXd R = Eigen::MatrixXd::Identity(kModes, kModes);
  const beamlqr::control::CareResult result = beamlqr::control::solve_care(A, B, Q, R);
  REQUIRE(result.info == beamlqr::ComputationInfo::Success);

  // Balancing puts every mode on its own scale, so each entry is accurate to a few eps
  // relative to the Cauchy-Schwarz scale sqrt(P_ii P_jj) of a PSD matrix (n eps for the
  // O(n) rounded operations per entry, 64 for the Schur reduction and refinement).
  const double eps = std::numeric_limits<double>::epsilon();
  const auto bound = [&](int a, int b) {
    return 64 * n * eps * std::sqrt(result.P(a, a) * result.P(b, b));
  };
  for (int i = 0; i < kModes; ++i) {
    const beamlqr::analytic::ModalRiccatiGains exact =
        beamlqr::analytic::modal_riccati_gains(gamma(i));
    const int v = kModes + i;
    CAPTURE(i, gamma(i), exact.p12, bound(i, v));
    CHECK(std::abs(result.P(i, i) - exact.p11) <= bound(i, i));
    CHECK(std::abs(result.P(i, v) - exact.p12) <= bound(i, v));
    CHECK(std::abs(result.P(v, v) - exact.p22) <= bound(v, v));
    // The feedback u_i = -(p12 q_i + p22 q_i') is exactly the kernel study's gain pair.
    CHECK(std::abs(result.gain(i, i) - exact.p12) <= bound(i, v));
    CHECK(std::abs(result.gain(i, v) - exact.p22) <= bound(v, v));
  }
  // Decoupling: no cross-mode entries beyond the same scale.
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      if (i % kModes != j % kModes) CHECK(std::abs(result.P(i, j)) <= bound(i, j));
}
