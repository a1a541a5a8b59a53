// `beamlqr law`: the real binary on a small run, and its refusals.
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "cli/run_command.hpp"

namespace fs = std::filesystem;
using namespace beamlqr::test;

TEST_CASE("beamlqr law writes the points, the thresholds and the summary", "[cli]") {
  const SuccessfulRun run("law",
                          "law --lambdas 1,3,10 --costs l2 --damping none --damping modal:5e-5 "
                          "--initial-states equal-amplitude --quiet");
  CHECK(run.result.err.empty());
  CHECK(run.summary["study"] == "law");
  CHECK(run.summary["estimate"]["seconds"].get<double>() > 0.0);
  CHECK(run.summary["estimate"]["memory_bytes"].get<double>() > 0.0);
  // 1 cost x 2 damping models x 1 initial-state metric x 3 Lambda, in that order.
  const nlohmann::json& points = run.summary["points"];
  REQUIRE(points.size() == 6);
  for (int j = 0; j < 6; ++j) {
    CAPTURE(j);
    CHECK(points[j]["cost"] == "l2");
    CHECK(points[j]["damping"] == (j < 3 ? "none" : "modal:5e-05"));
    CHECK(points[j]["initial_states"] == "equal-amplitude");
    CHECK(points[j]["elements"].get<int>() >= 50);
  }
  CHECK(points[0]["lambda"].get<double>() == 1.0);
  CHECK(points[2]["lambda"].get<double>() == 10.0);
  // Undamped, L2 cost, Lambda = 1: u = -d w_t is optimal to within 1e-5, and less so at
  // Lambda = 10 (a narrower optimal kernel).
  for (const char* model : {"fem", "refined", "analytic"}) {
    CAPTURE(model);
    const double local = points[0][model]["damping_excess"].get<double>();
    CHECK(local >= 0.0);
    CHECK(local < 1e-5);
    CHECK(points[2][model]["damping_excess"].get<double>() > local);
    // The (k, d) law contains u = -d w_t: never worse.
    CHECK(points[2][model]["stiffness_damping_excess"].get<double>() <=
          points[2][model]["damping_excess"].get<double>() * (1.0 + 1e-9) + 1e-12);
  }
  CHECK(run.summary["max_refinement_change"].get<double>() < 1e-3);
  // 2 damping models x 2 laws x 2 thresholds (0.01, 0.1).
  const nlohmann::json& thresholds = run.summary["thresholds"];
  REQUIRE(thresholds.size() == 8);
  CHECK(thresholds[0]["law"] == "damping");
  CHECK(thresholds[0]["threshold"].get<double>() == 0.01);
  // Matched performance: each cost x damping model at the target decay rate 10 1/s.
  const nlohmann::json& matched = run.summary["matched"];
  REQUIRE(matched.size() == 2);
  for (const nlohmann::json& m : matched) {
    CHECK(m["reachable"].get<bool>());
    // TOMS748 stops at 2^-45 relative in Lambda; the rate's slope in Lambda is O(1).
    CHECK(std::abs(m["optimal_decay_rate"].get<double>() / 10.0 - 1.0) < 1e-6);
    CHECK(m["optimal_settling_time_s"].get<double>() > 0.0);
    CHECK(m["optimal_peak_effort"].get<double>() > 0.0);
  }
  // The coupled checks: 1 cost x 2 damping models x 4 Lambda; the coupled CARE's J* is the
  // decoupled closed forms' to its forward error (~1e-9 on these meshes).
  const nlohmann::json& coupled = run.summary["coupled"];
  REQUIRE(coupled.size() == 8);
  for (const nlohmann::json& p : coupled) {
    CHECK(p["J_lqr"].get<double>() == Approx(p["J_decoupled"].get<double>()).epsilon(1e-7));
    CHECK(p["node_local_J_ratio"].get<double>() >= 1.0 - 1e-9);
    CHECK(p["bands"].size() == 3);
  }
  CHECK(line_count(slurp(run.dir / "law_matched.csv")) == 3);
  CHECK(line_count(slurp(run.dir / "law_coupled.csv")) == 1 + 8 * 3);
  const std::string csv = slurp(run.dir / "law_points.csv");
  CHECK(line_count(csv) == 7);  // header + 6 points
  CHECK(csv.rfind("cost,damping,initial_states,lambda,lambda_energy,control_weight,width_m,"
                  "elements,fem_damping_excess,",
                  0) == 0);
  const std::string threshold_csv = slurp(run.dir / "law_thresholds.csv");
  CHECK(line_count(threshold_csv) == 9);
  CHECK(threshold_csv.rfind("cost,damping,initial_states,law,threshold,analytic_lower,"
                            "analytic_upper,infinite_lower,infinite_upper,fem_lower,fem_upper\n",
                            0) == 0);
}

TEST_CASE("beamlqr law rejects bad input with one line, status 2 and no files", "[cli]") {
  const fs::path dir = fresh_temp_dir("law-bad");
  for (const std::string args : {"law --lambdas 3,1",
                                 "law --lambdas 1,1",
                                 "law --lambdas nan",
                                 "law --lambdas inf",
                                 "law --lambdas 0",
                                 "law --lambdas -1",
                                 "law --lambdas 1,,3",
                                 "law --lambdas ''",
                                 "law --damping modal:-1",
                                 "law --damping rayleigh:1",
                                 "law --damping bogus",
                                 "law --damping modal:nan",
                                 "law --damping ''",
                                 "law --costs paper",
                                 "law --costs l2,",
                                 "law --initial-states bogus",
                                 "law --initial-states equal-amplitude,",
                                 "law --displacement-weight 0",
                                 "law --velocity-weight -1",
                                 "law --excited-modes 0",
                                 "law --excited-modes 0x10",
                                 "law --min-elements 1",
                                 "law --elements-per-width 0",
                                 "law --lambdas 1,1000 --max-elements 100",
                                 "law --thresholds 0",
                                 "law --thresholds -0.1",
                                 "law --thresholds nan",
                                 "law --max-memory 0",
                                 "law --max-memory 0.001",
                                 "law --max-time 0.01"}) {
    check_rejected(args, dir);
  }
  check_missing_out_rejected("law --lambdas 1");
}

TEST_CASE("beamlqr law refuses a run above its limits with the estimate", "[cli]") {
  const fs::path dir = fresh_temp_dir("law-limits");
  const CommandResult memory = run_beamlqr("law --max-memory 0.001 --out '" + dir.string() + "'");
  CHECK(memory.status == 2);
  CHECK(memory.err.find("law: needs an estimated") != std::string::npos);
  const CommandResult time = run_beamlqr("law --max-time 0.01 --out '" + dir.string() + "'");
  CHECK(time.status == 2);
  CHECK(time.err.find("law: estimated to take about") != std::string::npos);
  const CommandResult mesh =
      run_beamlqr("law --lambdas 1,1000 --max-elements 100 --out '" + dir.string() + "'");
  CHECK(mesh.status == 2);
  CHECK(mesh.err.find("max_elements") != std::string::npos);
  CHECK_FALSE(fs::exists(dir));
}

TEST_CASE("beamlqr law --help documents the subcommand", "[cli]") {
  check_help_lists(
      "law", {"--lambdas", "--costs", "--damping", "--initial-states", "--displacement-weight",
              "--velocity-weight", "--excited-modes", "--elements-per-width", "--min-elements",
              "--max-elements", "--thresholds", "--max-memory", "--max-time", "--quiet", "--out"});
}

TEST_CASE("beamlqr lqr and locality take a damping model", "[cli]") {
  // No damping: J is that of the same LQR with zeta = 0, and the summary names the model.
  const SuccessfulRun undamped("lqr-undamped",
                               "lqr --layout field --cost l2 --elements 10 "
                               "--damping none --quiet");
  CHECK(undamped.summary["damping"] == "none");
  const SuccessfulRun paper("lqr-modal",
                            "lqr --layout field --cost l2 --elements 10 "
                            "--quiet");
  CHECK(paper.summary["damping"] == "modal:5e-05");
  // Damping lowers the cost of the same initial state, by ~zeta at these weights.
  CHECK(undamped.summary["J"].get<double>() > paper.summary["J"].get<double>());
  const SuccessfulRun locality("locality-rayleigh",
                               "locality --elements 10 --cases l2/field --half-widths 0 "
                               "--damping rayleigh:0.01,1e-6 --quiet");
  CHECK(locality.summary["damping"] == "rayleigh:0.01,1e-06");
}
