// beamlqr kernel: the LQR feedback kernels of the normalised clamped-clamped beam for
// increasing truncation N_tr (seed paper Section 2, eqs. 26-30, Figure 2), the paper's and
// the exact ones, with their localization quantified (studies/kernel_study.hpp). This file
// parses the options into a KernelStudySpec, runs it and writes the result.
#include <algorithm>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "beamlqr/core/error.hpp"
#include "beamlqr/core/name_table.hpp"
#include "beamlqr/io/atomic_output_directory.hpp"
#include "beamlqr/io/csv_table.hpp"
#include "beamlqr/io/number_format.hpp"
#include "beamlqr/studies/kernel_study.hpp"
#include "cli_support.hpp"
#include "commands.hpp"
#include "memory_estimate.hpp"
#include "progress.hpp"
#include "study_run.hpp"
#include "time_estimate.hpp"

namespace beamlqr::cli {
namespace {

using analytic::FeedbackKernel;

struct KernelOptions {
  std::string ntr = "5,10,20,40,80,160";
  std::string x0 = "0.1,0.25,0.5";
  int grid = 1001;
  std::string cost = "state";
  double max_memory_gib = kDefaultMaxMemoryGib;
  double max_time_seconds = kDefaultMaxTimeSeconds;
  bool quiet = false;
  std::string out;
};

// Bytes at the peak: one mode table (and a column block of it), every profile of the
// result, and the largest profile CSV.
double memory_estimate(const studies::KernelStudySpec& spec) {
  const double points = spec.grid_points + 1.0;  // x0 may be inserted into the grid
  const double orders = static_cast<double>(spec.truncation_orders.size());
  const double max_ntr =
      *std::max_element(spec.truncation_orders.begin(), spec.truncation_orders.end());
  const double kernels = static_cast<double>(studies::kKernelStudyKernels.size());
  const double profiles =
      static_cast<double>(spec.diagonal_points.size()) * orders * 2.0 * kernels * points;
  return 2.0 * sizeof(double) * points * max_ntr + sizeof(double) * profiles +
         csv_table_bytes(points, 2.0 * kernels * orders + 2.0);
}

// Seconds on one core: per x0, the mode table of max N_tr modes at every grid point, then each
// kernel and its regular part summed over N_tr modes for every N_tr.
double time_estimate(const studies::KernelStudySpec& spec) {
  const double points = spec.grid_points + 1.0;
  double modes = *std::max_element(spec.truncation_orders.begin(), spec.truncation_orders.end());
  for (const int ntr : spec.truncation_orders)
    modes += 2.0 * static_cast<double>(studies::kKernelStudyKernels.size()) * ntr;
  return static_cast<double>(spec.diagonal_points.size()) * modal_evaluation_seconds(modes, points);
}

studies::KernelStudySpec make_spec(const KernelOptions& options) {
  studies::KernelStudySpec spec;
  spec.truncation_orders = parse_positive_int_list(options.ntr, "kernel --ntr");
  spec.diagonal_points = parse_number_list(options.x0, "kernel --x0");
  spec.grid_points = options.grid;
  spec.cost = parse_named_option("kernel --cost", options.cost, &analytic::parse_cost_weighting);
  return spec;
}

nlohmann::json measurement_json(const studies::KernelMeasurement& m) {
  return {{"peak", m.metrics.peak},
          {"peak_offset", m.metrics.peak_offset},
          {"fwhm", m.metrics.fwhm},
          {"main_lobe_width", m.metrics.main_lobe_width},
          {"mass_fraction_005", m.metrics.mass_fraction},
          {"side_lobe_ratio", m.metrics.side_lobe_ratio},
          {"far_ratio_005", m.metrics.far_ratio},
          {"delta_weight", m.delta_weight},
          {"regular_max", m.regular_max},
          {"regular_max_beyond_005", m.regular_max_beyond_mass_radius},
          {"regular_max_beyond_025", m.regular_max_beyond_far_distance},
          {"green_coefficient", m.green_coefficient},
          {"regular_green_distance", m.regular_green_distance}};
}

// profiles_x0_<x0>.csv: xi, then per N_tr and kernel the profile and its regular part, then G.
io::CsvTable profile_table(const studies::KernelProfiles& profiles) {
  std::vector<std::string> header{"xi"};
  std::vector<const Eigen::VectorXd*> columns{&profiles.points};
  for (const studies::KernelTruncation& truncation : profiles.truncations) {
    const std::string suffix = "_N" + std::to_string(truncation.truncation_order);
    for (const studies::KernelMeasurement& m : truncation.kernels) {
      const std::string name = analytic::to_string(m.kernel);
      header.push_back(name + suffix);
      columns.push_back(&m.profile);
      header.push_back(name + "_regular" + suffix);
      columns.push_back(&m.regular_profile);
    }
  }
  header.push_back("green");
  columns.push_back(&profiles.green);
  io::CsvTable table(header);
  for (Eigen::Index i = 0; i < profiles.points.size(); ++i) {
    std::vector<io::CsvCell> cells;
    for (const Eigen::VectorXd* column : columns) cells.emplace_back((*column)(i));
    table.add_row(std::move(cells));
  }
  return table;
}

// Stages the profiles and metrics, returns the summary; the stdout table into `stdout_text`.
nlohmann::json write_result(io::AtomicOutputDirectory& out,
                            const studies::KernelStudyResult& result, std::string& stdout_text) {
  const studies::KernelStudySpec& spec = result.spec;
  const char* cost_name = analytic::to_string(spec.cost);

  io::CsvTable metrics_table({"kernel",
                              "cost",
                              "ntr",
                              "x0",
                              "peak",
                              "peak_offset",
                              "fwhm",
                              "main_lobe_width",
                              "mass_fraction_005",
                              "side_lobe_ratio",
                              "far_ratio_005",
                              "delta_weight",
                              "regular_max",
                              "regular_max_beyond_005",
                              "regular_max_beyond_025",
                              "green_coefficient",
                              "regular_green_distance",
                              "green_scale",
                              "shortest_half_wavelength",
                              "grid_spacing"});
  io::CsvTable stdout_table(
      {"ntr", "x0", "peak_paper", "peak_velocity", "peak_position", "fwhm", "mass_fraction_005"});
  nlohmann::json kernels = nlohmann::json::array();
  std::vector<std::string> profile_files;
  for (const studies::KernelProfiles& profiles : result.profiles) {
    const double x0 = profiles.x0;
    for (const studies::KernelTruncation& truncation : profiles.truncations) {
      const double ntr = truncation.truncation_order;
      nlohmann::json by_kernel = nlohmann::json::object();
      for (const studies::KernelMeasurement& m : truncation.kernels) {
        const analysis::KernelProfileMetrics& metrics = m.metrics;
        metrics_table.add_row({std::string(analytic::to_string(m.kernel)),
                               std::string(cost_name),
                               ntr,
                               x0,
                               metrics.peak,
                               metrics.peak_offset,
                               metrics.fwhm,
                               metrics.main_lobe_width,
                               metrics.mass_fraction,
                               metrics.side_lobe_ratio,
                               metrics.far_ratio,
                               m.delta_weight,
                               m.regular_max,
                               m.regular_max_beyond_mass_radius,
                               m.regular_max_beyond_far_distance,
                               m.green_coefficient,
                               m.regular_green_distance,
                               m.green_scale,
                               truncation.shortest_half_wavelength,
                               result.grid_spacing});
        by_kernel[analytic::to_string(m.kernel)] = measurement_json(m);
      }
      const analysis::KernelProfileMetrics& velocity =
          truncation.of(FeedbackKernel::Velocity).metrics;
      const double peak_paper = truncation.of(FeedbackKernel::Paper).metrics.peak;
      const double peak_position = truncation.of(FeedbackKernel::Position).metrics.peak;
      kernels.push_back({{"ntr", truncation.truncation_order},
                         {"x0", x0},
                         {"peak_paper", peak_paper},
                         {"peak_velocity", velocity.peak},
                         {"peak_position", peak_position},
                         {"fwhm", velocity.fwhm},
                         {"mass_fraction_005", velocity.mass_fraction},
                         {"side_lobe_ratio", velocity.side_lobe_ratio},
                         {"far_ratio_005", velocity.far_ratio},
                         {"position_green_distance",
                          truncation.of(FeedbackKernel::Position).regular_green_distance},
                         {"metrics", by_kernel}});
      stdout_table.add_row({ntr, x0, peak_paper, velocity.peak, peak_position, velocity.fwhm,
                            velocity.mass_fraction});
    }
    const std::string file = "profiles_x0_" + io::format_double(x0) + ".csv";
    out.write(file, profile_table(profiles).to_string());
    profile_files.push_back(file);
  }
  out.write("metrics.csv", metrics_table.to_string());
  stdout_text = stdout_table.to_string();
  return nlohmann::json(
      {{"study", "kernel"},
       {"units", "normalised beam: unit length, EI = rho A = 1; kernels per unit length squared"},
       {"cost", cost_name},
       {"grid", spec.grid_points},
       {"ntr", spec.truncation_orders},
       {"x0", spec.diagonal_points},
       {"mass_radius", studies::kKernelMassRadius},
       {"beta_inf", 1.0},
       {"definitions",
        {{"fwhm", "of the exact velocity kernel K_v; every kernel's in metrics"},
         {"mass_fraction_005", "of K_v: int_{|xi-x0|<=0.05} |K| / int_0^1 |K|"},
         {"regular_green_distance",
          "max_xi |K_reg(x0, xi) - green_coefficient G(x0, xi)|; for position with state "
          "cost this is |K_p - G/2|"}}},
       {"profile_files", profile_files},
       {"kernels", kernels}});
}

void run_kernel(const KernelOptions& options) {
  const studies::KernelStudySpec requested = make_spec(options);
  requested.validate();
  const ResourceEstimate need{memory_estimate(requested), time_estimate(requested)};
  std::string stdout_text;
  (void)run_study(
      "kernel", limits_of(options), need,
      [&](Progress& progress) {
        progress.step("computing the kernels of " +
                      std::to_string(requested.truncation_orders.size()) +
                      " truncation orders at " + std::to_string(requested.diagonal_points.size()) +
                      " points (about " + format_duration(need.seconds) + ")");
        return studies::run_kernel_study(requested);
      },
      [&](io::AtomicOutputDirectory& out, const studies::KernelStudyResult& result) {
        return write_result(out, result, stdout_text);
      });
  std::cout << stdout_text;
}

}  // namespace

void add_kernel_command(CLI::App& app, CommandRun& chosen) {
  auto options = std::make_shared<KernelOptions>();
  CLI::App* sub = app.add_subcommand(
      "kernel",
      "LQR feedback kernels K(x0, xi) of the normalised beam for increasing N_tr (paper eq. 30, "
      "Figure 2) and the exact velocity and position kernels, with localization metrics");
  sub->add_option("--ntr", options->ntr, "comma-separated truncation orders N_tr >= 1")
      ->capture_default_str();
  sub->add_option("--x0", options->x0, "comma-separated points x0 in (0, 1) (p/q allowed)")
      ->capture_default_str();
  sub->add_option("--grid", options->grid, "number of uniform grid points on [0, 1], >= 3")
      ->transform(decimal_integer())
      ->capture_default_str();
  sub->add_option("--cost", options->cost,
                  "state: int |w|^2 + |w_t|^2 + |u|^2 (paper); energy: int |w_xx|^2 + |w_t|^2 + "
                  "|u|^2")
      ->capture_default_str();
  add_max_memory_option(sub, options->max_memory_gib);
  add_max_time_option(sub, options->max_time_seconds);
  add_quiet_flag(sub, options->quiet);
  sub->add_option("--out", options->out,
                  "write profiles_x0_*.csv, metrics.csv and summary.json into this folder")
      ->required();
  sub->callback([options, &chosen] { chosen = [options] { run_kernel(*options); }; });
}

}  // namespace beamlqr::cli
