// beamlqr roots: the first N roots k_n of cos k cosh k = 1 (seed paper eq. 8) with the
// mode coefficients sigma_n of eq. 7, for the normalised beam (unit length, EI = rho A = 1).
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "beamlqr/analytic/spectrum.hpp"
#include "beamlqr/io/atomic_output_directory.hpp"
#include "beamlqr/io/csv_table.hpp"
#include "beamlqr/io/number_format.hpp"
#include "cli_support.hpp"
#include "commands.hpp"
#include "memory_estimate.hpp"
#include "progress.hpp"
#include "time_estimate.hpp"

namespace beamlqr::cli {
namespace {

struct RootsOptions {
  int count = 10;
  double max_memory_gib = kDefaultMaxMemoryGib;
  double max_time_seconds = kDefaultMaxTimeSeconds;
  bool quiet = false;
  std::string out;
};

// Bytes at the peak: the roots and sigmas, and the table of four columns as cells and as
// text; the summary's JSON, built once that text is gone, takes less than it.
double memory_estimate(const RootsOptions& options) {
  const double count = options.count;
  return 2.0 * sizeof(double) * count + csv_table_bytes(count, 4.0);
}

void run_roots(const RootsOptions& options) {
  const double bytes = memory_estimate(options);
  require_memory(bytes, options.max_memory_gib, "roots");
  const double seconds = roots_seconds(options.count);
  require_time(seconds, options.max_time_seconds, "roots");
  Progress progress("roots", options.quiet);
  progress.step("finding " + std::to_string(options.count) + " roots (about " +
                format_duration(seconds) + ")");
  const std::vector<double> roots = analytic::clamped_clamped_roots(options.count);
  std::vector<double> sigmas;
  io::CsvTable table({"n", "k_n", "sigma_n", "omega_n"});
  for (std::size_t i = 0; i < roots.size(); ++i) {
    sigmas.push_back(analytic::clamped_clamped_sigma(roots[i]));
    table.add_row({static_cast<double>(i + 1), roots[i], sigmas[i], roots[i] * roots[i]});
  }
  if (!options.out.empty()) {
    io::AtomicOutputDirectory out(options.out);
    progress.step("writing " + options.out);
    out.write("roots.csv", table.to_string());
    write_summary(out,
                  {{"study", "roots"},
                   {"units", "normalised beam: unit length, EI = rho A = 1; omega_n = k_n^2"},
                   {"count", options.count},
                   {"roots", roots},
                   {"sigma", sigmas}},
                  {bytes, seconds});
    out.commit();
  }
  progress.clear();
  std::cout << table.to_string();
}

}  // namespace

void add_roots_command(CLI::App& app, CommandRun& chosen) {
  auto options = std::make_shared<RootsOptions>();
  CLI::App* sub = app.add_subcommand(
      "roots", "Roots k_n of cos k cosh k = 1 (paper eq. 8) and sigma_n of eq. 7");
  sub->add_option("--count", options->count, "number of roots N (1 to 10^7)")
      ->transform(decimal_integer())
      ->required()
      ->check(CLI::Range(1, 10'000'000));
  add_max_memory_option(sub, options->max_memory_gib);
  add_max_time_option(sub, options->max_time_seconds);
  add_quiet_flag(sub, options->quiet);
  sub->add_option("--out", options->out, "write roots.csv and summary.json into this folder");
  sub->callback([options, &chosen] { chosen = [options] { run_roots(*options); }; });
}

}  // namespace beamlqr::cli
