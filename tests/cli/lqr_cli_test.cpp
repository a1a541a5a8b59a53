// `beamlqr lqr`: the real binary, its summary keys, the residual target, agreement
// of the two CARE methods on J, and the error contract (exit 2, one stderr line, no output).
// J = x0^T P x0 itself is checked against an independent Lyapunov evaluation of the LQR gain
// in tests/control/lqr_test.cpp.
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "cli/run_command.hpp"

namespace fs = std::filesystem;
using beamlqr::test::fresh_temp_dir;
using beamlqr::test::line_count;
using beamlqr::test::run_beamlqr;
using beamlqr::test::slurp;

TEST_CASE("beamlqr lqr writes J and the CARE diagnostics", "[cli]") {
  const fs::path dir = fresh_temp_dir("lqr");
  const auto result =
      run_beamlqr("lqr --scenario distributed --elements 10 --out '" + dir.string() + "'");
  REQUIRE(result.status == 0);
  CHECK(result.err.empty());
  const nlohmann::json summary = nlohmann::json::parse(slurp(dir / "summary.json"));
  CHECK(summary["scenario"] == "distributed");
  CHECK(summary["states"] == 36);  // 4 N_e - 4
  CHECK(summary["J"].get<double>() > 0.0);
  CHECK(summary["closed_loop_max_real"].get<double>() < 0.0);
  const nlohmann::json& are = summary["are"];
  CHECK(are["relative_residual"].get<double>() <= 1e-14);  // the target
  CHECK(are["seconds"].get<double>() >= 0.0);
  CHECK(are["method"] == "schur");
  CHECK(are["iterations"].get<int>() >= 0);
  CHECK(are["condition_estimate"].get<double>() >= 1.0);
  fs::remove_all(dir);
}

TEST_CASE("beamlqr lqr: both methods give the same J", "[cli]") {
  const fs::path schur_dir = fresh_temp_dir("lqr-schur");
  const fs::path sign_dir = fresh_temp_dir("lqr-sign");
  REQUIRE(
      run_beamlqr("lqr --scenario point --elements 8 --out '" + schur_dir.string() + "'").status ==
      0);
  REQUIRE(run_beamlqr("lqr --scenario point --elements 8 --method sign-function --out '" +
                      sign_dir.string() + "'")
              .status == 0);
  const nlohmann::json schur = nlohmann::json::parse(slurp(schur_dir / "summary.json"));
  const nlohmann::json sign = nlohmann::json::parse(slurp(sign_dir / "summary.json"));
  CHECK(sign["are"]["method"] == "sign-function");
  // Two independent methods: J agrees within their forward-error estimates (x 10).
  const double tolerance = 10 * (schur["are"]["forward_error_estimate"].get<double>() +
                                 sign["are"]["forward_error_estimate"].get<double>());
  CHECK(std::abs(schur["J"].get<double>() - sign["J"].get<double>()) <=
        tolerance * schur["J"].get<double>());
  fs::remove_all(schur_dir);
  fs::remove_all(sign_dir);
}

TEST_CASE("beamlqr lqr rejects bad input with one line and no output", "[cli]") {
  const fs::path dir = fresh_temp_dir("lqr-bad");
  const fs::path out = dir / "out";
  for (const std::string& arguments :
       {"lqr --scenario nowhere --out '" + out.string() + "'",
        "lqr --elements 1 --out '" + out.string() + "'",
        "lqr --method newton --out '" + out.string() + "'", std::string("lqr")}) {
    const auto result = run_beamlqr(arguments);
    CAPTURE(arguments, result.err);
    CHECK(result.status == 2);
    CHECK(line_count(result.err) == 1);
    CHECK_FALSE(fs::exists(out / "summary.json"));
  }
  fs::remove_all(dir);
}
