// The locality sweep: at full width every banded variant is the LQR, the decentralized law
// never beats the LQR, the consistent cost's nodal gain is symmetric where the paper's is
// not, and the sweep refuses bad specs.
#include "beamlqr/studies/locality_study.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <limits>

#include "beamlqr/core/error.hpp"

namespace {

using beamlqr::studies::LocalityRow;
using beamlqr::studies::LocalityStudySpec;

constexpr double kEpsilon = std::numeric_limits<double>::epsilon();

// Cost ratios of an exact Lyapunov solve against x0^T P x0 on 24 states: the CARE forward
// error (tiny on these small beams) plus a few n eps of each solve.
constexpr double kCostTolerance = 1e3 * 24 * kEpsilon;

}  // namespace

TEST_CASE("run_locality_study on a small beam, every case", "[studies][locality]") {
  LocalityStudySpec spec;
  spec.elements = {6};
  spec.half_widths = {0, 1, 6};
  const std::vector<LocalityRow> rows = beamlqr::studies::run_locality_study(spec);
  REQUIRE(rows.size() == spec.cases.size());
  for (const LocalityRow& row : rows) {
    CAPTURE(row.case_name);
    CHECK(row.elements == 6);
    CHECK(row.care_relative_residual <= 16 * kEpsilon);
    REQUIRE(row.bands.size() == 3);
    const beamlqr::studies::BandedGainResult& full = row.bands.back();
    CHECK(std::abs(full.cost_ratio - 1.0) <= kCostTolerance);
    CHECK(std::abs(full.displacement_banded_cost_ratio - 1.0) <= kCostTolerance);
    CHECK(std::abs(full.velocity_banded_cost_ratio - 1.0) <= kCostTolerance);
    // The LQR is optimal among all static gains, so also against u = -c w_t.
    CHECK(row.decentralized.cost_ratio >= 1.0 - kCostTolerance);
    CHECK(row.decentralized.closed_loop_max_real < 0.0);  // passive damping is stabilizing
    CHECK(row.displacement.bandwidth_99_m >= 0.0);
    CHECK(row.displacement.bandwidth_99_m <= 1.0);  // within the beam's length
    // Each controller's speed: the decay rate is the rightmost pole's, and a settling time,
    // where the energy falls to 1 % within the horizon, lies inside it.
    CHECK(row.decentralized.speed.slowest_decay_rate == -row.decentralized.closed_loop_max_real);
    CHECK(row.lqr_speed.slowest_decay_rate > 0.0);
    for (const auto* speed : {&row.lqr_speed, &row.decentralized.speed}) {
      if (speed->settling_time_s) {
        CHECK(*speed->settling_time_s > 0.0);
        CHECK(*speed->settling_time_s <= spec.response.horizon_s);
      }
      CHECK(speed->peak_control_effort > 0.0);
    }
  }
  // Consistent weights on nodal loads: F_1 = M Phi diag(p12) Phi^T M is symmetric; the
  // paper's R = r I on newtons and newton-metres is not.
  const auto find = [&](const std::string& name) -> const LocalityRow& {
    for (const LocalityRow& row : rows)
      if (row.case_name == name) return row;
    FAIL("no case " << name);
    return rows.front();
  };
  CHECK(find("l2/nodal").displacement_asymmetry <= 1e3 * kEpsilon);
  CHECK(find("energy/nodal").displacement_asymmetry <= 1e3 * kEpsilon);
  CHECK(find("paper/nodal").displacement_asymmetry > 0.1);
  CHECK(std::isnan(find("paper/point").displacement_asymmetry));
}

TEST_CASE("run_locality_study refuses bad specs", "[studies][locality][errors]") {
  LocalityStudySpec spec;
  spec.elements = {};
  CHECK_THROWS_WITH(beamlqr::studies::run_locality_study(spec), Catch::Contains("no meshes"));
  spec.elements = {1};
  CHECK_THROWS_WITH(beamlqr::studies::run_locality_study(spec), Catch::Contains(">= 2"));
  spec.elements = {6};
  spec.half_widths = {-1};
  CHECK_THROWS_WITH(beamlqr::studies::run_locality_study(spec), Catch::Contains("half width"));
  spec.half_widths = {0};
  spec.damping_min_scale = 0.0;
  CHECK_THROWS_WITH(beamlqr::studies::run_locality_study(spec), Catch::Contains("damping"));
  spec.damping_min_scale = 1e-3;
  spec.cases = {};
  CHECK_THROWS_WITH(beamlqr::studies::run_locality_study(spec), Catch::Contains("no cases"));
}
