// beamlqr convergence: the FEM controller against the PDE kernels. The FEM LQR of the
// normalised beam with a control field and a consistent cost, read as a feedback kernel, against
// the untruncated analytic kernels as the mesh is refined (studies::run_kernel_convergence_study),
// and the width of the optimal position feedback over decades of the control weight c against
// the infinite beam's prediction (studies::run_kernel_width_study). This file parses, runs and
// writes.
#include <cmath>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "beamlqr/core/error.hpp"
#include "beamlqr/io/atomic_output_directory.hpp"
#include "beamlqr/io/csv_table.hpp"
#include "beamlqr/io/number_format.hpp"
#include "beamlqr/studies/kernel_convergence_study.hpp"
#include "beamlqr/studies/kernel_width_study.hpp"
#include "cli_support.hpp"
#include "commands.hpp"
#include "progress.hpp"
#include "time_estimate.hpp"

namespace beamlqr::cli {
namespace {

constexpr double kBytesPerGiB = 1024.0 * 1024.0 * 1024.0;

struct ConvergenceOptions {
  std::string elements = "10,20,40,80,160,320";
  std::string positions = "1/2,1/3";
  std::string costs = "l2,energy";
  int truncation = 400;
  std::string control_weights =
      "1e-24,1e-22,1e-20,1e-18,1e-16,1e-14,1e-12,1e-10,1e-8,1e-6,1e-4,1e-2,1";
  int width_elements = 320;
  int width_grid = 10001;
  double max_memory_gib = kDefaultMaxMemoryGib;
  double max_time_seconds = kDefaultMaxTimeSeconds;
  bool quiet = false;
  std::string out;
};

struct ConvergenceSpecs {
  studies::KernelConvergenceSpec convergence;
  studies::KernelWidthSpec width;
};

ConvergenceSpecs make_specs(const ConvergenceOptions& options) {
  const double limit = options.max_memory_gib * kBytesPerGiB;
  ConvergenceSpecs specs;
  studies::KernelConvergenceSpec& c = specs.convergence;
  c.elements = parse_positive_int_list(options.elements, "convergence --elements");
  c.positions = parse_number_list(options.positions, "convergence --x0");
  c.costs.clear();
  std::string rest = options.costs + ",";
  for (std::size_t comma; (comma = rest.find(',')) != std::string::npos; rest.erase(0, comma + 1))
    c.costs.push_back(fem::parse_field_cost(rest.substr(0, comma)));
  c.truncation = options.truncation;
  c.memory_limit_bytes = limit;
  c.validate();

  studies::KernelWidthSpec& w = specs.width;
  w.control_weights = parse_number_list(options.control_weights, "convergence --control-weights");
  w.fem_elements = options.width_elements;
  w.grid_points = options.width_grid;
  w.memory_limit_bytes = limit;
  w.validate();
  return specs;
}

// Seconds on one core: the structural LQR of every cost x mesh and of every control weight of the
// width sweep, and the analytic kernels (the limit at the error points of the finest mesh, for
// N_tr and N_tr / 2, both kernels, every cost and x0; the width sweep's profiles).
double time_estimate(const ConvergenceSpecs& specs) {
  const studies::KernelConvergenceSpec& c = specs.convergence;
  const studies::KernelWidthSpec& w = specs.width;
  const double costs = static_cast<double>(c.costs.size());
  double seconds = 0.0;
  for (const int elements : c.elements) seconds += costs * structural_lqr_seconds(elements);
  const double error_points = c.elements.back() * (c.quadrature_points + 1.0);
  const double limit_terms = 4.0 * costs * static_cast<double>(c.positions.size()) * c.truncation;
  seconds += modal_evaluation_seconds(limit_terms, error_points);
  for (const double weight : w.control_weights) {
    seconds +=
        structural_lqr_seconds(w.fem_elements) +
        modal_evaluation_seconds(studies::KernelWidthSpec::truncation(weight), w.grid_points);
  }
  return seconds;
}

nlohmann::json finite_or_null(double value) {
  return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(nullptr);
}

std::string series_name(const studies::KernelConvergenceSeries& s) {
  return std::string(fem::to_string(s.cost)) + "/" + analytic::to_string(s.kernel);
}

void write_convergence(io::AtomicOutputDirectory& out,
                       const studies::KernelConvergenceResult& result, nlohmann::json& summary) {
  io::CsvTable errors({"cost", "kernel", "x0", "elements", "h", "max_error", "l2_error",
                       "max_error_offset_h", "rounding_level", "fitted_delta_weight",
                       "delta_weight_error", "in_fit"});
  std::vector<std::string> profile_header = {"cost", "kernel", "x0", "xi", "analytic"};
  for (const int e : result.spec.elements) profile_header.push_back("fem_" + std::to_string(e));
  io::CsvTable profiles(profile_header);
  nlohmann::json series_json = nlohmann::json::array();
  for (const studies::KernelConvergenceSeries& s : result.series) {
    nlohmann::json samples = nlohmann::json::array();
    for (const studies::KernelErrorSample& e : s.samples) {
      errors.add_row({std::string(fem::to_string(s.cost)),
                      std::string(analytic::to_string(s.kernel)), s.x0,
                      static_cast<double>(e.elements), e.element_length, e.max_error, e.l2_error,
                      e.max_error_offset, e.rounding_level, e.fitted_delta_weight,
                      e.delta_weight_error, e.in_fit ? 1.0 : 0.0});
      samples.push_back({{"elements", e.elements},
                         {"max_error", e.max_error},
                         {"l2_error", e.l2_error},
                         {"max_error_offset_h", e.max_error_offset},
                         {"rounding_level", e.rounding_level},
                         {"fitted_delta_weight", e.fitted_delta_weight},
                         {"delta_weight_error", e.delta_weight_error},
                         {"in_fit", e.in_fit}});
    }
    // Profiles: the grid of this series' x0 (each x0 is inserted in its own grid).
    const Eigen::Index rows = s.reference_profile.size();
    for (Eigen::Index i = 0; i < rows; ++i) {
      std::vector<io::CsvCell> row = {std::string(fem::to_string(s.cost)),
                                      std::string(analytic::to_string(s.kernel)), s.x0,
                                      s.profile_points(i), s.reference_profile(i)};
      for (Eigen::Index m = 0; m < s.fem_profiles.cols(); ++m)
        row.emplace_back(s.fem_profiles(i, m));
      profiles.add_row(std::move(row));
    }
    series_json.push_back({{"name", series_name(s)},
                           {"cost", fem::to_string(s.cost)},
                           {"kernel", analytic::to_string(s.kernel)},
                           {"x0", s.x0},
                           {"delta_weight", s.delta_weight},
                           {"reference_scale", s.reference_scale},
                           {"limit_change", s.limit_change},
                           {"max_error_order", finite_or_null(s.max_error_order)},
                           {"l2_error_order", finite_or_null(s.l2_error_order)},
                           {"delta_weight_order", finite_or_null(s.delta_weight_order)},
                           {"samples", samples}});
  }
  nlohmann::json timings = nlohmann::json::array();
  for (const studies::MeshTiming& t : result.timings)
    timings.push_back({{"elements", t.elements},
                       {"lqr_seconds", t.lqr_seconds},
                       {"kernel_seconds", t.kernel_seconds}});
  out.write("kernel_errors.csv", errors.to_string());
  out.write("kernel_profiles.csv", profiles.to_string());
  summary["convergence"] = {{"truncation", result.spec.truncation},
                            {"elements", result.spec.elements},
                            {"series", series_json},
                            {"timings", timings},
                            {"analytic_seconds", result.analytic_seconds},
                            {"max_relative_residual", result.max_relative_residual}};
}

nlohmann::json shape_json(const studies::KernelShape& shape) {
  return {{"peak", shape.peak},
          {"fwhm", shape.fwhm},
          {"tail_extrema", shape.tail.extrema},
          {"decay_rate", finite_or_null(shape.tail.decay_rate)},
          {"wavenumber", finite_or_null(shape.tail.wavenumber)},
          {"tail_fit_residual", finite_or_null(shape.tail.fit_residual)}};
}

void write_width(io::AtomicOutputDirectory& out, const studies::KernelWidthResult& result,
                 nlohmann::json& summary) {
  io::CsvTable table({"control_weight", "lambda", "truncation", "predicted_peak", "predicted_fwhm",
                      "predicted_decay_rate", "predicted_wavenumber", "analytic_peak",
                      "analytic_fwhm", "analytic_decay_rate", "analytic_wavenumber", "fem_peak",
                      "fem_fwhm", "fem_decay_rate", "fem_wavenumber"});
  std::vector<std::string> header = {"xi"};
  for (const studies::KernelWidthSample& s : result.samples) {
    header.push_back("analytic_" + io::format_double(s.control_weight));
    header.push_back("fem_" + io::format_double(s.control_weight));
  }
  io::CsvTable profiles(header);
  nlohmann::json samples = nlohmann::json::array();
  for (const studies::KernelWidthSample& s : result.samples) {
    table.add_row({s.control_weight, s.predicted.lambda, static_cast<double>(s.truncation),
                   s.predicted.peak, s.predicted.fwhm, s.predicted.decay_rate,
                   s.predicted.wavenumber, s.analytic.peak, s.analytic.fwhm,
                   s.analytic.tail.decay_rate, s.analytic.tail.wavenumber, s.fem.peak, s.fem.fwhm,
                   s.fem.tail.decay_rate, s.fem.tail.wavenumber});
    samples.push_back({{"control_weight", s.control_weight},
                       {"lambda", s.predicted.lambda},
                       {"truncation", s.truncation},
                       {"predicted",
                        {{"peak", s.predicted.peak},
                         {"fwhm", s.predicted.fwhm},
                         {"decay_rate", s.predicted.decay_rate},
                         {"wavenumber", s.predicted.wavenumber}}},
                       {"analytic", shape_json(s.analytic)},
                       {"fem", shape_json(s.fem)}});
  }
  for (Eigen::Index i = 0; i < result.points.size(); ++i) {
    std::vector<io::CsvCell> row = {result.points(i)};
    for (Eigen::Index j = 0; j < result.analytic_profiles.cols(); ++j) {
      row.emplace_back(result.analytic_profiles(i, j));
      row.emplace_back(result.fem_profiles(i, j));
    }
    profiles.add_row(std::move(row));
  }
  out.write("kernel_width.csv", table.to_string());
  out.write("kernel_width_profiles.csv", profiles.to_string());
  summary["width"] = {{"x0", result.spec.x0},
                      {"fem_elements", result.spec.fem_elements},
                      {"samples", samples},
                      {"analytic_seconds", result.analytic_seconds},
                      {"fem_seconds", result.fem_seconds}};
}

void run_convergence(const ConvergenceOptions& options) {
  const ConvergenceSpecs specs = make_specs(options);
  const double seconds = time_estimate(specs);
  require_time(seconds, options.max_time_seconds, "convergence");
  io::AtomicOutputDirectory out(options.out);
  Progress progress("convergence", options.quiet);
  progress.step("FEM kernels on " + std::to_string(specs.convergence.elements.size()) +
                " meshes against the PDE kernels (1/2; about " + format_duration(seconds) +
                " in all)");
  const studies::KernelConvergenceResult convergence =
      studies::run_kernel_convergence_study(specs.convergence);
  progress.step("feedback width over " + std::to_string(specs.width.control_weights.size()) +
                " control weights (2/2)");
  const studies::KernelWidthResult width = studies::run_kernel_width_study(specs.width);
  progress.step("writing " + options.out);
  nlohmann::json summary = {{"study", "convergence"},
                            {"units", "normalised beam: unit length, EI = rho A = 1"}};
  write_convergence(out, convergence, summary);
  write_width(out, width, summary);
  write_summary(
      out, summary,
      {std::max(specs.convergence.estimated_bytes(), specs.width.estimated_bytes()), seconds});
  out.commit();
  progress.clear();
  std::cout << "convergence: " << convergence.series.size() << " kernel series and "
            << width.samples.size() << " control weights written to " << options.out << "\n";
}

}  // namespace

void add_convergence_command(CLI::App& app, CommandRun& chosen) {
  auto options = std::make_shared<ConvergenceOptions>();
  CLI::App* sub = app.add_subcommand(
      "convergence",
      "FEM feedback kernels against the untruncated PDE kernels as the mesh is refined, and "
      "the width of the optimal feedback against the infinite beam's prediction over the "
      "control weight c");
  sub->add_option("--elements", options->elements, "meshes N_e, strictly increasing")
      ->capture_default_str();
  sub->add_option("--x0", options->positions, "diagonal points in (0, 1); fractions allowed")
      ->capture_default_str();
  sub->add_option("--costs", options->costs, "consistent costs: l2, energy")->capture_default_str();
  sub->add_option("--ntr", options->truncation, "modes N_tr of the analytic limit")
      ->capture_default_str()
      ->transform(decimal_integer());
  sub->add_option("--control-weights", options->control_weights,
                  "control weights c of the width sweep (cost w^2 + w_t^2 + c u^2)")
      ->capture_default_str();
  sub->add_option("--width-elements", options->width_elements, "FEM mesh of the width sweep")
      ->capture_default_str()
      ->transform(decimal_integer());
  sub->add_option("--width-grid", options->width_grid, "grid points of the width sweep")
      ->capture_default_str()
      ->transform(decimal_integer());
  add_max_memory_option(sub, options->max_memory_gib);
  add_max_time_option(sub, options->max_time_seconds);
  add_quiet_flag(sub, options->quiet);
  sub->add_option("--out", options->out, "write the CSVs and summary.json into this folder")
      ->required();
  sub->callback([options, &chosen] { chosen = [options] { run_convergence(*options); }; });
}

}  // namespace beamlqr::cli
