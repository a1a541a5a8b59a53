// `beamlqr fem`: the real binary, its outputs, exit codes and error lines. The numbers are
// checked against the FEM validation's acceptance levels (the report's Section 2), not
// against stored output.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "cli/run_command.hpp"

namespace fs = std::filesystem;
using namespace beamlqr::test;

TEST_CASE("beamlqr fem writes the cross-validation of the default beam", "[cli]") {
  const SuccessfulRun run("fem", "fem --convergence 10,20,40");
  CHECK(run.result.err.empty());
  REQUIRE(run.summary["omega_fem"].size() == 98);  // 2 x 49 free DOFs
  REQUIRE(run.summary["omega_analytic"].size() == 98);
  REQUIRE(run.summary["relative_error"].size() == 98);
  // The report's Section 2: 20.423923 vs 20.423922 rad/s, relative error ~5.6e-8.
  CHECK(run.summary["omega_fem"][0].get<double>() == Approx(20.423923).margin(5e-7));
  CHECK(run.summary["omega_analytic"][0].get<double>() == Approx(20.423922).margin(5e-7));
  CHECK(run.summary["relative_error"][0].get<double>() == Approx(5.6e-8).epsilon(0.02));
  REQUIRE(run.summary["convergence_order"].size() == 5);
  for (const auto& order : run.summary["convergence_order"]) CHECK(order.get<double>() >= 3.8);
  REQUIRE(run.summary["mac"].size() == 10);
  for (const auto& mac : run.summary["mac"]) CHECK(mac.get<double>() >= 1 - 1e-9);
  CHECK(run.summary["boundary_condition"] == "clamped-clamped");
  CHECK(slurp(run.dir / "frequencies.csv")
            .rfind("mode,omega_fem,omega_analytic,relative_error,rounding_bound\n", 0) == 0);
  CHECK(line_count(slurp(run.dir / "frequencies.csv")) == 99);
  CHECK(line_count(slurp(run.dir / "convergence.csv")) == 1 + 3 * 5);
  CHECK(line_count(slurp(run.dir / "convergence_order.csv")) == 1 + 5);
  CHECK(line_count(slurp(run.dir / "mac.csv")) == 11);
  const std::string shapes = slurp(run.dir / "mode_shapes.csv");
  CHECK(shapes.rfind("x_m,fem_1,analytic_1,fem_2,analytic_2,", 0) == 0);
  CHECK(line_count(shapes) == 1 + 8 * 50 + 1);
}

TEST_CASE("beamlqr fem runs the other boundary conditions and a mode count", "[cli]") {
  const SuccessfulRun cantilever(
      "fem-bc", "fem --bc clamped-free --elements 20 --modes 6 --convergence 10,20,40");
  CHECK(cantilever.summary["omega_fem"].size() == 6);
  CHECK(cantilever.summary["boundary_condition"] == "clamped-free");
  CHECK(cantilever.summary["mac"].empty());  // no analytic cantilever shapes
  CHECK_FALSE(fs::exists(cantilever.dir / "mac.csv"));
  CHECK(slurp(cantilever.dir / "mode_shapes.csv").rfind("x_m,fem_1,fem_2,fem_3,fem_4\n", 0) == 0);
  for (const auto& error : cantilever.summary["relative_error"]) CHECK(error.get<double>() > 0.0);
  const auto pinned = run_beamlqr("fem --bc pinned-pinned --elements 8 --convergence 4,8 --out '" +
                                  cantilever.dir.string() + "'");
  CHECK(pinned.status == 0);
}

TEST_CASE("beamlqr fem rejects bad input with one line, status 2 and no files", "[cli]") {
  const fs::path dir = fresh_temp_dir("fem-bad");
  for (const std::string args :
       {"fem --elements 0", "fem --elements -3", "fem --elements abc", "fem --elements 2001",
        "fem --bc free-free", "fem --modes 0", "fem --modes 99", "fem --modes some",
        "fem --modes 1,2", "fem --convergence 0,5", "fem --convergence 5,3000",
        "fem --convergence ''", "fem --convergence-modes 0", "fem --convergence 1", "fem --bogus",
        "fem --elements 1", "fem --convergence 2"}) {
    check_rejected(args, dir);
  }
  check_missing_out_rejected("fem");
  const auto empty_out = run_beamlqr("fem --out ''");
  CHECK(empty_out.status == 2);
  CHECK(line_count(empty_out.err) == 1);
}

TEST_CASE("beamlqr fem reports an unwritable --out and leaves no files", "[cli]") {
  check_unwritable_out_rejected("fem --elements 4 --convergence 4", "fem-unwritable");
}

TEST_CASE("beamlqr fem --help documents the subcommand", "[cli]") {
  check_help_lists("fem", {"--elements", "--bc", "--modes", "--out"});
}
