// BeamParameters (paper Table 1 defaults) and the boundary conditions built from end supports.
#include "beamlqr/fem/beam_parameters.hpp"

#include <catch2/catch.hpp>
#include <limits>
#include <stdexcept>
#include <string>

#include "beamlqr/fem/boundary_condition.hpp"

namespace {
using beamlqr::fem::BeamParameters;
using beamlqr::fem::BoundaryCondition;
using beamlqr::fem::EndSupport;
using Catch::Matchers::Contains;
constexpr double kEps = std::numeric_limits<double>::epsilon();
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}  // namespace

TEST_CASE("BeamParameters defaults are the paper's Table 1", "[fem]") {
  const BeamParameters p;
  CHECK(p.length == 1.0);
  CHECK(p.width == 0.1);
  CHECK(p.thickness == 0.001);
  CHECK(p.density == 10.0);
  CHECK(p.youngs_modulus == 1e8);
  CHECK(p.damping_ratio == 5e-5);
  CHECK(p.elements == 50);
  CHECK_NOTHROW(p.validate());
  // A = b h, I = b h^3 / 12: a few roundings each.
  CHECK(p.area() == Approx(1e-4).epsilon(4 * kEps));
  CHECK(p.second_moment() == Approx(1e-10 / 12).epsilon(8 * kEps));
  CHECK(p.bending_stiffness() == Approx(1e-2 / 12).epsilon(8 * kEps));
  CHECK(p.mass_per_length() == Approx(1e-3).epsilon(4 * kEps));
  CHECK(p.element_length() == 0.02);
}

TEST_CASE("BeamParameters::validate names the bad field", "[fem]") {
  struct Case {
    const char* field;
    void (*spoil)(BeamParameters&);
  };
  const Case cases[] = {
      {"length", [](BeamParameters& p) { p.length = 0.0; }},
      {"length", [](BeamParameters& p) { p.length = kInf; }},
      {"width", [](BeamParameters& p) { p.width = -0.1; }},
      {"thickness", [](BeamParameters& p) { p.thickness = kNaN; }},
      {"density", [](BeamParameters& p) { p.density = 0.0; }},
      {"youngs_modulus", [](BeamParameters& p) { p.youngs_modulus = -1.0; }},
      {"damping_ratio", [](BeamParameters& p) { p.damping_ratio = -1e-3; }},
      {"damping_ratio", [](BeamParameters& p) { p.damping_ratio = kNaN; }},
      {"elements", [](BeamParameters& p) { p.elements = 0; }},
      {"elements", [](BeamParameters& p) { p.elements = (1 << 24) + 1; }},
      // Finite fields whose products underflow to zero.
      {"(EI)", [](BeamParameters& p) { p.thickness = 1e-120; }},
      {"(rho A)", [](BeamParameters& p) { p.density = std::numeric_limits<double>::denorm_min(); }},
  };
  for (const Case& c : cases) {
    BeamParameters p;
    c.spoil(p);
    CAPTURE(c.field);
    CHECK_THROWS_WITH(p.validate(), Contains(c.field) && Contains("BeamParameters"));
  }
  BeamParameters undamped;
  undamped.damping_ratio = 0.0;
  CHECK_NOTHROW(undamped.validate());
}

TEST_CASE("Boundary conditions are pairs of end supports", "[fem]") {
  using beamlqr::fem::end_constraints;
  using beamlqr::fem::end_supports;
  CHECK(end_constraints(EndSupport::Clamped).deflection);
  CHECK(end_constraints(EndSupport::Clamped).slope);
  CHECK(end_constraints(EndSupport::Pinned).deflection);
  CHECK_FALSE(end_constraints(EndSupport::Pinned).slope);
  CHECK_FALSE(end_constraints(EndSupport::Free).deflection);
  CHECK_FALSE(end_constraints(EndSupport::Free).slope);
  CHECK(end_supports(BoundaryCondition::ClampedClamped).left == EndSupport::Clamped);
  CHECK(end_supports(BoundaryCondition::ClampedClamped).right == EndSupport::Clamped);
  CHECK(end_supports(BoundaryCondition::ClampedFree).left == EndSupport::Clamped);
  CHECK(end_supports(BoundaryCondition::ClampedFree).right == EndSupport::Free);
  CHECK(end_supports(BoundaryCondition::PinnedPinned).left == EndSupport::Pinned);
  CHECK(end_supports(BoundaryCondition::PinnedPinned).right == EndSupport::Pinned);
}

TEST_CASE("parse_boundary_condition round-trips the names and rejects others", "[fem]") {
  using beamlqr::fem::parse_boundary_condition;
  for (const BoundaryCondition bc :
       {BoundaryCondition::ClampedClamped, BoundaryCondition::ClampedFree,
        BoundaryCondition::PinnedPinned})
    CHECK(parse_boundary_condition(beamlqr::fem::to_string(bc)) == bc);
  CHECK(std::string(beamlqr::fem::to_string(BoundaryCondition::ClampedFree)) == "clamped-free");
  for (const char* bad : {"", "clamped", "Clamped-Clamped", "free-free", "clamped-clamped "})
    CHECK_THROWS_AS(parse_boundary_condition(bad), std::invalid_argument);
  CHECK_THROWS_WITH(parse_boundary_condition("hinged"), Contains("'hinged'"));
}
