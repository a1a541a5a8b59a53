// `beamlqr lqr`: the real binary, its summary keys, the residual target, agreement
// of the two CARE methods on J, and the error contract (exit 2, one stderr line, no output).
// J = x0^T P x0 itself is checked against an independent Lyapunov evaluation of the LQR gain
// in tests/control/lqr_test.cpp. The Section 3.4 studies (point, collocated, distributed
// gain blocks, custom actuators and weights, saturation) are checked on 5-8 element beams.
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "cli/run_command.hpp"

namespace fs = std::filesystem;
using namespace beamlqr::test;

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

TEST_CASE("beamlqr lqr --scenario point: response, gain profiles, locality, "
          "band trade-off",
          "[cli][studies]") {
  const fs::path dir = fresh_temp_dir("lqr-point-study");
  const auto result = run_beamlqr(
      "lqr --scenario point --elements 8 --horizon 0.5 --samples 501 "
      "--out '" +
      dir.string() + "'");
  REQUIRE(result.status == 0);
  const nlohmann::json summary =
      nlohmann::json::parse(slurp(dir / "summary.json"));
  // The defaults are exactly 1/3, 1/2, 2/3 of L = 1 m.
  CHECK(summary["actuators_x_m"][0].get<double>() == 1.0 / 3.0);
  CHECK(summary["actuators_x_m"][2].get<double>() == 2.0 / 3.0);
  // J = x0^T P x0 and its Lyapunov evaluation agree to the CARE forward error
  // (x 10) plus the Lyapunov rounding (as in tests/control/lqr_test.cpp, 28
  // states).
  const double tolerance =
      10 * summary["are"]["forward_error_estimate"].get<double>() +
      64 * 28 * 2.2e-16;
  CHECK(std::abs(summary["J_lyapunov"].get<double>() -
                 summary["J"].get<double>()) <=
        tolerance * summary["J"].get<double>());
  CHECK(summary["settling_time_s"].get<double>() > 0.0);
  CHECK(summary["settling_time_s"].get<double>() < 0.5);
  CHECK(summary["open_loop"]["settling_time_s"].is_null()); // still ringing
  CHECK(summary["cross_check"]["agrees"] == true);
  const nlohmann::json &band = summary["band_tradeoff"];
  REQUIRE(band.size() >= 2);
  CHECK(band.back()["half_width"] == 8);
  CHECK(band.back()["J_ratio_to_lqr"].get<double>() ==
        Approx(1.0).epsilon(1e-9));
  for (const char *name :
       {"energy.csv", "control.csv", "deflection_closed.csv",
        "deflection_open.csv", "nodes.csv", "gain_profiles.csv", "locality.csv",
        "distance_profile.csv", "band_tradeoff.csv"}) {
    CAPTURE(name);
    CHECK(fs::exists(dir / name));
  }
  // 3 actuators x 7 interior nodes of profile rows, plus the header.
  CHECK(line_count(slurp(dir / "gain_profiles.csv")) == 22);
  // The envelope at every one of the 501 samples; every node in the 50 ms window
  // at 1001 times (a 50 us step resolves the excited modes).
  CHECK(line_count(slurp(dir / "deflection_envelope.csv")) == 502);
  CHECK(line_count(slurp(dir / "deflection_closed.csv")) == 1002);
  CHECK(line_count(slurp(dir / "deflection_open.csv")) == 1002);
  {
    std::istringstream envelope(slurp(dir / "deflection_envelope.csv"));
    std::string line;
    std::getline(envelope, line);  // header
    int rows = 0;
    while (std::getline(envelope, line)) {
      std::vector<double> v;
      std::istringstream cells(line);
      for (std::string cell; std::getline(cells, cell, ',');) v.push_back(std::stod(cell));
      REQUIRE(v.size() == 7);
      // min <= mid-span <= max, open loop then closed loop.
      CHECK(v[1] <= v[3]);
      CHECK(v[3] <= v[2]);
      CHECK(v[4] <= v[6]);
      CHECK(v[6] <= v[5]);
      ++rows;
    }
    CHECK(rows == 501);
  }
  fs::remove_all(dir);
}

TEST_CASE("beamlqr lqr --scenario collocated: inherited gains, J ratio >= 1, "
          "best scale",
          "[cli][studies]") {
  const fs::path dir = fresh_temp_dir("lqr-collocated");
  const auto result =
      run_beamlqr("lqr --scenario collocated --elements 8 --horizon 0.5 "
                  "--samples 201 --out '" +
                  dir.string() + "'");
  REQUIRE(result.status == 0);
  const nlohmann::json summary =
      nlohmann::json::parse(slurp(dir / "summary.json"));
  REQUIRE(summary["gains"].size() == 3);
  for (const auto &gain : summary["gains"])
    CHECK(gain.get<double>() > 0.0);
  CHECK(summary["closed_loop_max_real"].get<double>() < 0.0);
  const double ratio = summary["J_ratio_to_lqr"].get<double>();
  CHECK(ratio >= 1.0);
  const double best = summary["best_scale"]["J_ratio_to_lqr"].get<double>();
  CHECK(best >= 1.0);
  CHECK(best <= ratio);
  CHECK(summary["J"].get<double>() ==
        Approx(ratio * summary["J_lqr"].get<double>()));
  CHECK(fs::exists(dir / "collocated_gains.csv"));
  CHECK(fs::exists(dir / "scale_sweep.csv"));
  fs::remove_all(dir);
}

TEST_CASE("beamlqr lqr --scenario distributed writes the eight gain blocks",
          "[cli][studies]") {
  const fs::path dir = fresh_temp_dir("lqr-distributed-blocks");
  const auto result =
      run_beamlqr("lqr --scenario distributed --elements 6 --horizon 0.2 "
                  "--samples 101 --normalization unit-max --out '" +
                  dir.string() + "'");
  REQUIRE(result.status == 0);
  const std::string blocks = slurp(dir / "gain_blocks.csv");
  CHECK(
      blocks.rfind(
          "actuator_node,sensor_node,f_1z,f_2z,f_1theta,f_2theta,tau_1z,tau_2z,"
          "tau_1theta,tau_2theta\n",
          0) == 0);
  CHECK(line_count(blocks) == 1 + 5 * 5); // interior nodes 1..5
  CHECK(line_count(slurp(dir / "locality.csv")) == 1 + 8);
  const nlohmann::json summary =
      nlohmann::json::parse(slurp(dir / "summary.json"));
  CHECK(summary["normalization"] == "unit-max");
  fs::remove_all(dir);
}

TEST_CASE("beamlqr lqr: custom actuators, weights and saturated actuators",
          "[cli][studies]") {
  const fs::path dir = fresh_temp_dir("lqr-custom");
  const auto result = run_beamlqr(
      "lqr --scenario point --elements 5 --actuators 0.25,3/5 --q 0.5 --r 2 "
      "--horizon 0.02 --samples 21 --saturation 1e-3 --out '" +
      dir.string() + "'");
  REQUIRE(result.status == 0);
  const nlohmann::json summary =
      nlohmann::json::parse(slurp(dir / "summary.json"));
  CHECK(summary["inputs"] == 2);
  CHECK(summary["actuators_x_m"][1].get<double>() == 3.0 / 5.0);
  CHECK(summary["q"].get<double>() == 0.5);
  CHECK(summary["r"].get<double>() == 2.0);
  CHECK(summary["saturation"]["peak_control_effort"].get<double>() <= 1e-3);
  fs::remove_all(dir);
}

TEST_CASE("beamlqr lqr rejects bad study input with one line and no files",
          "[cli][studies]") {
  const fs::path dir = fresh_temp_dir("lqr-bad-study");
  for (const std::string &arguments :
       {std::string("lqr --scenario point --actuators 0,1/2"),
        std::string("lqr --scenario point --actuators 1/2,1"),
        std::string("lqr --scenario collocated --actuators 1.5"),
        std::string("lqr --scenario point --actuators 1/0"),
        std::string("lqr --q 0"), std::string("lqr --q -1"),
        std::string("lqr --r 0"), std::string("lqr --r -0.1"),
        std::string("lqr --scenario diagonal"),
        std::string("lqr --normalization max"), std::string("lqr --horizon 0"),
        std::string("lqr --saturation 0"),
        std::string("lqr --saturation -1")}) {
    beamlqr::test::check_rejected(arguments + " --elements 5", dir / "out");
  }
  fs::remove_all(dir);
}

TEST_CASE("beamlqr lqr --help documents the subcommand; --out is required", "[cli]") {
  check_help_lists("lqr", {"--scenario", "--elements", "--method", "--q", "--r", "--actuators",
                           "--horizon", "--samples", "--normalization", "--saturation", "--out"});
  check_missing_out_rejected("lqr --scenario point --elements 4");
}
