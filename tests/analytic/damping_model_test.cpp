// The damping models' name table, text form and modal coefficients (core/damping_model.hpp).
#include "beamlqr/core/damping_model.hpp"

#include <catch2/catch.hpp>
#include <stdexcept>
#include <string>

using beamlqr::DampingKind;
using beamlqr::DampingModel;
using beamlqr::parse_damping_model;

TEST_CASE("every damping kind's name parses back", "[damping_model]") {
  for (const DampingKind kind : beamlqr::kDampingKinds)
    CHECK(beamlqr::parse_damping_kind(beamlqr::to_string(kind)) == kind);
  CHECK_THROWS_WITH(beamlqr::parse_damping_kind("viscous"),
                    Catch::Contains("'none', 'modal', 'external', 'kelvin-voigt' or 'rayleigh'"));
}

TEST_CASE("the text form of a damping model round-trips", "[damping_model]") {
  const DampingModel models[] = {
      DampingModel::none(), DampingModel::modal(5e-5), DampingModel::external(2.0436e-3),
      DampingModel::kelvin_voigt(1.0 / 3.0), DampingModel::rayleigh(0.1, 2e-7)};
  for (const DampingModel& model : models) {
    const DampingModel back = parse_damping_model(beamlqr::to_string(model));
    CHECK(back.kind == model.kind);
    CHECK(back.ratio == model.ratio);
    CHECK(back.alpha == model.alpha);
    CHECK(back.beta == model.beta);
  }
  CHECK(beamlqr::to_string(DampingModel::rayleigh(0.1, 2e-7)) == "rayleigh:0.1,2e-07");
}

TEST_CASE("modal coefficients of each model", "[damping_model]") {
  const double omega = 30.0;
  CHECK(DampingModel::none().modal_coefficient(omega) == 0.0);
  CHECK(DampingModel::modal(0.01).modal_coefficient(omega) == 2.0 * 0.01 * omega);
  CHECK(DampingModel::external(0.5).modal_coefficient(omega) == 0.5);
  CHECK(DampingModel::kelvin_voigt(1e-3).modal_coefficient(omega) == 1e-3 * omega * omega);
  CHECK(DampingModel::rayleigh(0.5, 1e-3).modal_coefficient(omega) == 0.5 + 0.9);
  // A time axis stretched by T: gamma(omega / T) T is the same physical damping.
  const double T = 1.5;
  const DampingModel rayleigh = DampingModel::rayleigh(0.5, 1e-3);
  CHECK(rayleigh.in_time_unit(T).modal_coefficient(omega * T) ==
        Approx(T * rayleigh.modal_coefficient(omega)).epsilon(1e-15));
}

TEST_CASE("bad damping models are refused with the problem named", "[damping_model]") {
  CHECK_THROWS_WITH(parse_damping_model("modal:-1"), Catch::Contains("'-1'"));
  CHECK_THROWS_WITH(parse_damping_model("rayleigh:1"), Catch::Contains("takes 2 coefficient"));
  CHECK_THROWS_WITH(parse_damping_model("none:0"), Catch::Contains("takes 0 coefficient"));
  CHECK_THROWS_AS(parse_damping_model("modal:nan"), std::invalid_argument);
  CHECK_THROWS_AS(parse_damping_model("modal:inf"), std::invalid_argument);
  CHECK_THROWS_AS(parse_damping_model("modal:1e400"), std::invalid_argument);
  CHECK_THROWS_AS(parse_damping_model("modal:"), std::invalid_argument);
  CHECK_THROWS_AS(parse_damping_model("external:1,"), std::invalid_argument);
  CHECK_THROWS_AS(parse_damping_model("bogus"), std::invalid_argument);
  CHECK_THROWS_AS(DampingModel::modal(-0.1), std::invalid_argument);
  DampingModel mixed{DampingKind::External, 0.1, 1.0, 0.0};  // a ratio the model does not use
  CHECK_THROWS_WITH(mixed.validate(), Catch::Contains("not a coefficient of this model"));
}
