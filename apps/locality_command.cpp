// beamlqr locality: is the optimal feedback local, for every defensible cost? The sweep of
// studies::run_locality_study (locality_study.hpp) over costs, actuator layouts and meshes:
// banded LQR (both gain blocks, only F_1, only F_2), the locality of the gain rows in metres,
// and the fully decentralized law u = -c w_t. This file parses, runs and writes.
#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "beamlqr/core/error.hpp"
#include "beamlqr/io/atomic_output_directory.hpp"
#include "beamlqr/io/csv_table.hpp"
#include "beamlqr/studies/locality_study.hpp"
#include "beamlqr/studies/study_estimate.hpp"
#include "cli_support.hpp"
#include "commands.hpp"
#include "memory_estimate.hpp"
#include "progress.hpp"
#include "study_run.hpp"
#include "time_estimate.hpp"

namespace beamlqr::cli {
namespace {

// A band wider than the mesh is the full gain; the bound keeps the count an int (BeamParameters'
// element limit).
constexpr int kMaxHalfWidth = 1 << 24;

struct LocalityOptions {
  std::string elements = "50,100,200";
  std::string half_widths = "0,1,2,4,8,16,32";
  std::string cases;  // all unless given
  bool cases_given = false;
  std::string damping;  // Table 1's modal ratio unless given
  double max_memory_gib = kDefaultMaxMemoryGib;
  double max_time_seconds = kDefaultMaxTimeSeconds;
  bool quiet = false;
  std::string out;
};

studies::LocalityStudySpec make_spec(const LocalityOptions& options) {
  studies::LocalityStudySpec spec;
  spec.elements = parse_positive_int_list(options.elements, "locality --elements");
  for (const int elements : spec.elements)
    require(elements >= 2,
            "locality --elements: " + std::to_string(elements) + " is below 2 elements");
  spec.half_widths =
      parse_int_list(options.half_widths, "locality --half-widths", 0, kMaxHalfWidth);
  require(!options.cases_given || !options.cases.empty(),
          "locality --cases: empty list (leave the option out for every case)");
  if (options.cases_given) {
    const std::vector<studies::LocalityCase> all = studies::default_locality_cases();
    std::vector<studies::LocalityCase> chosen;
    std::string names;
    for (const studies::LocalityCase& c : all) names += (names.empty() ? "" : ", ") + c.name;
    std::string rest = options.cases + ",";
    for (std::size_t comma; (comma = rest.find(',')) != std::string::npos;
         rest.erase(0, comma + 1)) {
      const std::string name = rest.substr(0, comma);
      const auto found = std::find_if(
          all.begin(), all.end(), [&](const studies::LocalityCase& c) { return c.name == name; });
      require(found != all.end(),
              "locality --cases: unknown case '" + name + "' (expected some of " + names + ")");
      chosen.push_back(*found);
    }
    spec.cases = std::move(chosen);
  }
  for (studies::LocalityCase& locality_case : spec.cases)
    apply_damping_option(options.damping, locality_case.setup);
  return spec;
}

// What the run needs: the study's estimate (studies/study_estimate.hpp) and the bands table.
ResourceEstimate resource_estimate(const studies::LocalityStudySpec& spec) {
  constexpr double kBandColumns = 12.0;
  const double runs = static_cast<double>(spec.cases.size() * spec.elements.size());
  const studies::StudyEstimate study = studies::estimate(spec);
  return {study.bytes +
              csv_table_bytes(runs * static_cast<double>(spec.half_widths.size()), kBandColumns),
          study.seconds};
}

// The study's rows, one case x mesh run at a time (in the study's order) so that the progress
// line can name each and the estimated time left.
std::vector<studies::LocalityRow> run_with_progress(const studies::LocalityStudySpec& spec,
                                                    double estimate_seconds, Progress& progress) {
  const std::size_t runs = spec.cases.size() * spec.elements.size();
  std::vector<studies::LocalityRow> rows;
  studies::LocalityStudySpec one = spec;
  double left = estimate_seconds;
  for (const studies::LocalityCase& locality_case : spec.cases) {
    for (const int elements : spec.elements) {
      progress.step(locality_case.name + ", " + std::to_string(elements) + " elements (" +
                    std::to_string(rows.size() + 1) + "/" + std::to_string(runs) + ", about " +
                    format_duration(left) + " left)");
      one.cases = {locality_case};
      one.elements = {elements};
      left = std::max(0.0, left - studies::estimate(one).seconds);
      rows.push_back(std::move(studies::run_locality_study(one).front()));
    }
  }
  return rows;
}

nlohmann::json finite_or_null(double value) {
  return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(nullptr);
}

// A controller's slowest decay rate, 1 % settling time (null if not reached in the response's
// horizon) and peak effort.
nlohmann::json speed_json(const studies::ControllerSpeed& speed) {
  return {{"slowest_decay_rate", speed.slowest_decay_rate},
          {"settling_time_s", speed.settling_time_s ? nlohmann::json(*speed.settling_time_s)
                                                    : nlohmann::json(nullptr)},
          {"peak_control_effort", speed.peak_control_effort}};
}

// Stages the two tables and returns the summary.
nlohmann::json write_rows(io::AtomicOutputDirectory& out, const studies::LocalityStudySpec& spec,
                          const std::vector<studies::LocalityRow>& rows) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const auto finite = [nan](double value) { return std::isfinite(value) ? value : nan; };
  io::CsvTable bands({"case", "elements", "half_width_nodes", "half_width_m", "stabilizing",
                      "J_ratio_to_lqr", "closed_loop_max_real", "displacement_banded_J_ratio",
                      "displacement_banded_max_real", "velocity_banded_J_ratio",
                      "velocity_banded_max_real", "kept_abs_fraction"});
  io::CsvTable gains({"case", "elements", "node_spacing_m", "care_relative_residual", "J_lqr",
                      "f_1z_decay_rate_per_m", "f_1z_bandwidth_99_m", "f_2z_decay_rate_per_m",
                      "f_2z_bandwidth_99_m", "f_1_asymmetry", "decentralized_damping",
                      "decentralized_J_ratio", "decentralized_max_real", "lqr_decay_rate",
                      "lqr_settling_time_s", "lqr_peak_control_effort", "decentralized_decay_rate",
                      "decentralized_settling_time_s", "decentralized_peak_control_effort"});
  nlohmann::json summary_rows = nlohmann::json::array();
  for (const studies::LocalityRow& row : rows) {
    nlohmann::json band_rows = nlohmann::json::array();
    for (const studies::BandedGainResult& band : row.bands) {
      bands.add_row({row.case_name, static_cast<double>(row.elements),
                     static_cast<double>(band.half_width), band.half_width * row.node_spacing_m,
                     band.performance.stabilizing ? 1.0 : 0.0, finite(band.cost_ratio),
                     band.performance.closed_loop_max_real,
                     finite(band.displacement_banded_cost_ratio), band.displacement_banded_max_real,
                     finite(band.velocity_banded_cost_ratio), band.velocity_banded_max_real,
                     band.kept_fraction});
      band_rows.push_back(
          {{"half_width", band.half_width},
           {"stabilizing", band.performance.stabilizing},
           {"J_ratio_to_lqr", finite_or_null(band.cost_ratio)},
           {"closed_loop_max_real", band.performance.closed_loop_max_real},
           {"displacement_banded_J_ratio", finite_or_null(band.displacement_banded_cost_ratio)},
           {"velocity_banded_J_ratio", finite_or_null(band.velocity_banded_cost_ratio)}});
    }
    gains.add_row({row.case_name, static_cast<double>(row.elements), row.node_spacing_m,
                   row.care_relative_residual, row.J_lqr, row.displacement.decay_rate_per_m,
                   row.displacement.bandwidth_99_m, row.velocity.decay_rate_per_m,
                   row.velocity.bandwidth_99_m, row.displacement_asymmetry,
                   row.decentralized.best_damping, finite(row.decentralized.cost_ratio),
                   row.decentralized.closed_loop_max_real, row.lqr_speed.slowest_decay_rate,
                   row.lqr_speed.settling_time_s.value_or(nan), row.lqr_speed.peak_control_effort,
                   row.decentralized.speed.slowest_decay_rate,
                   row.decentralized.speed.settling_time_s.value_or(nan),
                   row.decentralized.speed.peak_control_effort});
    summary_rows.push_back({{"case", row.case_name},
                            {"elements", row.elements},
                            {"care_relative_residual", row.care_relative_residual},
                            {"J_lqr", row.J_lqr},
                            {"f_1z_bandwidth_99_m", row.displacement.bandwidth_99_m},
                            {"f_2z_bandwidth_99_m", row.velocity.bandwidth_99_m},
                            {"f_1_asymmetry", finite_or_null(row.displacement_asymmetry)},
                            {"lqr_speed", speed_json(row.lqr_speed)},
                            {"decentralized",
                             {{"damping", row.decentralized.best_damping},
                              {"J_ratio_to_lqr", finite_or_null(row.decentralized.cost_ratio)},
                              {"speed", speed_json(row.decentralized.speed)}}},
                            {"bands", band_rows}});
  }
  out.write("locality_bands.csv", bands.to_string());
  out.write("locality_gains.csv", gains.to_string());
  return {{"study", "locality"},
          {"damping", damping_text(spec.cases.front().setup)},
          {"rows", summary_rows}};
}

void run_locality(const LocalityOptions& options) {
  const studies::LocalityStudySpec spec = make_spec(options);
  const ResourceEstimate need = resource_estimate(spec);
  const std::vector<studies::LocalityRow> rows = run_study(
      "locality", limits_of(options), need,
      [&](Progress& progress) { return run_with_progress(spec, need.seconds, progress); },
      [&](io::AtomicOutputDirectory& out, const std::vector<studies::LocalityRow>& written) {
        return write_rows(out, spec, written);
      });
  std::cout << "locality: " << rows.size() << " case x mesh runs written to " << options.out
            << "\n";
}

}  // namespace

void add_locality_command(CLI::App& app, CommandRun& chosen) {
  auto options = std::make_shared<LocalityOptions>();
  CLI::App* sub = app.add_subcommand(
      "locality",
      "Locality of the optimal feedback for the paper's, the L2 and the energy cost: banded "
      "LQR, gain decay in metres, decentralized damping u = -c w_t");
  sub->add_option("--elements", options->elements, "meshes N_e, comma-separated")
      ->capture_default_str();
  sub->add_option("--half-widths", options->half_widths, "band half widths k in nodes")
      ->capture_default_str();
  CLI::Option* cases =
      sub->add_option("--cases", options->cases,
                      "cost/layout cases (default all): paper/nodal, paper/point, l2/nodal, "
                      "l2/field, energy/nodal, energy/field");
  add_damping_option(sub, options->damping);
  add_max_memory_option(sub, options->max_memory_gib);
  add_max_time_option(sub, options->max_time_seconds);
  add_quiet_flag(sub, options->quiet);
  sub->add_option("--out", options->out, "write the CSVs and summary.json into this folder")
      ->required();
  sub->callback([options, cases, &chosen] {
    options->cases_given = cases->count() > 0;
    chosen = [options] { run_locality(*options); };
  });
}

}  // namespace beamlqr::cli
