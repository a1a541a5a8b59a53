// `beamlqr roots`: the real binary, its outputs, exit codes and error lines.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <string>

#include "cli/run_command.hpp"

namespace fs = std::filesystem;
using namespace beamlqr::test;

TEST_CASE("beamlqr roots prints and writes the roots", "[cli]") {
  const SuccessfulRun run("roots", "roots --count 5");
  CHECK(run.result.err.empty());
  CHECK(run.result.out.find("4.730040744862704") != std::string::npos);
  const std::string csv = slurp(run.dir / "roots.csv");
  CHECK(csv.rfind("n,k_n,sigma_n,omega_n\n", 0) == 0);
  CHECK(line_count(csv) == 6);
  // The digits as written, not as parsed back.
  const std::string summary = slurp(run.dir / "summary.json");
  CHECK(summary.find("\"roots\"") != std::string::npos);
  CHECK(summary.find("17.27875965739948") != std::string::npos);
}

TEST_CASE("beamlqr roots rejects bad input with one line and status 2", "[cli]") {
  const fs::path dir = fresh_temp_dir("roots-bad");
  for (const std::string args : {"roots --count 0", "roots --count abc", "roots --count -4",
                                 "roots --count 3 --bogus", "roots", "nonsense"}) {
    check_rejected(args, dir);
  }
}

TEST_CASE("beamlqr roots reports an unwritable --out and leaves no files", "[cli]") {
  check_unwritable_out_rejected("roots --count 3", "roots-unwritable");
}

TEST_CASE("beamlqr roots --help documents the subcommand", "[cli]") {
  check_help_lists("roots", {"--count", "--out"});
}
