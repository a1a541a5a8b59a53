// The kernel study (paper Section 2, eqs. 26-30) read through run_kernel_study, without the
// binary: its grid, the peaks as direct modal sums, the closed forms of the delta weights and
// of the position kernel's limit G/2 (with the truncation tail bounded), the half wavelength
// pi / k_N against the 50-digit roots of reference_roots.hpp, and every validation error.
#include "beamlqr/studies/kernel_study.hpp"

#include <boost/math/constants/constants.hpp>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>

#include "analytic/reference_roots.hpp"
#include "beamlqr/analytic/modes.hpp"
#include "beamlqr/core/allocation_budget.hpp"

namespace {

using beamlqr::analytic::CostWeighting;
using beamlqr::analytic::FeedbackKernel;
using beamlqr::studies::KernelMeasurement;
using beamlqr::studies::KernelProfiles;
using beamlqr::studies::KernelStudyResult;
using beamlqr::studies::KernelStudySpec;
using beamlqr::studies::KernelTruncation;
using beamlqr::studies::run_kernel_study;
using beamlqr::test::Quad50;
using Catch::Matchers::Contains;

constexpr double kEps = std::numeric_limits<double>::epsilon();
constexpr double kPi = 3.14159265358979323846;
// The unit-norm modes are bounded by |h_n| <= 2 on [0, 1] (interior amplitude sqrt 2 plus a
// boundary layer that decays like e^{-k x}), so |h_n(x0) h_n(xi)| <= 4.
constexpr double kModeProductBound = 4.0;
// pi / k_N: the root within 2 ulp (spectrum_test.cpp), one rounded division and the reference's
// rounding to double.
constexpr double kHalfWavelengthRelTol = 4 * kEps;

// A small study: one grid node and one inserted point, two truncation orders.
KernelStudySpec small_spec(CostWeighting cost = CostWeighting::State) {
  KernelStudySpec spec;
  spec.truncation_orders = {5, 20};
  spec.diagonal_points = {0.25, 1.0 / 3.0};
  spec.grid_points = 201;
  spec.cost = cost;
  return spec;
}

}  // namespace

TEST_CASE("the kernel study's defaults are the paper's Figure 2", "[studies][kernel]") {
  const KernelStudySpec spec;
  CHECK(spec.truncation_orders == std::vector<int>{5, 10, 20, 40, 80, 160});
  CHECK(spec.diagonal_points == std::vector<double>{0.1, 0.25, 0.5});
  CHECK(spec.grid_points == 1001);
  CHECK(spec.cost == CostWeighting::State);
  CHECK_NOTHROW(spec.validate());
}

TEST_CASE("the kernel study samples a uniform grid through every x0", "[studies][kernel]") {
  const KernelStudyResult result = run_kernel_study(small_spec());
  CHECK(result.grid_spacing == 1.0 / 200);
  REQUIRE(result.profiles.size() == 2);
  // 0.25 is the node 50 / 200; 1/3 is not a node and is inserted.
  CHECK(result.profiles[0].points.size() == 201);
  CHECK(result.profiles[1].points.size() == 202);
  for (const KernelProfiles& p : result.profiles) {
    CAPTURE(p.x0);
    CHECK(p.points(p.diagonal_index) == p.x0);
    CHECK(p.points(0) == 0.0);
    CHECK(p.points(p.points.size() - 1) == 1.0);
    for (Eigen::Index i = 1; i < p.points.size(); ++i) CHECK(p.points(i) > p.points(i - 1));
    // G(x0, x0) = x0^3 (1 - x0)^3 / 3, the deflection under a unit load at x0.
    const double x0 = p.x0;
    CHECK(p.green(p.diagonal_index) ==
          Approx(x0 * x0 * x0 * (1 - x0) * (1 - x0) * (1 - x0) / 3).epsilon(8 * kEps));
    REQUIRE(p.truncations.size() == 2);
    CHECK(p.truncations[0].truncation_order == 5);
    CHECK(p.truncations[1].truncation_order == 20);
    for (const KernelTruncation& t : p.truncations)
      for (const KernelMeasurement& m : t.kernels) {
        CHECK(m.profile.size() == p.points.size());
        CHECK(m.regular_profile.size() == p.points.size());
      }
  }
}

TEST_CASE("kernel peaks are the modal sums sum_n w_n h_n(x0)^2", "[studies][kernel]") {
  const CostWeighting cost = GENERATE(CostWeighting::State, CostWeighting::Energy);
  const KernelStudyResult result = run_kernel_study(small_spec(cost));
  for (const KernelProfiles& p : result.profiles) {
    for (const KernelTruncation& t : p.truncations) {
      for (const KernelMeasurement& m : t.kernels) {
        const beamlqr::analytic::ModalKernelWeights w =
            beamlqr::analytic::feedback_kernel_weights(m.kernel, t.truncation_order, cost);
        double sum = 0.0;
        double bound = 0.0;
        for (int n = 1; n <= t.truncation_order; ++n) {
          const beamlqr::analytic::ClampedClampedMode mode(n);
          const double h = mode.value(p.x0);
          sum += w.weights(n - 1) * h * h;
          // Each h_n is accurate to a few k_n eps (modes.hpp), and the sum to n eps.
          bound += std::abs(w.weights(n - 1)) * kModeProductBound * (4 * mode.wavenumber() + n);
        }
        CAPTURE(beamlqr::analytic::to_string(m.kernel), t.truncation_order, p.x0);
        CHECK(std::abs(m.metrics.peak - sum) <= bound * kEps);
        CHECK(m.profile(p.diagonal_index) == m.metrics.peak);
        CHECK(m.delta_weight == w.delta_weight);
        CHECK(m.green_coefficient == w.green_coefficient);
        // The windows are nested, so their maxima are ordered.
        CHECK(m.regular_max >= m.regular_max_beyond_mass_radius);
        CHECK(m.regular_max_beyond_mass_radius >= m.regular_max_beyond_far_distance);
        CHECK(m.regular_max == m.regular_profile.cwiseAbs().maxCoeff());
        CHECK(m.green_scale == std::abs(m.green_coefficient) * p.green.cwiseAbs().maxCoeff());
        CHECK(m.metrics.mass_fraction > 0.0);
        CHECK(m.metrics.mass_fraction <= 1.0);
      }
    }
  }
}

TEST_CASE("the delta weights are 1, 1, 0 (state) and 1, sqrt 2, 1/2 (energy)",
          "[studies][kernel]") {
  // w_inf = lim p22 = sqrt(1 + 2 lim p12) with lim p12 = 0 (state) or 1/2 (energy),
  // modal_riccati_gains.hpp; the paper's beta_inf = 1.
  const KernelStudyResult state = run_kernel_study(small_spec(CostWeighting::State));
  const KernelStudyResult energy = run_kernel_study(small_spec(CostWeighting::Energy));
  const KernelTruncation& s = state.profiles[0].truncations[1];
  const KernelTruncation& e = energy.profiles[0].truncations[1];
  CHECK(s.of(FeedbackKernel::Paper).delta_weight == 1.0);
  CHECK(s.of(FeedbackKernel::Velocity).delta_weight == 1.0);
  CHECK(s.of(FeedbackKernel::Position).delta_weight == 0.0);
  CHECK(e.of(FeedbackKernel::Paper).delta_weight == 1.0);
  CHECK(e.of(FeedbackKernel::Velocity).delta_weight == std::sqrt(2.0));
  CHECK(e.of(FeedbackKernel::Position).delta_weight == 0.5);
  CHECK(s.of(FeedbackKernel::Velocity).kernel == FeedbackKernel::Velocity);
  CHECK_THROWS_AS(s.of(FeedbackKernel::Green), std::invalid_argument);
  CHECK_THROWS_WITH(s.of(FeedbackKernel::Green), Contains("green"));
}

TEST_CASE("the state-cost position kernel tends to G/2 within its truncation tail",
          "[studies][kernel]") {
  // G = sum_n h_n h_n / gamma_n and K_p,N = sum_{n <= N} p12(gamma_n) h_n h_n, where
  // 0 <= 1/(2 gamma) - p12(gamma) = 1 / (2 gamma (sqrt(gamma^2 + 1) + gamma)^2) <= 1/(8 gamma^3).
  // With |h_n h_n| <= 4 and gamma_n = k_n^4 > ((n + 1/4) pi)^4 (k_n = (n + 1/2) pi + o(1)):
  //   |K_p,N - G/2| <= sum_{n <= N} 1 / (2 gamma_n^3) + 2 sum_{n > N} 1 / gamma_n
  //                 <= sum_{n <= N} 1 / (2 ((n + 1/4) pi)^12) + 2 / (3 pi^4 (N + 1/4)^3).
  const KernelStudyResult result = run_kernel_study(small_spec());
  for (const KernelProfiles& p : result.profiles) {
    double previous = std::numeric_limits<double>::infinity();
    for (const KernelTruncation& t : p.truncations) {
      const KernelMeasurement& position = t.of(FeedbackKernel::Position);
      const int ntr = t.truncation_order;
      double bound = 2 / (3 * std::pow(kPi, 4) * std::pow(ntr + 0.25, 3));
      for (int n = 1; n <= ntr; ++n) bound += 0.5 / std::pow((n + 0.25) * kPi, 12);
      CAPTURE(p.x0, ntr, position.regular_green_distance, bound);
      CHECK(position.green_coefficient == 0.5);
      CHECK(position.regular_green_distance <= bound);
      CHECK(position.regular_green_distance < previous);
      previous = position.regular_green_distance;
      // No delta part: the profile is its regular part, to the rounding of the sum.
      CHECK((position.profile - position.regular_profile).cwiseAbs().maxCoeff() <=
            8 * ntr * kEps * position.profile.cwiseAbs().maxCoeff());
    }
  }
}

TEST_CASE("the shortest half wavelength is pi / k_N of the 50-digit roots", "[studies][kernel]") {
  KernelStudySpec spec = small_spec();
  spec.truncation_orders = {1, 7, 20};
  spec.diagonal_points = {0.5};
  const KernelStudyResult result = run_kernel_study(spec);
  const Quad50 pi = boost::math::constants::pi<Quad50>();
  for (const KernelTruncation& t : result.profiles[0].truncations) {
    // k_n lies within pi/4 of (n + 1/2) pi (reference_roots.hpp).
    const Quad50 root = beamlqr::test::reference_beam_root(1, t.truncation_order + Quad50(0.5));
    const double expected = static_cast<double>(pi / root);
    CAPTURE(t.truncation_order);
    CHECK(t.shortest_half_wavelength == Approx(expected).epsilon(kHalfWavelengthRelTol));
  }
}

TEST_CASE("the kernels sharpen with N_tr", "[studies][kernel]") {
  const KernelStudyResult result = run_kernel_study(small_spec());
  for (const KernelProfiles& p : result.profiles) {
    const KernelMeasurement& coarse = p.truncations[0].of(FeedbackKernel::Velocity);
    const KernelMeasurement& fine = p.truncations[1].of(FeedbackKernel::Velocity);
    CAPTURE(p.x0);
    CHECK(fine.metrics.fwhm < coarse.metrics.fwhm);
    CHECK(fine.metrics.peak > coarse.metrics.peak);
    CHECK(fine.metrics.mass_fraction > coarse.metrics.mass_fraction);
  }
}

TEST_CASE("an invalid kernel study spec names the field and the value", "[studies][kernel]") {
  struct Case {
    const char* what;
    KernelStudySpec spec;
    const char* message;
  };
  std::vector<Case> cases;
  const auto with = [](auto change) {
    KernelStudySpec spec = small_spec();
    change(spec);
    return spec;
  };
  cases.push_back({"no N_tr", with([](KernelStudySpec& s) { s.truncation_orders.clear(); }),
                   "truncation_orders"});
  cases.push_back({"N_tr = 0", with([](KernelStudySpec& s) {
                     s.truncation_orders = {5, 0};
                   }),
                   "truncation_orders (N_tr) = 0"});
  cases.push_back({"N_tr > 10^6",
                   with([](KernelStudySpec& s) { s.truncation_orders = {1'000'001}; }),
                   "truncation_orders (N_tr) = 1000001"});
  cases.push_back(
      {"no x0", with([](KernelStudySpec& s) { s.diagonal_points.clear(); }), "diagonal_points"});
  cases.push_back({"x0 = 0", with([](KernelStudySpec& s) { s.diagonal_points = {0.0}; }),
                   "diagonal_points (x0) = 0"});
  cases.push_back({"x0 = 1", with([](KernelStudySpec& s) {
                     s.diagonal_points = {0.5, 1.0};
                   }),
                   "diagonal_points (x0) = 1"});
  cases.push_back({"x0 = NaN", with([](KernelStudySpec& s) {
                     s.diagonal_points = {std::numeric_limits<double>::quiet_NaN()};
                   }),
                   "diagonal_points (x0) = nan"});
  cases.push_back({"x0 twice (one profile file)", with([](KernelStudySpec& s) {
                     s.diagonal_points = {0.1, 0.5, 1.0 / 10.0};
                   }),
                   "diagonal_points (x0) = 0.1 is given twice"});
  cases.push_back(
      {"grid = 2", with([](KernelStudySpec& s) { s.grid_points = 2; }), "grid_points = 2"});
  // 74.5 GiB of mode table, refused against any machine below that (here 16 GiB).
  cases.push_back({"table too large", with([](KernelStudySpec& s) {
                     s.grid_points = 100'001;
                     s.truncation_orders = {100'000};
                   }),
                   "100001 x 100000"});
  const beamlqr::ScopedAllocationLimit machine(std::uint64_t{16} << 30);
  for (const Case& c : cases) {
    CAPTURE(c.what);
    CHECK_THROWS_AS(c.spec.validate(), std::invalid_argument);
    CHECK_THROWS_WITH(run_kernel_study(c.spec), Contains("KernelStudySpec") && Contains(c.message));
  }
}

TEST_CASE("the kernel study refuses a run above the allocation limit before any table",
          "[studies][kernel]") {
  // One mode table of 100002 points x 10^5 modes dominates: 8.0e10 bytes, 74.5 GiB.
  KernelStudySpec spec;
  spec.grid_points = 100'001;
  spec.truncation_orders = {10, 100'000};
  spec.diagonal_points = {0.5};
  const double table = 100'002.0 * 100'000 * 8;
  CHECK(spec.estimated_bytes() >= table);
  // The rest: 2 N_tr x 3 kernels + 2 profiles of 100002 points and 11 modal vectors.
  CHECK(spec.estimated_bytes() == table + 8.0 * (100'002 * 14 + 11 * 100'000 + 100'002));
  const beamlqr::ScopedAllocationLimit machine(std::uint64_t{16} << 30);
  try {
    (void)run_kernel_study(spec);
    FAIL("no AllocationError");
  } catch (const beamlqr::AllocationError& error) {
    CHECK_THAT(error.what(), Contains("KernelStudySpec: the mode tables of grid_points x max "
                                      "truncation_orders = 100001 x 100000") &&
                                 Contains("estimated 74.5 GiB") && Contains("limit of 16 GiB"));
  }
  // The default (Figure 2) spec is far inside: a 1002 x 160 table.
  CHECK(KernelStudySpec{}.estimated_bytes() < 1e7);
  CHECK_NOTHROW(KernelStudySpec{}.validate());
}
