// The FEM kernels converge to the PDE kernels at the orders the derivation predicts, and the
// width of the optimal feedback follows the infinite beam's symbol.
#include "beamlqr/studies/kernel_convergence_study.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <limits>

#include "beamlqr/core/allocation_budget.hpp"
#include "beamlqr/studies/kernel_width_study.hpp"

using namespace beamlqr;
using studies::KernelConvergenceSeries;

namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();

const studies::KernelConvergenceResult& small_run() {
  static const studies::KernelConvergenceResult result = [] {
    studies::KernelConvergenceSpec spec;
    spec.elements = {8, 16, 32};
    spec.truncation = 100;
    return studies::run_kernel_convergence_study(spec);
  }();
  return result;
}

}  // namespace

TEST_CASE(
    "off the nodes the FEM kernels converge as h^3 (max) and h^3.5 (L2) in the element "
    "holding x0",
    "[studies]") {
  int checked = 0;
  for (const KernelConvergenceSeries& s : small_run().series) {
    if (std::abs(s.x0 - 1.0 / 3.0) > 1e-15) continue;
    CAPTURE(fem::to_string(s.cost), analytic::to_string(s.kernel));
    // The Hermite interpolant misses the jump of the Green's function's third derivative at
    // x0 by O(h^3) on one element (fem-kernel.md, Section 4). The ratios of successive errors
    // tend to 2^p with O(h) corrections: at h <= 1/8 the fitted order is within 0.1.
    CHECK(s.max_error_order == Approx(3.0).margin(0.1));
    CHECK(s.l2_error_order == Approx(3.5).margin(0.1));
    for (const studies::KernelErrorSample& e : s.samples) {
      CHECK(e.in_fit);
      CHECK(std::abs(e.max_error_offset) < 1.0);  // within one element of x0
    }
    // The analytic limit is converged far below the finest FEM error.
    CHECK(s.limit_change <= 100 * kEps * s.reference_scale);
    CHECK(s.limit_change < s.samples.back().max_error / 1e6);
    ++checked;
  }
  CHECK(checked == 4);
}

TEST_CASE("at a node the Green's part of the FEM kernel is exact", "[studies]") {
  const studies::KernelConvergenceResult& run = small_run();
  for (std::size_t i = 0; i < run.series.size(); ++i) {
    const KernelConvergenceSeries& s = run.series[i];
    if (s.x0 != 0.5) continue;
    // The series at x0 = 1/3 with the same cost and kernel: two entries later (series are
    // cost-major, then x0, then position/velocity).
    const KernelConvergenceSeries& off = run.series[i + 2];
    REQUIRE(off.kernel == s.kernel);
    REQUIRE(off.cost == s.cost);
    for (std::size_t m = 0; m < s.samples.size(); ++m) {
      CAPTURE(fem::to_string(s.cost), analytic::to_string(s.kernel), s.samples[m].elements);
      // What is left is the smooth remainder of weight O(gamma^-3) and rounding: at least
      // 1e3 below the off-node error on every mesh (the interpolation error of the Green's
      // function's jump is absent at a node).
      CHECK(s.samples[m].max_error < off.samples[m].max_error / 1e3);
    }
  }
}

TEST_CASE("the fitted delta weight converges as h^4 to the symbol's", "[studies]") {
  for (const KernelConvergenceSeries& s : small_run().series) {
    CAPTURE(fem::to_string(s.cost), analytic::to_string(s.kernel));
    // w_h - w_inf = sum (f_n - w_inf) omega_n^2 / sum omega_n^2 ~ n / sum omega_n^2 = O(h^4).
    CHECK(s.delta_weight_order == Approx(4.0).margin(0.15));
    const bool velocity = s.kernel == analytic::FeedbackKernel::Velocity;
    const double exact =
        s.cost == fem::FieldCost::L2 ? (velocity ? 1.0 : 0.0) : (velocity ? std::sqrt(2.0) : 0.5);
    CHECK(s.delta_weight == exact);
  }
}

TEST_CASE("the position kernel's width and tails follow the infinite beam's symbol", "[studies]") {
  studies::KernelWidthSpec spec;
  spec.control_weights = {1e-20, 1e-16, 1e-12, 1.0};
  spec.fem_elements = 160;
  spec.grid_points = 4001;
  const studies::KernelWidthResult run = studies::run_kernel_width_study(spec);
  REQUIRE(run.samples.size() == 4);
  // lambda = 316: the FWHM (0.0103) is under two elements of this mesh, so only the PDE kernel
  // is held to the prediction.
  const studies::KernelWidthSample& narrow = run.samples[0];
  REQUIRE(narrow.analytic.tail.extrema >= 3);
  CHECK(narrow.analytic.tail.decay_rate == Approx(narrow.predicted.decay_rate).epsilon(0.01));
  CHECK(narrow.analytic.tail.wavenumber == Approx(narrow.predicted.wavenumber).epsilon(0.02));
  CHECK(narrow.analytic.fwhm == Approx(narrow.predicted.fwhm).epsilon(0.01));
  // lambda = 31.6: the tail reaches the clamps before it can be fitted, the width still
  // follows the infinite beam (reflection exp(-alpha / 2) ~ 2.5e-3).
  const studies::KernelWidthSample& wide = run.samples[2];
  CHECK(wide.analytic.fwhm == Approx(wide.predicted.fwhm).epsilon(0.01));
  CHECK(wide.fem.fwhm == Approx(wide.predicted.fwhm).epsilon(0.01));
  const studies::KernelWidthSample& local = run.samples[1];  // lambda = 100
  for (const studies::KernelShape* shape : {&local.analytic, &local.fem}) {
    // The s^(-3/2) exp(-alpha s) law has O(1/(lambda s)) corrections, a few percent at
    // lambda s >= 10 (kWidthTailStart): 1 % on the rate, 2 % on the oscillation; the peak and
    // FWHM differ from the infinite beam's by the clamps' reflection exp(-alpha / 2) ~ 1e-8.
    REQUIRE(shape->tail.extrema >= 3);
    CHECK(shape->tail.decay_rate == Approx(local.predicted.decay_rate).epsilon(0.01));
    CHECK(shape->tail.wavenumber == Approx(local.predicted.wavenumber).epsilon(0.02));
    CHECK(shape->fwhm == Approx(local.predicted.fwhm).epsilon(0.01));
    CHECK(shape->peak == Approx(local.predicted.peak).epsilon(1e-3));
  }
  // c = 1 (the paper's normalised problem): lambda L = 1 < k_1, the kernel is ~ G / 2, as
  // wide as the beam allows; the infinite beam's width (3.3) does not apply, and there is no
  // exponential tail on the beam.
  const studies::KernelWidthSample& global = run.samples[3];
  CHECK(global.analytic.fwhm < global.predicted.fwhm / 5);
  CHECK(global.analytic.fwhm == Approx(global.fem.fwhm).epsilon(1e-3));
  CHECK(std::isnan(global.analytic.tail.decay_rate));
}

TEST_CASE("the convergence and width specs refuse bad input before computing", "[studies]") {
  studies::KernelConvergenceSpec spec;
  spec.elements = {20, 10};
  CHECK_THROWS_WITH(spec.validate(), Catch::Contains("strictly increasing"));
  spec.elements = {1, 10};
  CHECK_THROWS_WITH(spec.validate(), Catch::Contains("2..4000 elements"));
  spec.elements = {};
  CHECK_THROWS_WITH(spec.validate(), Catch::Contains("list of meshes is empty"));
  spec = {};
  spec.positions = {0.5, 1.0};
  CHECK_THROWS_WITH(spec.validate(), Catch::Contains("must lie in (0, 1)"));
  spec = {};
  spec.memory_limit_bytes = 0.0;
  CHECK_THROWS_WITH(spec.validate(), Catch::Contains("memory_limit_bytes must be > 0"));

  studies::KernelWidthSpec width;
  width.control_weights = {1e-8, 0.0};
  CHECK_THROWS_WITH(width.validate(), Catch::Contains("finite and positive"));
  width.control_weights = {1e-60};
  CHECK_THROWS_WITH(width.validate(), Catch::Contains("more than 10^6 modes"));
  width.control_weights = {};
  CHECK_THROWS_WITH(width.validate(), Catch::Contains("empty"));
}

TEST_CASE("the convergence and width specs refuse a run above the memory limit", "[studies]") {
  // 3000 elements: 40 dense matrices of 6000 DOFs, 40 x 6000^2 x 8 bytes = 10.7 GiB.
  studies::KernelConvergenceSpec spec;
  spec.elements = {10, 3000};
  CHECK(spec.estimated_bytes() == 40.0 * 6000 * 6000 * 8);
  spec.memory_limit_bytes = 1e9;  // the run's own limit, below the process-wide one
  try {
    spec.validate();
    FAIL("no AllocationError");
  } catch (const AllocationError& error) {
    CHECK_THAT(error.what(), Catch::Contains("kernel convergence study: the structural LQR of "
                                             "the finest mesh, 3000 elements") &&
                                 Catch::Contains("needs an estimated 10.7 GiB of memory") &&
                                 Catch::Contains("limit of 0.931 GiB") &&
                                 Catch::Contains("memory_limit_bytes"));
    CHECK(error.limit_bytes() == 1'000'000'000);
  }
  // With no limit of its own the process-wide one decides: the same mechanism.
  spec.memory_limit_bytes = std::numeric_limits<double>::infinity();
  {
    const ScopedAllocationLimit machine(std::uint64_t{8} << 30);
    CHECK_THROWS_WITH(spec.validate(),
                      Catch::Contains("limit of 8 GiB") && Catch::Contains("set_allocation_limit"));
  }
  {  // A run's own limit never raises the process-wide one.
    const ScopedAllocationLimit machine(std::uint64_t{8} << 30);
    spec.memory_limit_bytes = 1e12;
    CHECK_THROWS_AS(spec.validate(), AllocationError);
  }

  // The width sweep: a 10^6-point grid on 4000 elements, 10^6 x 8000 doubles of FEM basis.
  studies::KernelWidthSpec width;
  width.grid_points = 1'000'000;
  width.fem_elements = 4000;
  {
    const ScopedAllocationLimit machine(std::uint64_t{16} << 30);
    CHECK_THROWS_AS(width.validate(), AllocationError);
    CHECK_THROWS_WITH(width.validate(),
                      Catch::Contains("kernel width study: the FEM basis and kernels on 1000000 "
                                      "grid points of a 4000-element mesh") &&
                          Catch::Contains("GiB of memory") && Catch::Contains("limit of 16 GiB"));
  }
  width.memory_limit_bytes = -1.0;
  CHECK_THROWS_WITH(width.validate(), Catch::Contains("memory_limit_bytes must be > 0"));
}
