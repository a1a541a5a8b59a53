// `beamlqr convergence`: the real binary on a small run, and its refusals.
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "cli/run_command.hpp"

namespace fs = std::filesystem;
using namespace beamlqr::test;

TEST_CASE("beamlqr convergence writes errors, profiles, the width sweep and the summary", "[cli]") {
  const SuccessfulRun run("convergence",
                          "convergence --elements 4,8 --x0 1/3 --costs l2 --ntr 60 "
                          "--control-weights 1e-8,1 --width-elements 16 --width-grid 401");
  CHECK(run.result.err.empty());
  CHECK(run.summary["study"] == "convergence");
  const nlohmann::json& series = run.summary["convergence"]["series"];
  REQUIRE(series.size() == 2);  // position and velocity
  for (const nlohmann::json& s : series) {
    REQUIRE(s["samples"].size() == 2);
    // Refining from 4 to 8 elements reduces the error.
    CHECK(s["samples"][1]["max_error"].get<double>() < s["samples"][0]["max_error"].get<double>());
  }
  CHECK(series[1]["delta_weight"].get<double>() == 1.0);  // velocity, L2, c = 1
  REQUIRE(run.summary["width"]["samples"].size() == 2);
  CHECK(run.summary["width"]["samples"][0]["lambda"].get<double>() == Approx(10.0));
  // header + 2 series x 2 meshes
  CHECK(line_count(slurp(run.dir / "kernel_errors.csv")) == 5);
  CHECK(slurp(run.dir / "kernel_profiles.csv").rfind("cost,kernel,x0,xi,analytic,fem_4,fem_8", 0) ==
        0);
  CHECK(line_count(slurp(run.dir / "kernel_width.csv")) == 3);
  CHECK(line_count(slurp(run.dir / "kernel_width_profiles.csv")) == 402);
}

TEST_CASE("beamlqr convergence rejects bad input with one line, status 2 and no files", "[cli]") {
  const fs::path dir = fresh_temp_dir("convergence-bad");
  for (const std::string args : {"convergence --x0 0",
                                 "convergence --x0 1",
                                 "convergence --x0 1.5",
                                 "convergence --x0 -1/3",
                                 "convergence --x0 ''",
                                 "convergence --control-weights 0",
                                 "convergence --control-weights -1e-4",
                                 "convergence --control-weights 1e-8,,1",
                                 "convergence --elements ''",
                                 "convergence --elements 20,10",
                                 "convergence --elements 10,10",
                                 "convergence --elements 1,10",
                                 "convergence --elements 10,x",
                                 "convergence --costs paper",
                                 "convergence --ntr 0",
                                 "convergence --ntr 1000001",
                                 "convergence --width-elements 1",
                                 "convergence --width-grid 2",
                                 "convergence --max-memory 0",
                                 "convergence --elements 4000 --max-memory 1",
                                 "convergence --elements 5000",
                                 "convergence --control-weights 1e-50"}) {
    check_rejected(args, dir);
  }
  check_missing_out_rejected("convergence --elements 4");
}

TEST_CASE("beamlqr convergence refuses a run above the memory limit with the estimate", "[cli]") {
  const fs::path dir = fresh_temp_dir("convergence-memory");
  const CommandResult result =
      run_beamlqr("convergence --elements 10,3000 --max-memory 0.5 --out '" + dir.string() + "'");
  CHECK(result.status == 2);
  CHECK(result.err.find("3000 elements") != std::string::npos);
  CHECK(result.err.find("needs an estimated") != std::string::npos);
  CHECK(result.err.find("limit of 0.5 GiB") != std::string::npos);
  CHECK_FALSE(fs::exists(dir));
}

TEST_CASE("beamlqr convergence --help documents the subcommand", "[cli]") {
  check_help_lists("convergence", {"--elements", "--x0", "--costs", "--ntr", "--control-weights",
                                   "--width-elements", "--width-grid", "--max-memory", "--out"});
}
