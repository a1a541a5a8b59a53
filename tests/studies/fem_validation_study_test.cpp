// The FEM validation study (paper Sections 3.1-3.2) read through run_fem_validation_study,
// without the binary: the analytic frequencies against the 50-digit roots of
// reference_roots.hpp, the Rayleigh-Ritz upper bound, the convergence rows and their order
// fit (Hermite cubics: p = 4), the MAC and the shape overlay, and every validation error.
#include "beamlqr/studies/fem_validation_study.hpp"

#include <boost/math/constants/constants.hpp>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>

#include "analytic/reference_roots.hpp"
#include "beamlqr/core/allocation_budget.hpp"
#include "beamlqr/fem/convergence.hpp"

namespace {

using beamlqr::fem::BoundaryCondition;
using beamlqr::studies::FemConvergenceSample;
using beamlqr::studies::FemValidationResult;
using beamlqr::studies::FemValidationSpec;
using beamlqr::studies::run_fem_validation_study;
using beamlqr::test::Quad50;
using Catch::Matchers::Contains;

constexpr double kEps = std::numeric_limits<double>::epsilon();
// omega_n = k_n^2 sqrt(EI / rho A) / L^2: k_n within 2 ulp (spectrum_test.cpp), squared (4),
// and about six more rounded operations in EI, rho A, the root and the divisions.
constexpr double kFrequencyRelTol = 12 * kEps;
// Hermite cubics converge like h^4 in the frequencies (Strang & Fix 1973, ch. 6); in the fitted
// range k_n h / L <= 1 the next term of the error expansion, relative O((k_n h / L)^2), bends
// the fitted slope by a few hundredths at most: a window of 0.1 around 4.
constexpr double kOrderTolerance = 0.1;

// A small clamped-clamped study: 10 elements (18 modes), meshes 10, 20, 40, three modes.
FemValidationSpec small_spec(BoundaryCondition bc = BoundaryCondition::ClampedClamped) {
  FemValidationSpec spec;
  spec.parameters.elements = 10;
  spec.boundary_condition = bc;
  spec.convergence_elements = {10, 20, 40};
  spec.convergence_modes = 3;
  return spec;
}

// k_n from the 50-digit references: cos k cosh k = 1 near (n + 1/2) pi (clamped-clamped),
// = -1 near (n - 1/2) pi (clamped-free); n pi (pinned-pinned).
double reference_root(BoundaryCondition bc, int n) {
  switch (bc) {
    case BoundaryCondition::ClampedFree:
      return static_cast<double>(beamlqr::test::reference_beam_root(-1, n - Quad50(0.5)));
    case BoundaryCondition::PinnedPinned:
      return static_cast<double>(n * boost::math::constants::pi<Quad50>());
    case BoundaryCondition::ClampedClamped:
      break;
  }
  return static_cast<double>(beamlqr::test::reference_beam_root(1, n + Quad50(0.5)));
}

double reference_frequency(const beamlqr::fem::BeamParameters& p, BoundaryCondition bc, int n) {
  const double k = reference_root(bc, n);
  return k * k * std::sqrt(p.bending_stiffness() / p.mass_per_length()) / (p.length * p.length);
}

}  // namespace

TEST_CASE("the FEM validation study's defaults are the paper's beam", "[studies][fem]") {
  const FemValidationSpec spec;
  CHECK(spec.parameters.elements == 50);
  CHECK(spec.parameters.length == 1.0);
  CHECK(spec.boundary_condition == BoundaryCondition::ClampedClamped);
  CHECK(spec.modes == -1);
  CHECK(spec.convergence_elements == std::vector<int>{5, 10, 20, 40, 80, 160});
  CHECK(spec.convergence_modes == 5);
  CHECK_NOTHROW(spec.validate());
}

TEST_CASE("FEM frequencies bound the analytic ones from above", "[studies][fem]") {
  const BoundaryCondition bc =
      GENERATE(BoundaryCondition::ClampedClamped, BoundaryCondition::ClampedFree,
               BoundaryCondition::PinnedPinned);
  const FemValidationResult result = run_fem_validation_study(small_spec(bc));
  const Eigen::Index kept = result.omega_fem.size();
  // 11 nodes, 22 DOFs, minus what the supports hold: 4 (CC), 2 (CF), 2 (PP).
  CHECK(kept == (bc == BoundaryCondition::ClampedClamped ? 18 : 20));
  REQUIRE(result.omega_analytic.size() == kept);
  REQUIRE(result.relative_error.size() == kept);
  REQUIRE(result.rounding_bound.size() == kept);
  for (Eigen::Index i = 0; i < kept; ++i) {
    const int n = static_cast<int>(i + 1);
    CAPTURE(beamlqr::fem::to_string(bc), n);
    CHECK(result.omega_analytic(i) ==
          Approx(reference_frequency(result.spec.parameters, bc, n)).epsilon(kFrequencyRelTol));
    CHECK(result.relative_error(i) == result.omega_fem(i) / result.omega_analytic(i) - 1);
    // Conforming Galerkin with the consistent mass: omega_h,n >= omega_n for every n
    // (Courant-Fischer), up to the rounding level of the computed frequency.
    CHECK(result.relative_error(i) > -result.rounding_bound(i));
    if (i > 0) CHECK(result.omega_fem(i) > result.omega_fem(i - 1));
  }
}

TEST_CASE("the convergence rows and their order fit", "[studies][fem]") {
  const FemValidationResult result = run_fem_validation_study(small_spec());
  const FemValidationSpec& spec = result.spec;
  REQUIRE(result.convergence.size() == 3 * 3);
  std::vector<std::vector<double>> lengths(3), errors(3);
  for (std::size_t row = 0; row < result.convergence.size(); ++row) {
    const FemConvergenceSample& s = result.convergence[row];
    CAPTURE(s.elements, s.mode);
    CHECK(s.elements == spec.convergence_elements[row / 3]);
    CHECK(s.mode == static_cast<int>(row % 3) + 1);
    CHECK(s.element_length_m == spec.parameters.length / s.elements);
    // The analytic frequency does not depend on the mesh.
    CHECK(s.omega_analytic == result.omega_analytic(s.mode - 1));
    CHECK(s.relative_error == std::abs(s.omega_fem / s.omega_analytic - 1));
    const bool expected_in_fit =
        reference_root(BoundaryCondition::ClampedClamped, s.mode) / s.elements <= 1.0 &&
        s.relative_error >= 10 * s.rounding_bound;
    CHECK(s.in_fit == expected_in_fit);
    if (s.in_fit) {
      lengths[static_cast<std::size_t>(s.mode - 1)].push_back(s.element_length_m);
      errors[static_cast<std::size_t>(s.mode - 1)].push_back(s.relative_error);
    }
  }
  // The main mesh is also the first convergence mesh: the same frequencies.
  CHECK(result.convergence[0].omega_fem == result.omega_fem(0));
  REQUIRE(result.convergence_order.size() == 3);
  for (int mode = 1; mode <= 3; ++mode) {
    CAPTURE(mode);
    // k_3 = 11.0 > 10: mode 3 enters the fit from 20 elements on.
    CHECK(lengths[mode - 1].size() == (mode == 3 ? 2u : 3u));
    CHECK(result.convergence_order(mode - 1) ==
          beamlqr::fem::fitted_convergence_order(lengths[mode - 1], errors[mode - 1]));
    CHECK(std::abs(result.convergence_order(mode - 1) - 4) < kOrderTolerance);
  }
}

TEST_CASE("a mode without two fittable meshes has no order", "[studies][fem]") {
  FemValidationSpec spec = small_spec();
  spec.convergence_elements = {10, 20};
  const FemValidationResult result = run_fem_validation_study(spec);
  // Mode 3 (k_3 = 11.0) is in the asymptotic range at 20 elements only.
  CHECK(std::isnan(result.convergence_order(2)));
  CHECK_FALSE(std::isnan(result.convergence_order(0)));
}

TEST_CASE("the MAC and the shape overlay of the clamped-clamped beam", "[studies][fem]") {
  const FemValidationResult result = run_fem_validation_study(small_spec());
  REQUIRE(result.has_analytic_shapes());
  REQUIRE(result.mac.size() == 10);
  for (Eigen::Index i = 0; i < result.mac.size(); ++i) {
    CHECK(result.mac(i) >= 0.0);
    CHECK(result.mac(i) <= 1.0 + 4 * kEps);
  }
  // Refining the mesh brings every compared shape closer to the analytic one (modes 3-10,
  // whose MAC defect at 10 elements is far above the rounding of the MAC).
  FemValidationSpec finer = result.spec;
  finer.parameters.elements = 20;
  finer.convergence_elements = {20};
  const FemValidationResult refined = run_fem_validation_study(finer);
  REQUIRE(refined.mac.size() == 10);
  for (Eigen::Index i = 2; i < result.mac.size(); ++i) {
    CAPTURE(i + 1, 1 - result.mac(i), 1 - refined.mac(i));
    CHECK(1 - refined.mac(i) < 1 - result.mac(i));
  }
  const Eigen::Index samples = 8 * 10 + 1;
  REQUIRE(result.overlay_positions_m.size() == samples);
  CHECK(result.overlay_positions_m(0) == 0.0);
  CHECK(result.overlay_positions_m(samples - 1) == result.spec.parameters.length);
  REQUIRE(result.overlay_fem.rows() == samples);
  REQUIRE(result.overlay_fem.cols() == 4);
  REQUIRE(result.overlay_analytic.rows() == samples);
  REQUIRE(result.overlay_analytic.cols() == 4);
  for (Eigen::Index i = 0; i < 4; ++i) {
    CAPTURE(i + 1);
    // Clamped ends: the FEM interpolant is exactly zero there, the analytic mode to rounding.
    CHECK(result.overlay_fem(0, i) == 0.0);
    CHECK(result.overlay_fem(samples - 1, i) == 0.0);
    const double scale = result.overlay_analytic.col(i).cwiseAbs().maxCoeff();
    CHECK(std::abs(result.overlay_analytic(0, i)) <= 16 * kEps * scale);
    CHECK(std::abs(result.overlay_analytic(samples - 1, i)) <= 16 * kEps * scale);
    // Signed alike.
    CHECK(result.overlay_fem.col(i).dot(result.overlay_analytic.col(i)) > 0.0);
  }
}

TEST_CASE("boundary conditions without analytic shapes have no MAC", "[studies][fem]") {
  FemValidationSpec spec = small_spec(BoundaryCondition::ClampedFree);
  spec.modes = 3;
  const FemValidationResult result = run_fem_validation_study(spec);
  CHECK_FALSE(result.has_analytic_shapes());
  CHECK(result.omega_fem.size() == 3);
  CHECK(result.mac.size() == 0);
  CHECK(result.overlay_fem.cols() == 3);  // min(4, kept)
  CHECK(result.overlay_analytic.cols() == 0);
  // The cantilever is clamped at x = 0 only.
  CHECK(result.overlay_fem(0, 0) == 0.0);
  CHECK(result.overlay_fem(result.overlay_fem.rows() - 1, 0) != 0.0);
}

TEST_CASE("an invalid FEM validation spec names the field and the value", "[studies][fem]") {
  struct Case {
    const char* what;
    FemValidationSpec spec;
    const char* message;
  };
  const auto with = [](auto change) {
    FemValidationSpec spec = small_spec();
    change(spec);
    return spec;
  };
  const std::vector<Case> cases = {
      {"no elements", with([](FemValidationSpec& s) { s.parameters.elements = 0; }), "elements"},
      {"negative length", with([](FemValidationSpec& s) { s.parameters.length = -1; }), "length"},
      {"too many elements", with([](FemValidationSpec& s) { s.parameters.elements = 2001; }),
       "parameters.elements = 2001"},
      {"modes = 0", with([](FemValidationSpec& s) { s.modes = 0; }), "modes = 0"},
      {"modes = -2", with([](FemValidationSpec& s) { s.modes = -2; }), "modes = -2"},
      {"no meshes", with([](FemValidationSpec& s) { s.convergence_elements.clear(); }),
       "convergence_elements is empty"},
      {"mesh of 0", with([](FemValidationSpec& s) {
         s.convergence_elements = {5, 0};
       }),
       "convergence_elements = 0"},
      {"mesh too fine", with([](FemValidationSpec& s) {
         s.convergence_elements = {5, 3000};
       }),
       "convergence_elements = 3000"},
      {"no convergence modes", with([](FemValidationSpec& s) { s.convergence_modes = 0; }),
       "convergence_modes = 0"},
  };
  for (const Case& c : cases) {
    CAPTURE(c.what);
    CHECK_THROWS_AS(c.spec.validate(), std::invalid_argument);
    CHECK_THROWS_WITH(run_fem_validation_study(c.spec), Contains(c.message));
  }
  // What needs the model is reported by the run.
  const FemValidationSpec too_many_modes = with([](FemValidationSpec& s) { s.modes = 19; });
  CHECK_NOTHROW(too_many_modes.validate());
  CHECK_THROWS_AS(run_fem_validation_study(too_many_modes), std::invalid_argument);
  const FemValidationSpec coarse_mesh = with([](FemValidationSpec& s) {
    s.convergence_elements = {10, 2};
  });
  CHECK_THROWS_WITH(run_fem_validation_study(coarse_mesh),
                    Contains("convergence_elements = 2") && Contains("convergence_modes = 3"));
}

TEST_CASE("the FEM validation study refuses meshes above the allocation limit up front",
          "[studies][fem]") {
  // 2000 elements keeping every mode: five dense matrices of 4002 DOFs (0.64 GB) on top of
  // the sparse model. Against a 0.25 GiB limit the study is refused by validate(), before the
  // main mesh exists.
  FemValidationSpec spec = small_spec();
  spec.parameters.elements = 2000;
  CHECK(spec.estimated_bytes() > 5.0 * 4002 * 4002 * 8);
  const beamlqr::ScopedAllocationLimit limit(std::uint64_t{1} << 28);
  try {
    spec.validate();
    FAIL("no AllocationError");
  } catch (const beamlqr::AllocationError& error) {
    CHECK_THAT(error.what(), Contains("FemValidationSpec: the dense modal solves of 2000 "
                                      "elements (main mesh)") &&
                                 Contains("GiB of memory") && Contains("limit of 0.25 GiB"));
  }
  CHECK_THROWS_AS(run_fem_validation_study(spec), beamlqr::AllocationError);
  // The convergence meshes count too: with 3 modes, still the four square matrices.
  spec.parameters.elements = 10;
  spec.convergence_elements = {5, 2000};
  CHECK_THROWS_WITH(spec.validate(), Contains("of 2000 elements (finest convergence mesh)"));
  spec.convergence_elements = {5, 10};
  CHECK_NOTHROW(spec.validate());
}
