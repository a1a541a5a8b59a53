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
  const SuccessfulRun run("lqr", "lqr --layout nodal --elements 10");
  CHECK(run.result.err.empty());
  CHECK(run.summary["layout"] == "nodal");
  CHECK(run.summary["controller"] == "lqr");
  CHECK_FALSE(run.summary.contains("scenario"));
  CHECK(run.summary["states"] == 36);  // 4 N_e - 4
  CHECK(run.summary["J"].get<double>() > 0.0);
  CHECK(run.summary["closed_loop_max_real"].get<double>() < 0.0);
  const nlohmann::json& are = run.summary["are"];
  CHECK(are["relative_residual"].get<double>() <= 1e-14);  // the residual target
  CHECK(are["seconds"].get<double>() >= 0.0);
  CHECK(are["method"] == "schur");
  CHECK(are["iterations"].get<int>() >= 0);
  CHECK(are["condition_estimate"].get<double>() >= 1.0);
}

TEST_CASE("beamlqr lqr: both methods give the same J", "[cli]") {
  const SuccessfulRun schur("lqr-schur", "lqr --layout point --elements 8");
  const SuccessfulRun sign("lqr-sign", "lqr --layout point --elements 8 --method sign-function");
  CHECK(sign.summary["are"]["method"] == "sign-function");
  // Two independent methods: J agrees within their forward-error estimates (x 10).
  const double tolerance = 10 * (schur.summary["are"]["forward_error_estimate"].get<double>() +
                                 sign.summary["are"]["forward_error_estimate"].get<double>());
  CHECK(std::abs(schur.summary["J"].get<double>() - sign.summary["J"].get<double>()) <=
        tolerance * schur.summary["J"].get<double>());
}

TEST_CASE("beamlqr lqr rejects bad input with one line and no output", "[cli]") {
  const fs::path dir = fresh_temp_dir("lqr-bad");
  const fs::path out = dir / "out";
  for (const std::string& arguments :
       {"lqr --layout nowhere --out '" + out.string() + "'",
        "lqr --controller nobody --out '" + out.string() + "'",
        // The layout and the controller replaced the retired --scenario.
        "lqr --scenario point --out '" + out.string() + "'",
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

TEST_CASE("beamlqr lqr with extreme weights writes no unproven J", "[cli][scaling]") {
  // Weights 1e-300 against 1e300: the energy-cost P underflows the double range. It used to
  // exit 0 with "success", a relative residual of 0.22 and J = 3e-16 against a Lyapunov
  // cost of 1e-302; now the run fails numerically, naming the limit, and writes nothing.
  const fs::path dir = fresh_temp_dir("lqr-extreme");
  const fs::path out = dir / "out";
  for (const char* options :
       {"--cost energy --layout field --weights 1e-300,1e-300,1e300",
        "--cost energy --layout field --weights 1e300,1e300,1e-300",
        "--cost l2 --layout field --weights 1e-200,1e-200,1e200", "--q 1e300 --r 1e-300",
        "--q 1e-300 --r 1e300", "--layout point --q 1e-300 --r 1e300"}) {
    const auto result =
        run_beamlqr(std::string("lqr --elements 10 ") + options + " --out '" + out.string() + "'");
    CAPTURE(options, result.err);
    if (result.status == 0) {
      // A success must be a proven one, with a J that its Lyapunov cost confirms.
      const nlohmann::json summary = nlohmann::json::parse(slurp(out / "summary.json"));
      CHECK(summary["are"]["info"] == "success");
      CHECK(summary["are"]["forward_error_estimate"].get<double>() <= 0.1);
      fs::remove_all(out);
    } else {
      CHECK(result.status == 1);
      CHECK(line_count(result.err) == 1);
      CHECK_FALSE(fs::exists(out));
    }
  }
  fs::remove_all(dir);
}

TEST_CASE("beamlqr lqr --layout point: response, gain profiles, locality, band trade-off",
          "[cli][studies]") {
  const SuccessfulRun run("lqr-point-study",
                          "lqr --layout point --elements 8 --horizon 0.5 --samples 501");
  // The defaults are exactly 1/3, 1/2, 2/3 of L = 1 m.
  CHECK(run.summary["actuators_x_m"][0].get<double>() == 1.0 / 3.0);
  CHECK(run.summary["actuators_x_m"][2].get<double>() == 2.0 / 3.0);
  // J = x0^T P x0 and its Lyapunov evaluation agree to the CARE forward error
  // (x 10) plus the Lyapunov rounding (as in tests/control/lqr_test.cpp, 28
  // states).
  const double tolerance =
      10 * run.summary["are"]["forward_error_estimate"].get<double>() + 64 * 28 * 2.2e-16;
  CHECK(std::abs(run.summary["J_lyapunov"].get<double>() - run.summary["J"].get<double>()) <=
        tolerance * run.summary["J"].get<double>());
  CHECK(run.summary["settling_time_s"].get<double>() > 0.0);
  CHECK(run.summary["settling_time_s"].get<double>() < 0.5);
  CHECK(run.summary["open_loop"]["settling_time_s"].is_null());  // still ringing
  CHECK(run.summary["cross_check"]["agrees"] == true);
  const nlohmann::json& band = run.summary["band_tradeoff"];
  REQUIRE(band.size() >= 2);
  CHECK(band.back()["half_width"] == 8);
  CHECK(band.back()["J_ratio_to_lqr"].get<double>() == Approx(1.0).epsilon(1e-9));
  for (const char* name :
       {"energy.csv", "control.csv", "deflection_closed.csv", "deflection_open.csv", "nodes.csv",
        "gain_profiles.csv", "locality.csv", "distance_profile.csv", "band_tradeoff.csv"}) {
    CAPTURE(name);
    CHECK(fs::exists(run.dir / name));
  }
  // 3 actuators x 7 interior nodes of profile rows, plus the header.
  CHECK(line_count(slurp(run.dir / "gain_profiles.csv")) == 22);
  // The envelope at every one of the 501 samples; every node in the 50 ms window
  // at 1001 times (a 50 us step resolves the excited modes).
  CHECK(line_count(slurp(run.dir / "deflection_envelope.csv")) == 502);
  CHECK(line_count(slurp(run.dir / "deflection_closed.csv")) == 1002);
  CHECK(line_count(slurp(run.dir / "deflection_open.csv")) == 1002);
  {
    std::istringstream envelope(slurp(run.dir / "deflection_envelope.csv"));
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
}

TEST_CASE(
    "beamlqr lqr --layout point --controller collocated: inherited gains, J ratio >= 1, best scale",
    "[cli][studies]") {
  const SuccessfulRun run(
      "lqr-collocated",
      "lqr --layout point --controller collocated --elements 8 --horizon 0.5 --samples 201");
  REQUIRE(run.summary["gains"].size() == 3);
  for (const auto& gain : run.summary["gains"]) CHECK(gain.get<double>() > 0.0);
  CHECK(run.summary["closed_loop_max_real"].get<double>() < 0.0);
  const double ratio = run.summary["J_ratio_to_lqr"].get<double>();
  CHECK(ratio >= 1.0);
  const double best = run.summary["best_scale"]["J_ratio_to_lqr"].get<double>();
  CHECK(best >= 1.0);
  CHECK(best <= ratio);
  CHECK(run.summary["J"].get<double>() == Approx(ratio * run.summary["J_lqr"].get<double>()));
  CHECK(fs::exists(run.dir / "collocated_gains.csv"));
  CHECK(fs::exists(run.dir / "scale_sweep.csv"));
}

TEST_CASE("beamlqr lqr --layout nodal writes the eight gain blocks", "[cli][studies]") {
  const SuccessfulRun run("lqr-distributed-blocks",
                          "lqr --layout nodal --elements 6 --horizon 0.2 "
                          "--samples 101 --normalization unit-max");
  const std::string blocks = slurp(run.dir / "gain_blocks.csv");
  CHECK(blocks.rfind("actuator_node,sensor_node,f_1z,f_2z,f_1theta,f_2theta,tau_1z,tau_2z,"
                     "tau_1theta,tau_2theta\n",
                     0) == 0);
  CHECK(line_count(blocks) == 1 + 5 * 5);  // interior nodes 1..5
  CHECK(line_count(slurp(run.dir / "locality.csv")) == 1 + 8);
  CHECK(run.summary["normalization"] == "unit-max");
}

TEST_CASE("beamlqr lqr: custom actuators, weights and saturated actuators", "[cli][studies]") {
  const SuccessfulRun run("lqr-custom",
                          "lqr --layout point --elements 5 --actuators 0.25,3/5 --q 0.5 --r 2 "
                          "--horizon 0.02 --samples 21 --saturation 1e-3");
  CHECK(run.summary["inputs"] == 2);
  CHECK(run.summary["actuators_x_m"][1].get<double>() == 3.0 / 5.0);
  CHECK(run.summary["q"].get<double>() == 0.5);
  CHECK(run.summary["r"].get<double>() == 2.0);
  CHECK(run.summary["saturation"]["peak_control_effort"].get<double>() <= 1e-3);
}

TEST_CASE("beamlqr lqr --cost l2: the consistent cost on nodal loads and on a control field",
          "[cli][studies]") {
  const SuccessfulRun nodal("lqr-l2-nodal",
                            "lqr --cost l2 --elements 6 --horizon 0.05 --samples 51");
  const SuccessfulRun field(
      "lqr-l2-field", "lqr --cost l2 --layout field --elements 6 --horizon 0.05 --samples 51");
  CHECK(nodal.summary["cost"]["name"] == "l2");
  CHECK(nodal.summary["cost"]["weights"][2].get<double>() == 0.01);
  CHECK(nodal.summary["layout"] == "nodal");
  CHECK(field.summary["layout"] == "field");
  CHECK_FALSE(nodal.summary.contains("q"));
  // f = M u: one optimal control problem, so one optimal cost (CARE forward errors).
  const double tolerance = 10 * (nodal.summary["are"]["forward_error_estimate"].get<double>() +
                                 field.summary["are"]["forward_error_estimate"].get<double>()) +
                           64 * 20 * 2.2e-16;
  CHECK(std::abs(nodal.summary["J"].get<double>() - field.summary["J"].get<double>()) <=
        tolerance * field.summary["J"].get<double>());
  CHECK(line_count(slurp(field.dir / "gain_blocks.csv")) == 1 + 5 * 5);
}

TEST_CASE("beamlqr locality: every cost on a small mesh", "[cli][studies]") {
  const SuccessfulRun run("locality", "locality --elements 6 --half-widths 0,1,6");
  REQUIRE(run.summary["rows"].size() == 6);
  for (const nlohmann::json& row : run.summary["rows"]) {
    CHECK(row["care_relative_residual"].get<double>() <= 16 * 2.2e-16);
    CHECK(row["decentralized"]["J_ratio_to_lqr"].get<double>() >= 1.0 - 1e-9);
    CHECK(row["bands"].size() == 3);
  }
  CHECK(line_count(slurp(run.dir / "locality_bands.csv")) == 1 + 6 * 3);
  CHECK(line_count(slurp(run.dir / "locality_gains.csv")) == 1 + 6);
}

TEST_CASE("beamlqr locality rejects bad input with one line and no files", "[cli][studies]") {
  const fs::path dir = fresh_temp_dir("locality-bad");
  for (const std::string& arguments :
       {std::string("locality --elements 1"), std::string("locality --elements 010x"),
        std::string("locality --elements 1000"), std::string("locality --half-widths -1"),
        std::string("locality --half-widths 1.5"), std::string("locality --cases l2/point"),
        std::string("locality --cases ''")}) {
    beamlqr::test::check_rejected(arguments, dir / "out");
  }
  fs::remove_all(dir);
  check_help_lists("locality", {"--elements", "--half-widths", "--cases", "--out"});
  check_missing_out_rejected("locality --elements 4");
}

TEST_CASE("beamlqr lqr rejects bad study input with one line and no files", "[cli][studies]") {
  const fs::path dir = fresh_temp_dir("lqr-bad-study");
  for (const std::string& arguments :
       {std::string("lqr --layout point --actuators 0,1/2"),
        std::string("lqr --layout point --actuators 1/2,1"),
        std::string("lqr --layout point --controller collocated --actuators 1.5"),
        std::string("lqr --layout point --actuators 1/0"), std::string("lqr --q 0"),
        std::string("lqr --q -1"), std::string("lqr --r 0"), std::string("lqr --r -0.1"),
        std::string("lqr --layout diagonal"), std::string("lqr --normalization max"),
        std::string("lqr --normalization paper"),
        // The collocated feedback needs point forces; the banded LQR a width the CLI lacks.
        std::string("lqr --controller collocated"),
        std::string("lqr --controller collocated --layout field"),
        std::string("lqr --controller banded"), std::string("lqr --horizon 0"),
        std::string("lqr --saturation 0"), std::string("lqr --saturation -1"),
        // The consistent field costs: bad weights, weights of the other cost, layouts they
        // do not apply to, options of other layouts.
        std::string("lqr --cost l3"), std::string("lqr --cost l2 --weights 1,0.01"),
        std::string("lqr --cost l2 --weights -1,0.01,0.01"),
        std::string("lqr --cost energy --weights 1,0.01,0"),
        std::string("lqr --cost l2 --weights 0,0,1"), std::string("lqr --cost l2 --q 0.1"),
        std::string("lqr --cost energy --r 0.1"), std::string("lqr --weights 1,1,1"),
        std::string("lqr --cost l2 --normalization unit-max"),
        std::string("lqr --layout point --cost l2"),
        std::string("lqr --layout field --actuators 1/2"),
        std::string("lqr --layout nodal --actuators 1/3"), std::string("lqr --layout everywhere"),
        std::string("lqr --actuators 1/2"), std::string("lqr --bc free-free")}) {
    beamlqr::test::check_rejected(arguments + " --elements 5", dir / "out");
  }
  fs::remove_all(dir);
}

TEST_CASE("beamlqr lqr --help documents the subcommand; --out is required", "[cli]") {
  check_help_lists("lqr", {"--layout", "--controller", "--cost", "--weights", "--bc", "--elements",
                           "--method", "--q", "--r", "--actuators", "--horizon", "--samples",
                           "--normalization", "--saturation", "--out"});
  check_missing_out_rejected("lqr --layout point --elements 4");
}
