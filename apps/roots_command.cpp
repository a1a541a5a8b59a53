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

namespace beamlqr::cli {
namespace {

struct RootsOptions {
  int count = 10;
  std::string out;
};

void run_roots(const RootsOptions& options) {
  const std::vector<double> roots = analytic::clamped_clamped_roots(options.count);
  std::vector<double> sigmas;
  io::CsvTable table({"n", "k_n", "sigma_n", "omega_n"});
  for (std::size_t i = 0; i < roots.size(); ++i) {
    sigmas.push_back(analytic::clamped_clamped_sigma(roots[i]));
    table.add_row({static_cast<double>(i + 1), roots[i], sigmas[i], roots[i] * roots[i]});
  }
  if (!options.out.empty()) {
    io::AtomicOutputDirectory out(options.out);
    out.write("roots.csv", table.to_string());
    write_summary(out, {{"study", "roots"},
                        {"units", "normalised beam: unit length, EI = rho A = 1; omega_n = k_n^2"},
                        {"count", options.count},
                        {"roots", roots},
                        {"sigma", sigmas}});
    out.commit();
  }
  std::cout << table.to_string();
}

}  // namespace

void add_roots_command(CLI::App& app) {
  auto options = std::make_shared<RootsOptions>();
  CLI::App* sub = app.add_subcommand(
      "roots", "Roots k_n of cos k cosh k = 1 (paper eq. 8) and sigma_n of eq. 7");
  sub->add_option("--count", options->count, "number of roots N (1 to 10^7)")
      ->transform(decimal_integer())
      ->required()
      ->check(CLI::Range(1, 10'000'000));
  sub->add_option("--out", options->out, "write roots.csv and summary.json into this folder");
  sub->callback([options] { run_roots(*options); });
}

}  // namespace beamlqr::cli
