// `beamlqr kernel`: the real binary, its outputs, exit codes and error lines.
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "cli/run_command.hpp"

namespace fs = std::filesystem;
using namespace beamlqr::test;

TEST_CASE("beamlqr kernel writes profiles, metrics and the summary", "[cli]") {
  const SuccessfulRun run("kernel", "kernel --ntr 5,20 --x0 0.25,1/3 --grid 201");
  CHECK(run.result.err.empty());
  CHECK(line_count(run.result.out) == 5);  // header + 2 x 2 rows
  CHECK(run.summary["study"] == "kernel");
  CHECK(run.summary["cost"] == "state");
  REQUIRE(run.summary["kernels"].size() == 4);
  for (const nlohmann::json& entry : run.summary["kernels"]) {
    for (const char* key :
         {"ntr", "x0", "peak_paper", "peak_velocity", "peak_position", "fwhm", "mass_fraction_005"})
      CHECK(entry.contains(key));
    // The paper's and the exact velocity kernel differ by ~ 1/gamma_1^3 ~ 1e-8 relative;
    // the position kernel is ~ G/2 <= 1/384.
    CHECK(std::abs(entry["peak_paper"].get<double>() / entry["peak_velocity"].get<double>() - 1) <
          1e-6);
    CHECK(entry["peak_position"].get<double>() < 1.0 / 384);
    CHECK(entry["peak_velocity"].get<double>() > 1);
  }
  // x0 = 1/3 is not a grid node: it is inserted, so its profile has 202 rows + header.
  const std::string third = slurp(run.dir / "profiles_x0_0.3333333333333333.csv");
  CHECK(line_count(third) == 203);
  CHECK(third.rfind("xi,paper_N5,paper_regular_N5,velocity_N5,", 0) == 0);
  CHECK(line_count(slurp(run.dir / "profiles_x0_0.25.csv")) == 202);
  const std::string metrics = slurp(run.dir / "metrics.csv");
  CHECK(metrics.rfind("kernel,cost,ntr,x0,peak,", 0) == 0);
  CHECK(line_count(metrics) == 1 + 3 * 4);
}

TEST_CASE("beamlqr kernel --cost energy gives the sqrt 2 and 1/2 delta weights", "[cli]") {
  const SuccessfulRun run("kernel-energy", "kernel --ntr 40 --x0 0.5 --grid 101 --cost energy");
  CHECK(run.summary["cost"] == "energy");
  const nlohmann::json& metrics = run.summary["kernels"][0]["metrics"];
  CHECK(metrics["velocity"]["delta_weight"].get<double>() == std::sqrt(2.0));
  CHECK(metrics["position"]["delta_weight"].get<double>() == 0.5);
  // K_v ~ sqrt 2 D_N and K_p ~ D_N / 2 on the diagonal: ratio -> 2 sqrt 2 up to O(1/gamma_1).
  const double ratio = run.summary["kernels"][0]["peak_velocity"].get<double>() /
                       run.summary["kernels"][0]["peak_position"].get<double>();
  CHECK(std::abs(ratio - 2 * std::sqrt(2.0)) < 0.01);
}

TEST_CASE("beamlqr kernel rejects bad input with one line, status 2 and no files", "[cli]") {
  const fs::path dir = fresh_temp_dir("kernel-bad");
  for (const std::string args :
       {"kernel --ntr 0", "kernel --ntr 5,,10", "kernel --ntr 5,x", "kernel --ntr ''",
        "kernel --x0 0", "kernel --x0 1", "kernel --x0 1.5", "kernel --x0 0.2,abc",
        "kernel --x0 -0.1", "kernel --grid 2", "kernel --grid abc", "kernel --cost bogus",
        "kernel --ntr 100000 --grid 100001", "kernel --ntr 1000001 --grid 3", "kernel --bogus"}) {
    check_rejected(args, dir);
  }
  check_missing_out_rejected("kernel --ntr 5");
}

TEST_CASE("beamlqr kernel reports an unwritable --out and leaves no files", "[cli]") {
  check_unwritable_out_rejected("kernel --ntr 5 --grid 11", "kernel-unwritable");
}

TEST_CASE("beamlqr kernel --help documents the subcommand", "[cli]") {
  check_help_lists("kernel", {"--ntr", "--x0", "--grid", "--cost", "--out"});
}
