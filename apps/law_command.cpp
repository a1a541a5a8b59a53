// beamlqr law: when is the optimal beam controller decentralized? The locality law of
// studies::run_locality_law (locality_law_study.hpp): J / J* - 1 of the best decentralized laws
// u = -d w_t and u = -(k w + d w_t) over the locality number Lambda, on the FEM beam, its
// refined mesh, the analytic clamped-beam modes and the infinite beam, for every cost, damping
// model and initial-state metric, and the Lambda* where they cross the thresholds. This file
// parses, runs and writes.
#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "beamlqr/core/damping_model.hpp"
#include "beamlqr/core/error.hpp"
#include "beamlqr/core/name_table.hpp"
#include "beamlqr/io/atomic_output_directory.hpp"
#include "beamlqr/io/csv_table.hpp"
#include "beamlqr/io/number_format.hpp"
#include "beamlqr/studies/locality_law_coupled.hpp"
#include "beamlqr/studies/locality_law_study.hpp"
#include "beamlqr/studies/study_estimate.hpp"
#include "cli_support.hpp"
#include "commands.hpp"
#include "memory_estimate.hpp"
#include "progress.hpp"
#include "study_run.hpp"
#include "time_estimate.hpp"

namespace beamlqr::cli {
namespace {

// Gauss-Legendre nodes per excited mode of the infinite beam's modes
// (analytic::infinite_beam_modes: 20 on each of the m wavenumber cells).
constexpr double kInfiniteBeamNodesPerMode = 20.0;

// The comma-separated names of `values`, the form the list options read.
template <typename Value>
std::string joined_names(const std::vector<Value>& values) {
  std::string text;
  for (const Value value : values)
    text += (text.empty() ? "" : ",") + std::string(to_string(value));
  return text;
}

std::string joined_numbers(const std::vector<double>& values) {
  std::string text;
  for (const double value : values) text += (text.empty() ? "" : ",") + io::format_double(value);
  return text;
}

// The defaults are the spec's: one place says what they are.
struct LawOptions {
  LawOptions() {
    const studies::LocalityLawSpec spec;
    costs = joined_names(spec.costs);
    initial_states = joined_names(spec.initial_states);
    displacement_weight = spec.displacement_weight;
    velocity_weight = spec.velocity_weight;
    excited_modes = spec.excited_modes;
    elements_per_width = spec.elements_per_width;
    min_elements = spec.min_elements;
    max_elements = spec.max_elements;
    thresholds = joined_numbers(spec.thresholds);
    target_decay_rate = spec.target_decay_rate;
    const studies::CoupledLawSpec coupled_spec;
    coupled_lambdas = joined_numbers(coupled_spec.locality_numbers);
    band_widths = joined_numbers(coupled_spec.band_widths);
    for (const DampingModel& model : coupled_spec.damping_models)
      coupled_damping_default.push_back(to_string(model));
  }
  std::string lambdas;  // the spec's unless given
  bool lambdas_given = false;
  std::string costs;
  std::vector<std::string> damping;  // the spec's unless given
  std::string initial_states;
  double displacement_weight = 0.0;
  double velocity_weight = 0.0;
  int excited_modes = 0;
  int elements_per_width = 0;
  int min_elements = 0;
  int max_elements = 0;
  std::string thresholds;
  double target_decay_rate = 0.0;
  std::string coupled_lambdas;  // empty: no coupled checks
  std::string band_widths;
  std::vector<std::string> coupled_damping;  // coupled_damping_default unless given
  std::vector<std::string> coupled_damping_default;
  double max_memory_gib = kDefaultMaxMemoryGib;
  double max_time_seconds = kDefaultMaxTimeSeconds;
  bool quiet = false;
  std::string out;
};

// The entries of a comma-separated list (an empty entry stays, and is refused by its parser).
std::vector<std::string> split_list(const std::string& text) {
  std::vector<std::string> parts;
  std::string rest = text + ",";
  for (std::size_t comma; (comma = rest.find(',')) != std::string::npos; rest.erase(0, comma + 1))
    parts.push_back(rest.substr(0, comma));
  return parts;
}

studies::LocalityLawSpec make_spec(const LawOptions& options) {
  studies::LocalityLawSpec spec;
  if (options.lambdas_given)
    spec.locality_numbers = parse_number_list(options.lambdas, "law --lambdas");
  spec.costs.clear();
  for (const std::string& name : split_list(options.costs))
    spec.costs.push_back(fem::parse_field_cost(name));
  if (!options.damping.empty()) {
    spec.damping_models.clear();
    for (const std::string& text : options.damping)
      spec.damping_models.push_back(parse_damping_model(text));
  }
  spec.initial_states.clear();
  for (const std::string& name : split_list(options.initial_states))
    spec.initial_states.push_back(
        parse_named_option("law --initial-states", name, &analytic::parse_initial_states));
  spec.displacement_weight = options.displacement_weight;
  spec.velocity_weight = options.velocity_weight;
  spec.excited_modes = options.excited_modes;
  spec.elements_per_width = options.elements_per_width;
  spec.min_elements = options.min_elements;
  spec.max_elements = options.max_elements;
  spec.thresholds = parse_number_list(options.thresholds, "law --thresholds");
  spec.target_decay_rate = options.target_decay_rate;
  spec.validate();
  return spec;
}

// The coupled checks of the same sweep (none when --coupled-lambdas is empty).
std::optional<studies::CoupledLawSpec> make_coupled_spec(const LawOptions& options,
                                                         const studies::LocalityLawSpec& law) {
  if (options.coupled_lambdas.empty()) return std::nullopt;
  studies::CoupledLawSpec spec;
  spec.law = law;
  spec.locality_numbers = parse_number_list(options.coupled_lambdas, "law --coupled-lambdas");
  spec.band_widths = parse_number_list(options.band_widths, "law --band-widths");
  spec.costs = law.costs;
  spec.damping_models.clear();
  for (const std::string& text :
       options.coupled_damping.empty() ? options.coupled_damping_default : options.coupled_damping)
    spec.damping_models.push_back(parse_damping_model(text));
  spec.validate();
  return spec;
}

double points_of(const studies::LocalityLawSpec& spec) {
  return static_cast<double>(spec.costs.size() * spec.damping_models.size() *
                             spec.initial_states.size() * spec.locality_numbers.size());
}

double thresholds_of(const studies::LocalityLawSpec& spec) {
  return 2.0 * static_cast<double>(spec.costs.size() * spec.damping_models.size() *
                                   spec.initial_states.size() * spec.thresholds.size());
}

// Every mesh the sweep solves: N_e at each Lambda and its refinement 2 N_e.
std::set<int> meshes_of(const studies::LocalityLawSpec& spec) {
  std::set<int> meshes;
  for (const double lambda : spec.locality_numbers) {
    const int elements = studies::locality_law_elements(spec, lambda);
    meshes.insert(elements);
    meshes.insert(2 * elements);
  }
  return meshes;
}

constexpr double kPointColumns = 36.0;
constexpr double kThresholdColumns = 11.0;

// Bytes at the peak: the dense eigenproblem of the finest mesh (the refined mesh of the largest
// Lambda, 2 (N_e - 1) DOFs; the meshes come one after another, only their frequencies are
// kept), the frequencies of every mesh, and the tables with their JSON copy.
double memory_estimate(const studies::LocalityLawSpec& spec) {
  constexpr double kJsonBytesPerNumber = 160.0;  // key, node and value of an object member
  const int finest = 2 * studies::locality_law_elements(spec, spec.locality_numbers.back());
  double frequencies = 0.0;
  for (const int elements : meshes_of(spec)) frequencies += 2.0 * (elements - 1.0);
  const double cells = points_of(spec) * kPointColumns + thresholds_of(spec) * kThresholdColumns;
  return dense_modal_solve_bytes(2.0 * (finest - 1.0)) + sizeof(double) * frequencies +
         csv_table_bytes(points_of(spec), kPointColumns) +
         csv_table_bytes(thresholds_of(spec), kThresholdColumns) + kJsonBytesPerNumber * cells;
}

// Seconds on one core: one dense eigenproblem per distinct mesh, then the closed forms and law
// searches of every point on its FEM, refined, analytic and infinite modes.
double time_estimate(const studies::LocalityLawSpec& spec) {
  double seconds = 0.0;
  for (const int elements : meshes_of(spec)) seconds += law_mesh_seconds(elements);
  const double combinations = static_cast<double>(spec.costs.size() * spec.damping_models.size() *
                                                  spec.initial_states.size());
  for (const double lambda : spec.locality_numbers) {
    const double elements = studies::locality_law_elements(spec, lambda);
    const double modes = 2.0 * (elements - 1.0) + 2.0 * (2.0 * elements - 1.0) +
                         spec.analytic_modes + kInfiniteBeamNodesPerMode * spec.excited_modes;
    seconds += combinations * law_point_seconds(modes);
  }
  return seconds;
}

// Seconds of the coupled checks, one locality run's worth per point (its CARE and Lyapunov
// solves on 4 (N_e - 1) states): 3 Lyapunov solves per band, and the node-local search's
// ~30 evaluations counted as 10 bands.
double coupled_time_estimate(const studies::CoupledLawSpec& spec) {
  constexpr double kNodeLocalSearchAsBands = 10.0;
  const double combinations = static_cast<double>(spec.costs.size() * spec.damping_models.size());
  double seconds = 0.0;
  for (const double lambda : spec.locality_numbers)
    seconds += combinations *
               studies::dense_lqr_solves_seconds(
                   studies::locality_law_elements(spec.law, lambda),
                   1.0 + static_cast<double>(spec.band_widths.size()) + kNodeLocalSearchAsBands);
  return seconds;
}

double coupled_memory_estimate(const studies::CoupledLawSpec& spec) {
  double finest = 0.0;
  for (const double lambda : spec.locality_numbers)
    finest =
        std::max(finest, static_cast<double>(studies::locality_law_elements(spec.law, lambda)));
  return studies::dense_lqr_bytes(finest);
}

nlohmann::json finite_or_null(double value) {
  return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(nullptr);
}

// The best laws of one set of modes, as JSON.
nlohmann::json evaluation_json(const studies::LawEvaluation& e) {
  return {{"optimal_cost", finite_or_null(e.optimal_cost)},
          {"damping_excess", finite_or_null(e.damping_excess())},
          {"stiffness_damping_excess", finite_or_null(e.stiffness_damping_excess())},
          {"damping_d", finite_or_null(e.damping.velocity_gain)},
          {"stiffness_damping_d", finite_or_null(e.stiffness_damping.velocity_gain)},
          {"stiffness_damping_k", finite_or_null(e.stiffness_damping.position_gain)}};
}

// Stages the points, thresholds, matched laws and coupled checks; returns the summary.
nlohmann::json write_result(io::AtomicOutputDirectory& out, const studies::LocalityLawSpec& spec,
                            const std::optional<studies::CoupledLawSpec>& coupled_spec,
                            const studies::LocalityLawResult& result,
                            const std::vector<studies::CoupledLawPoint>& coupled) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const auto finite = [nan](double value) { return std::isfinite(value) ? value : nan; };
  std::vector<std::string> point_header = {"cost",    "damping",       "initial_states",
                                           "lambda",  "lambda_energy", "control_weight",
                                           "width_m", "elements"};
  for (const char* model : {"fem", "refined", "analytic", "infinite"})
    for (const char* column : {"damping_excess", "stiffness_damping_excess", "damping_d",
                               "stiffness_damping_d", "stiffness_damping_k"})
      point_header.push_back(std::string(model) + "_" + column);
  for (const char* column :
       {"optimal_decay_rate", "damping_decay_rate", "stiffness_damping_decay_rate",
        "analytic_optimal_decay_rate", "optimal_settling_time_s", "damping_settling_time_s",
        "optimal_peak_effort", "damping_peak_effort"})
    point_header.emplace_back(column);
  io::CsvTable points(point_header);
  nlohmann::json point_json = nlohmann::json::array();
  for (const studies::LocalityLawPoint& p : result.points) {
    std::vector<io::CsvCell> row = {std::string(fem::to_string(p.cost)),
                                    to_string(p.damping),
                                    std::string(analytic::to_string(p.initial_states)),
                                    p.locality_number,
                                    p.energy_locality_number,
                                    p.control_weight,
                                    p.width_m,
                                    static_cast<double>(p.elements)};
    for (const studies::LawEvaluation* e : {&p.fem, &p.refined, &p.analytic, &p.infinite}) {
      row.emplace_back(finite(e->damping_excess()));
      row.emplace_back(finite(e->stiffness_damping_excess()));
      row.emplace_back(finite(e->damping.velocity_gain));
      row.emplace_back(finite(e->stiffness_damping.velocity_gain));
      row.emplace_back(finite(e->stiffness_damping.position_gain));
    }
    for (const double value :
         {p.optimal_decay_rate, p.damping_decay_rate, p.stiffness_damping_decay_rate,
          p.analytic_optimal_decay_rate, p.optimal_settling_time, p.damping_settling_time,
          p.optimal_peak_effort, p.damping_peak_effort})
      row.emplace_back(finite(value));
    points.add_row(std::move(row));
    point_json.push_back(
        {{"cost", fem::to_string(p.cost)},
         {"damping", to_string(p.damping)},
         {"initial_states", analytic::to_string(p.initial_states)},
         {"lambda", p.locality_number},
         {"lambda_energy", p.energy_locality_number},
         {"control_weight", p.control_weight},
         {"width_m", p.width_m},
         {"elements", p.elements},
         {"fem", evaluation_json(p.fem)},
         {"refined", evaluation_json(p.refined)},
         {"analytic", evaluation_json(p.analytic)},
         {"infinite", evaluation_json(p.infinite)},
         {"optimal_decay_rate", finite_or_null(p.optimal_decay_rate)},
         {"damping_decay_rate", finite_or_null(p.damping_decay_rate)},
         {"stiffness_damping_decay_rate", finite_or_null(p.stiffness_damping_decay_rate)},
         {"analytic_optimal_decay_rate", finite_or_null(p.analytic_optimal_decay_rate)},
         {"optimal_settling_time_s", finite_or_null(p.optimal_settling_time)},
         {"damping_settling_time_s", finite_or_null(p.damping_settling_time)},
         {"optimal_peak_effort", finite_or_null(p.optimal_peak_effort)},
         {"damping_peak_effort", finite_or_null(p.damping_peak_effort)}});
  }
  // A window end the sweep does not reach is NaN: "nan" in the CSV, null in the JSON.
  io::CsvTable thresholds({"cost", "damping", "initial_states", "law", "threshold",
                           "analytic_lower", "analytic_upper", "infinite_lower", "infinite_upper",
                           "fem_lower", "fem_upper"});
  nlohmann::json threshold_json = nlohmann::json::array();
  for (const studies::LocalityThreshold& t : result.thresholds) {
    thresholds.add_row(
        {std::string(fem::to_string(t.cost)), to_string(t.damping),
         std::string(analytic::to_string(t.initial_states)), std::string(studies::to_string(t.law)),
         t.threshold, finite(t.analytic_lower), finite(t.analytic_upper), finite(t.infinite_lower),
         finite(t.infinite_upper), finite(t.fem_lower), finite(t.fem_upper)});
    threshold_json.push_back({{"cost", fem::to_string(t.cost)},
                              {"damping", to_string(t.damping)},
                              {"initial_states", analytic::to_string(t.initial_states)},
                              {"law", studies::to_string(t.law)},
                              {"threshold", t.threshold},
                              {"analytic_lower", finite_or_null(t.analytic_lower)},
                              {"analytic_upper", finite_or_null(t.analytic_upper)},
                              {"infinite_lower", finite_or_null(t.infinite_lower)},
                              {"infinite_upper", finite_or_null(t.infinite_upper)},
                              {"fem_lower", finite_or_null(t.fem_lower)},
                              {"fem_upper", finite_or_null(t.fem_upper)}});
  }
  // Matched performance: every cost x damping model at the target decay rate.
  io::CsvTable matched({"cost", "damping", "reachable", "best_decay_rate", "control_weight",
                        "lambda", "optimal_decay_rate", "damping_decay_rate",
                        "optimal_settling_time_s", "damping_settling_time_s", "optimal_peak_effort",
                        "damping_peak_effort", "damping_excess", "stiffness_damping_excess",
                        "equal_energy_damping_excess", "equal_energy_stiffness_damping_excess",
                        "damping_d"});
  nlohmann::json matched_json = nlohmann::json::array();
  for (const studies::MatchedLaw& m : result.matched) {
    const double d_excess = m.reachable ? m.law.damping_excess() : nan;
    const double kd_excess = m.reachable ? m.law.stiffness_damping_excess() : nan;
    const double e_excess = m.reachable ? m.equal_energy.damping_excess() : nan;
    const double ekd_excess = m.reachable ? m.equal_energy.stiffness_damping_excess() : nan;
    const double d = m.reachable ? m.law.damping.velocity_gain : nan;
    matched.add_row({std::string(fem::to_string(m.cost)), to_string(m.damping),
                     m.reachable ? 1.0 : 0.0, m.best_decay_rate, finite(m.control_weight),
                     finite(m.locality_number), finite(m.optimal_decay_rate),
                     finite(m.damping_decay_rate), finite(m.optimal_settling_time),
                     finite(m.damping_settling_time), finite(m.optimal_peak_effort),
                     finite(m.damping_peak_effort), d_excess, kd_excess, e_excess, ekd_excess, d});
    matched_json.push_back({{"cost", fem::to_string(m.cost)},
                            {"damping", to_string(m.damping)},
                            {"reachable", m.reachable},
                            {"best_decay_rate", finite_or_null(m.best_decay_rate)},
                            {"control_weight", finite_or_null(m.control_weight)},
                            {"lambda", finite_or_null(m.locality_number)},
                            {"optimal_decay_rate", finite_or_null(m.optimal_decay_rate)},
                            {"damping_decay_rate", finite_or_null(m.damping_decay_rate)},
                            {"optimal_settling_time_s", finite_or_null(m.optimal_settling_time)},
                            {"damping_settling_time_s", finite_or_null(m.damping_settling_time)},
                            {"optimal_peak_effort", finite_or_null(m.optimal_peak_effort)},
                            {"damping_peak_effort", finite_or_null(m.damping_peak_effort)},
                            {"damping_excess", finite_or_null(d_excess)},
                            {"stiffness_damping_excess", finite_or_null(kd_excess)},
                            {"equal_energy_damping_excess", finite_or_null(e_excess)},
                            {"equal_energy_stiffness_damping_excess", finite_or_null(ekd_excess)},
                            {"damping_d", finite_or_null(d)}});
  }
  // The coupled checks: bands of physical half-width and node-local nodal loads.
  io::CsvTable coupled_table({"cost",
                              "damping",
                              "lambda",
                              "elements",
                              "care_relative_residual",
                              "J_lqr",
                              "J_decoupled",
                              "node_local_d",
                              "node_local_J_ratio",
                              "node_local_max_real",
                              "band_widths",
                              "band_half_width_m",
                              "band_half_width_nodes",
                              "band_stabilizing",
                              "band_J_ratio",
                              "band_max_real",
                              "J_lqr_equal_energy",
                              "node_local_d_equal_energy",
                              "node_local_J_ratio_equal_energy",
                              "band_J_ratio_equal_energy"});
  nlohmann::json coupled_json = nlohmann::json::array();
  for (const studies::CoupledLawPoint& p : coupled) {
    nlohmann::json bands = nlohmann::json::array();
    for (const studies::CoupledBand& b : p.bands) {
      coupled_table.add_row({std::string(fem::to_string(p.cost)),
                             to_string(p.damping),
                             p.locality_number,
                             static_cast<double>(p.elements),
                             p.care_relative_residual,
                             p.J_lqr,
                             p.J_decoupled,
                             p.node_local_damping,
                             finite(p.node_local_cost_ratio),
                             p.node_local_max_real,
                             b.widths,
                             b.half_width_m,
                             static_cast<double>(b.half_width_nodes),
                             b.stabilizing ? 1.0 : 0.0,
                             finite(b.cost_ratio),
                             b.closed_loop_max_real,
                             p.J_lqr_equal_energy,
                             p.node_local_damping_equal_energy,
                             finite(p.node_local_cost_ratio_equal_energy),
                             finite(b.cost_ratio_equal_energy)});
      bands.push_back({{"widths", b.widths},
                       {"half_width_m", b.half_width_m},
                       {"half_width_nodes", b.half_width_nodes},
                       {"stabilizing", b.stabilizing},
                       {"J_ratio", finite_or_null(b.cost_ratio)},
                       {"J_ratio_equal_energy", finite_or_null(b.cost_ratio_equal_energy)},
                       {"max_real", b.closed_loop_max_real}});
    }
    coupled_json.push_back(
        {{"cost", fem::to_string(p.cost)},
         {"damping", to_string(p.damping)},
         {"lambda", p.locality_number},
         {"elements", p.elements},
         {"care_relative_residual", p.care_relative_residual},
         {"J_lqr", p.J_lqr},
         {"J_decoupled", p.J_decoupled},
         {"node_local_d", p.node_local_damping},
         {"node_local_J_ratio", finite_or_null(p.node_local_cost_ratio)},
         {"node_local_max_real", p.node_local_max_real},
         {"J_lqr_equal_energy", p.J_lqr_equal_energy},
         {"node_local_d_equal_energy", p.node_local_damping_equal_energy},
         {"node_local_J_ratio_equal_energy", finite_or_null(p.node_local_cost_ratio_equal_energy)},
         {"bands", bands}});
  }
  out.write("law_points.csv", points.to_string());
  out.write("law_thresholds.csv", thresholds.to_string());
  out.write("law_matched.csv", matched.to_string());
  if (coupled_spec) out.write("law_coupled.csv", coupled_table.to_string());
  return nlohmann::json({{"study", "law"},
                         {"target_decay_rate", spec.target_decay_rate},
                         {"max_refinement_change", finite_or_null(result.max_refinement_change)},
                         {"thresholds", threshold_json},
                         {"matched", matched_json},
                         {"coupled", coupled_json},
                         {"points", point_json}});
}

void run_law(const LawOptions& options) {
  const studies::LocalityLawSpec spec = make_spec(options);
  const std::optional<studies::CoupledLawSpec> coupled_spec = make_coupled_spec(options, spec);
  const double bytes =
      std::max(memory_estimate(spec), coupled_spec ? coupled_memory_estimate(*coupled_spec) : 0.0);
  const double seconds =
      time_estimate(spec) + (coupled_spec ? coupled_time_estimate(*coupled_spec) : 0.0);
  const ResourceEstimate need{bytes, seconds};
  // The sweep and, when asked, the coupled checks (CoupledLawSpec): one result.
  struct LawRun {
    studies::LocalityLawResult result;
    std::vector<studies::CoupledLawPoint> coupled;
  };
  const LawRun run = run_study(
      "law", limits_of(options), need,
      [&](Progress& progress) {
        progress.step(std::to_string(static_cast<long>(points_of(spec))) + " points on " +
                      std::to_string(meshes_of(spec).size()) + " meshes (about " +
                      format_duration(need.seconds) + ")");
        LawRun computed{studies::run_locality_law(spec), {}};
        if (coupled_spec) {
          progress.step("coupled checks: bands and node-local loads at " +
                        std::to_string(coupled_spec->locality_numbers.size()) + " Lambda");
          computed.coupled = studies::run_coupled_law(*coupled_spec);
        }
        return computed;
      },
      [&](io::AtomicOutputDirectory& out, const LawRun& computed) {
        return write_result(out, spec, coupled_spec, computed.result, computed.coupled);
      });
  std::cout << "law: " << run.result.points.size() << " points and " << run.result.thresholds.size()
            << " thresholds written to " << options.out << "\n";
}

}  // namespace

void add_law_command(CLI::App& app, CommandRun& chosen) {
  auto options = std::make_shared<LawOptions>();
  CLI::App* sub = app.add_subcommand(
      "law",
      "The locality law: J/J* - 1 of the best decentralized laws u = -d w_t and "
      "u = -(k w + d w_t) over the locality number Lambda, on the FEM beam, its refined mesh, "
      "the analytic clamped-beam modes and the infinite beam, and the thresholds Lambda*");
  CLI::Option* lambdas = sub->add_option(
      "--lambdas", options->lambdas,
      "locality numbers Lambda, strictly ascending (default 33 points, 16 per decade, 1 to 100)");
  sub->add_option("--costs", options->costs, "consistent costs: l2, energy")->capture_default_str();
  sub->add_option("--damping", options->damping,
                  "a damping model, repeatable: none, modal:ZETA, external:ALPHA, "
                  "kelvin-voigt:BETA, rayleigh:ALPHA,BETA (SI; default none, modal:5e-5, and "
                  "external, kelvin-voigt, rayleigh with ratio 5e-5 at modes 1 (and 15))")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  sub->add_option(
         "--initial-states", options->initial_states,
         "initial-state metrics, some of: " + names_text(names_of(analytic::kInitialStates)))
      ->capture_default_str();
  add_real_option(sub, "--displacement-weight", options->displacement_weight,
                  "a of the cost int (a w^2 [or a w_xx^2] + b w_t^2 + c u^2) dx dt");
  add_real_option(sub, "--velocity-weight", options->velocity_weight, "b of the cost");
  sub->add_option("--excited-modes", options->excited_modes,
                  "modes m of the initial states (and of the equal-energy covariance)")
      ->capture_default_str()
      ->transform(decimal_integer());
  sub->add_option("--elements-per-width", options->elements_per_width,
                  "elements across the kernel width 3.27 L / Lambda")
      ->capture_default_str()
      ->transform(decimal_integer());
  sub->add_option("--min-elements", options->min_elements, "the coarsest mesh used")
      ->capture_default_str()
      ->transform(decimal_integer());
  sub->add_option("--max-elements", options->max_elements, "the finest (refined) mesh allowed")
      ->capture_default_str()
      ->transform(decimal_integer());
  sub->add_option("--thresholds", options->thresholds, "thresholds of J/J* - 1 for Lambda*")
      ->capture_default_str();
  add_real_option(sub, "--target-decay-rate", options->target_decay_rate,
                  "matched performance: compare every cost and damping model at the control "
                  "weight whose LQR decays at this slowest rate, 1/s (default 10)");
  sub->add_option("--coupled-lambdas", options->coupled_lambdas,
                  "Lambda of the coupled checks (bands, node-local nodal loads); empty: none")
      ->capture_default_str();
  sub->add_option("--band-widths", options->band_widths,
                  "band half-widths of the coupled checks, in units of 3.27 L / Lambda")
      ->capture_default_str();
  sub->add_option("--coupled-damping", options->coupled_damping,
                  "a damping model of the coupled checks, repeatable (default none, modal:5e-5)")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  add_max_memory_option(sub, options->max_memory_gib);
  add_max_time_option(sub, options->max_time_seconds);
  add_quiet_flag(sub, options->quiet);
  sub->add_option("--out", options->out, "write the CSVs and summary.json into this folder")
      ->required();
  sub->callback([options, lambdas, &chosen] {
    options->lambdas_given = lambdas->count() > 0;
    chosen = [options] { run_law(*options); };
  });
}

}  // namespace beamlqr::cli
