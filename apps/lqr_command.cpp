// beamlqr lqr: the control studies of the paper's Section 3.4 on the finite element beam,
// as studies::run_lqr_study (lqr_study.hpp); this file only parses the options into a spec
// and writes the result. The actuator layout and the controller are the spec's:
//   --layout nodal      3.4.1: a force and a torque at every free node (the default)
//   --layout field      a control field in the Hermite basis instead
//   --layout point      3.4.2: point forces at 1/3, 1/2, 2/3 L
//   --controller collocated (with --layout point)  3.4.3: u_i = -g_i dw/dt(x_i) at the point
//                actuators, g_i inherited from the point LQR's nodal velocity gains (eq. 44),
//                plus the best single gain scale
// --cost paper weighs the modal coordinates (Q = diag(I, q I), R = r I); --cost l2 and
// --cost energy are the consistent discretisations of field costs (--weights a,b,c).
#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "beamlqr/analysis/gain_locality.hpp"
#include "beamlqr/control/care.hpp"
#include "beamlqr/core/error.hpp"
#include "beamlqr/core/mode_normalization.hpp"
#include "beamlqr/core/name_table.hpp"
#include "beamlqr/core/overloaded.hpp"
#include "beamlqr/io/atomic_output_directory.hpp"
#include "beamlqr/io/csv_table.hpp"
#include "beamlqr/io/number_format.hpp"
#include "beamlqr/studies/beam_study.hpp"
#include "beamlqr/studies/closed_loop_study.hpp"
#include "beamlqr/studies/lqr_study.hpp"
#include "beamlqr/studies/nodal_gains.hpp"
#include "beamlqr/studies/study_estimate.hpp"
#include "cli_support.hpp"
#include "commands.hpp"
#include "memory_estimate.hpp"
#include "progress.hpp"
#include "study_run.hpp"
#include "time_estimate.hpp"

namespace beamlqr::cli {
namespace {

// Inputs written one column each to control.csv (the distributed case has ~100).
constexpr Eigen::Index kMaxInputColumns = 10;

struct LqrOptions {
  std::string layout = "nodal";
  std::string controller = "lqr";
  std::string cost = "paper";
  std::string damping;  // Table 1's modal ratio unless given
  std::string weights;  // empty: the cost's defaults
  std::string boundary_condition = "clamped-clamped";
  int elements = 50;
  std::string method = "schur";
  std::optional<double> velocity_weight;  // empty: the layout's
  std::optional<double> input_weight;
  std::string actuators = "1/3,1/2,2/3";
  bool actuators_given = false;
  double horizon = 2.0;
  int samples = 2001;
  std::string normalization = "mass";
  bool normalization_given = false;
  std::optional<double> saturation;  // empty: no saturated simulation
  double max_memory_gib = kDefaultMaxMemoryGib;
  double max_time_seconds = kDefaultMaxTimeSeconds;
  bool quiet = false;
  std::string out;
};

// What the run needs: the study's estimate (studies/study_estimate.hpp) and the tables of
// ~20 columns written at every response sample.
ResourceEstimate resource_estimate(const studies::LqrStudySpec& spec) {
  constexpr double kCsvColumns = 20.0;
  const studies::StudyEstimate study = studies::estimate(spec);
  return {study.bytes + csv_table_bytes(spec.response.samples, kCsvColumns), study.seconds};
}

// --layout, with --actuators the positions of point forces (and of nothing else).
studies::ActuatorLayout parse_layout(const LqrOptions& options) {
  const studies::ActuatorLayout named =
      parse_named_option("lqr --layout", options.layout, &studies::parse_actuator_layout);
  const auto no_positions = [&](const auto& layout) -> studies::ActuatorLayout {
    require(!options.actuators_given,
            "lqr: --actuators applies only to point forces, not to --layout " + options.layout);
    return layout;
  };
  return std::visit(
      Overloaded{[&](const studies::NodalLoads& layout) { return no_positions(layout); },
                 [&](const studies::ControlField& layout) { return no_positions(layout); },
                 [&](const studies::PointForces&) -> studies::ActuatorLayout {
                   return studies::PointForces{
                       parse_number_list(options.actuators, "lqr --actuators")};
                 }},
      named);
}

// --controller: the LQR, or the collocated feedback at point forces (Section 3.4.3).
studies::StudyController parse_controller(const LqrOptions& options,
                                          const studies::ActuatorLayout& layout) {
  const studies::StudyController controller =
      parse_named_option("lqr --controller", options.controller, &studies::parse_study_controller);
  const bool at_points = std::visit(Overloaded{[](const studies::NodalLoads&) { return false; },
                                               [](const studies::ControlField&) { return false; },
                                               [](const studies::PointForces&) { return true; }},
                                    layout);
  std::visit(Overloaded{[](const studies::LqrController&) {},
                        [&](const studies::CollocatedController&) {
                          require(at_points,
                                  "lqr: --controller collocated feeds back the velocity at point "
                                  "forces: it needs --layout point, not --layout " +
                                      options.layout);
                        },
                        [&](const studies::BandedLqrController&) {
                          throw std::invalid_argument(
                              "lqr: --controller " + options.controller +
                              " takes a band half width the command line does not set; the "
                              "LQR's band trade-off is in band_tradeoff.csv");
                        }},
             controller);
  return controller;
}

studies::StudyCost parse_cost(const LqrOptions& options) {
  studies::StudyCost cost = studies::parse_study_cost(options.cost);
  if (auto* paper = std::get_if<studies::ModalWeightCost>(&cost)) {
    require(options.weights.empty(),
            "lqr: --weights applies to --cost l2 or energy; the paper's cost takes --q and --r");
    for (const auto& [weight, name] :
         {std::pair{options.velocity_weight, "--q"}, std::pair{options.input_weight, "--r"}}) {
      require(!weight || (std::isfinite(*weight) && *weight > 0.0),
              std::string("lqr: ") + name + " must be a positive number, got " +
                  std::to_string(weight.value_or(0.0)));
    }
    paper->velocity_weight = options.velocity_weight;
    paper->input_weight = options.input_weight;
    paper->normalization =
        parse_named_option("lqr --normalization", options.normalization, &parse_mode_normalization);
    return cost;
  }
  require(!options.velocity_weight && !options.input_weight,
          "lqr: --q and --r weigh the paper's modal cost; --cost " + options.cost +
              " takes --weights a,b,c");
  require(!options.normalization_given,
          "lqr: --normalization does not apply to --cost " + options.cost +
              ": it sets the modes of the paper's modal cost, and a field cost does not depend "
              "on them");
  auto& field = std::get<studies::FieldCostSpec>(cost);
  if (!options.weights.empty()) {
    const std::vector<double> weights = parse_number_list(options.weights, "lqr --weights");
    require(weights.size() == 3,
            "lqr: --weights takes three numbers a,b,c, got " + std::to_string(weights.size()));
    field.weights = {weights[0], weights[1], weights[2]};
  }
  return cost;
}

// Everything the user typed, checked before any file is staged.
studies::LqrStudySpec make_spec(const LqrOptions& options) {
  studies::LqrStudySpec spec;
  spec.setup.parameters.elements = options.elements;
  spec.setup.boundary_condition = fem::parse_boundary_condition(options.boundary_condition);
  spec.setup.layout = parse_layout(options);
  spec.controller = parse_controller(options, spec.setup.layout);
  spec.setup.cost = parse_cost(options);
  apply_damping_option(options.damping, spec.setup);
  spec.care.method =
      parse_named_option("lqr --method", options.method, &control::parse_care_method);
  require(std::isfinite(options.horizon) && options.horizon > 0.0,
          "lqr: --horizon must be positive, got " + std::to_string(options.horizon));
  // parse_number gives finite values only: an overflow is refused, not "no limit".
  require(!options.saturation || *options.saturation > 0.0,
          "lqr: --saturation must be a positive actuator limit, got " +
              io::format_double(options.saturation.value_or(0.0)));
  spec.response.horizon_s = options.horizon;
  spec.response.samples = options.samples;
  spec.saturation_limit = options.saturation.value_or(std::numeric_limits<double>::infinity());
  return spec;
}

nlohmann::json optional_number(const std::optional<double>& value) {
  return value ? nlohmann::json(*value) : nlohmann::json(nullptr);
}

nlohmann::json finite_or_null(double value) {
  return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(nullptr);
}

// locality.csv (one row per gain map) and distance_profile.csv.
void write_locality(io::AtomicOutputDirectory& out, const studies::GainMaps& maps) {
  io::CsvTable metrics({"gain", "decay_rate_per_node", "decay_rms_log_residual", "fraction_0_min",
                        "fraction_0_mean", "fraction_1_min", "fraction_1_mean", "fraction_2_min",
                        "fraction_2_mean", "fraction_5_min", "fraction_5_mean",
                        "bandwidth_99_nodes", "decay_rate_per_m", "bandwidth_99_m"});
  io::CsvTable profile({"gain", "distance_nodes", "mean_abs", "max_abs"});
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const studies::LocalitySummary& locality : maps.locality) {
    std::vector<io::CsvCell> row{locality.name, locality.decay ? locality.decay->rate : nan,
                                 locality.decay ? locality.decay->rms_log_residual : nan};
    for (const analysis::BandFraction& fraction : locality.band_fractions) {
      row.emplace_back(fraction.minimum);
      row.emplace_back(fraction.mean);
    }
    row.emplace_back(locality.bandwidth_99_nodes);
    row.emplace_back(locality.decay_rate_per_m);
    row.emplace_back(locality.bandwidth_99_m);
    metrics.add_row(std::move(row));
    for (const analysis::DistanceBin& bin : locality.distance_profile) {
      if (bin.entries == 0) continue;
      profile.add_row(
          {locality.name, static_cast<double>(bin.distance), bin.mean_abs, bin.max_abs});
    }
  }
  out.write("locality.csv", metrics.to_string());
  out.write("distance_profile.csv", profile.to_string());
}

// Time histories: energy and control effort at every sample, the deflection envelope over
// the nodes at every sample, every node's deflection in the window.
void write_response(io::AtomicOutputDirectory& out, const studies::LqrStudyResult& result) {
  const studies::ClosedLoopResponse &closed = result.closed, &open = result.open;
  const std::optional<studies::ClosedLoopResponse>& saturated = result.saturated;
  const Eigen::VectorXd& times = closed.trajectory.times;
  std::vector<std::string> energy_header{"t_s", "energy_closed_J", "energy_open_J"};
  if (saturated) energy_header.emplace_back("energy_saturated_J");
  io::CsvTable energy(energy_header);
  for (Eigen::Index k = 0; k < times.size(); ++k) {
    std::vector<io::CsvCell> row{times(k), closed.energy(k), open.energy(k)};
    if (saturated) row.emplace_back(saturated->energy(k));
    energy.add_row(std::move(row));
  }
  out.write("energy.csv", energy.to_string());

  const Eigen::Index inputs = closed.inputs.rows();
  const Eigen::Index columns = std::min(inputs, kMaxInputColumns);
  std::vector<std::string> control_header{"t_s", "max_abs_u"};
  for (Eigen::Index i = 0; i < columns; ++i) control_header.push_back("u_" + std::to_string(i));
  if (saturated) control_header.emplace_back("max_abs_u_saturated");
  io::CsvTable control(control_header);
  for (Eigen::Index k = 0; k < times.size(); ++k) {
    std::vector<io::CsvCell> row{times(k), closed.inputs.col(k).cwiseAbs().maxCoeff()};
    for (Eigen::Index i = 0; i < columns; ++i) row.emplace_back(closed.inputs(i, k));
    if (saturated) row.emplace_back(saturated->inputs.col(k).cwiseAbs().maxCoeff());
    control.add_row(std::move(row));
  }
  out.write("control.csv", control.to_string());

  const fem::BeamModel& model = result.study.model;
  const int elements = model.parameters().elements;
  io::CsvTable envelope({"t_s", "open_min_m", "open_max_m", "open_mid_m", "closed_min_m",
                         "closed_max_m", "closed_mid_m"});
  for (Eigen::Index k = 0; k < times.size(); ++k) {
    std::vector<io::CsvCell> row{times(k)};
    for (const auto* response : {&open, &closed}) {
      const auto column = response->deflection.col(k);
      row.insert(row.end(), {column.minCoeff(), column.maxCoeff(), column(elements / 2)});
    }
    envelope.add_row(std::move(row));
  }
  out.write("deflection_envelope.csv", envelope.to_string());

  std::vector<std::string> header{"t_s"};
  for (int node = 0; node <= elements; ++node) header.push_back("w_" + std::to_string(node) + "_m");
  auto deflection_csv = [&](const studies::ClosedLoopResponse& response) {
    io::CsvTable table(header);
    for (Eigen::Index k = 0; k < response.trajectory.times.size(); ++k) {
      std::vector<io::CsvCell> row{response.trajectory.times(k)};
      for (int node = 0; node <= elements; ++node) row.emplace_back(response.deflection(node, k));
      table.add_row(std::move(row));
    }
    return table.to_string();
  };
  out.write("deflection_closed.csv", deflection_csv(result.closed_window));
  out.write("deflection_open.csv", deflection_csv(result.open_window));
  io::CsvTable nodes({"node", "x_m"});
  for (int node = 0; node <= elements; ++node)
    nodes.add_row({static_cast<double>(node), model.node_position(node)});
  out.write("nodes.csv", nodes.to_string());
}

// The eight gain blocks of one input per free DOF (long format).
void write_gain_blocks(io::AtomicOutputDirectory& out,
                       const studies::DistributedGainBlocks& blocks) {
  const auto named = blocks.named();
  std::vector<std::string> header{"actuator_node", "sensor_node"};
  for (const auto& [name, block] : named) header.push_back(name);
  io::CsvTable maps(header);
  const Eigen::Index n = blocks.nodes.size();
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = 0; j < n; ++j) {
      std::vector<io::CsvCell> row{static_cast<double>(blocks.nodes(i)),
                                   static_cast<double>(blocks.nodes(j))};
      for (const auto& [name, block] : named) row.emplace_back((*block)(i, j));
      maps.add_row(std::move(row));
    }
  }
  out.write("gain_blocks.csv", maps.to_string());
}

// f_1z, f_2z along the beam for each point actuator.
void write_gain_profiles(io::AtomicOutputDirectory& out, const studies::BeamStudy& study,
                         const studies::DeflectionGainProfiles& profiles) {
  io::CsvTable table({"actuator", "actuator_x_m", "node", "x_m", "f_1z", "f_2z"});
  for (Eigen::Index i = 0; i < profiles.displacement.rows(); ++i) {
    for (Eigen::Index j = 0; j < profiles.nodes.size(); ++j) {
      table.add_row(
          {static_cast<double>(i), study.actuator_positions_m[static_cast<std::size_t>(i)],
           static_cast<double>(profiles.nodes(j)), study.model.node_position(profiles.nodes(j)),
           profiles.displacement(i, j), profiles.velocity(i, j)});
    }
  }
  out.write("gain_profiles.csv", table.to_string());
}

nlohmann::json write_band_tradeoff(io::AtomicOutputDirectory& out,
                                   const std::vector<studies::BandedGainResult>& bands) {
  io::CsvTable table({"half_width_nodes", "stabilizing", "J", "J_ratio_to_lqr",
                      "closed_loop_max_real", "kept_abs_fraction", "displacement_banded_max_real",
                      "velocity_banded_max_real", "displacement_banded_J_ratio",
                      "velocity_banded_J_ratio"});
  nlohmann::json rows = nlohmann::json::array();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const auto finite = [nan](double value) { return std::isfinite(value) ? value : nan; };
  for (const studies::BandedGainResult& band : bands) {
    const bool stable = band.performance.stabilizing;
    table.add_row({static_cast<double>(band.half_width), stable ? 1.0 : 0.0,
                   stable ? band.performance.J : nan, stable ? band.cost_ratio : nan,
                   band.performance.closed_loop_max_real, band.kept_fraction,
                   band.displacement_banded_max_real, band.velocity_banded_max_real,
                   finite(band.displacement_banded_cost_ratio),
                   finite(band.velocity_banded_cost_ratio)});
    rows.push_back(
        {{"half_width", band.half_width},
         {"stabilizing", stable},
         {"J_ratio_to_lqr", stable ? nlohmann::json(band.cost_ratio) : nullptr},
         {"closed_loop_max_real", band.performance.closed_loop_max_real},
         {"displacement_banded_max_real", band.displacement_banded_max_real},
         {"velocity_banded_max_real", band.velocity_banded_max_real},
         {"displacement_banded_J_ratio", finite_or_null(band.displacement_banded_cost_ratio)},
         {"velocity_banded_J_ratio", finite_or_null(band.velocity_banded_cost_ratio)}});
  }
  out.write("band_tradeoff.csv", table.to_string());
  return rows;
}

// The collocated gains and the scale sweep (Section 3.4.3).
void write_collocated(io::AtomicOutputDirectory& out, const studies::LqrStudyResult& result,
                      nlohmann::json& summary) {
  const studies::CollocatedOutcome& collocated = *result.collocated;
  const Eigen::VectorXd& gains = collocated.gains;
  const studies::GainScaleSearch& search = collocated.scale_search;
  io::CsvTable gain_table({"actuator", "x_m", "g_inherited_N_s_per_m", "g_best_scale_N_s_per_m"});
  for (Eigen::Index i = 0; i < gains.size(); ++i)
    gain_table.add_row({static_cast<double>(i),
                        result.study.actuator_positions_m[static_cast<std::size_t>(i)], gains(i),
                        search.best_scale * gains(i)});
  out.write("collocated_gains.csv", gain_table.to_string());
  io::CsvTable sweep({"scale", "J", "J_ratio_to_lqr"});
  for (std::size_t k = 0; k < search.scales.size(); ++k)
    sweep.add_row({search.scales[k], search.costs[k], search.costs[k] / result.J_lqr});
  out.write("scale_sweep.csv", sweep.to_string());
  summary["gains"] = std::vector<double>(gains.data(), gains.data() + gains.size());
  summary["J_lqr"] = result.J_lqr;
  summary["best_scale"] = {{"scale", search.best_scale},
                           {"J", search.best_cost},
                           {"J_ratio_to_lqr", search.best_cost / result.J_lqr},
                           {"evaluations", search.evaluations}};
  summary["J_ratio_to_lqr"] = result.performance.J / result.J_lqr;
}

nlohmann::json cost_summary(const studies::StudyCost& cost, const studies::LqrProblem& problem) {
  nlohmann::json entry{{"name", studies::to_string(cost)}};
  if (const auto* field = std::get_if<studies::FieldCostSpec>(&cost)) {
    entry["weights"] = {field->weights.displacement, field->weights.velocity,
                        field->weights.control};
  } else {
    entry["q"] = problem.Q(problem.Q.rows() - 1, problem.Q.rows() - 1);
    entry["r"] = problem.R(0, 0);
  }
  return entry;
}

nlohmann::json summarize(const LqrOptions& options, const studies::LqrStudySpec& spec,
                         const studies::LqrStudyResult& result) {
  const studies::BeamStudy& study = result.study;
  const studies::LqrProblem& problem = study.problem;
  const control::CareResult& lqr = result.lqr;
  nlohmann::json summary{{"study", "lqr"},
                         {"layout", studies::to_string(spec.setup.layout)},
                         {"damping", damping_text(spec.setup)},
                         {"controller", studies::to_string(spec.controller)},
                         {"boundary_condition", fem::to_string(spec.setup.boundary_condition)},
                         {"cost", cost_summary(spec.setup.cost, problem)},
                         {"elements", options.elements},
                         {"states", problem.A.rows()},
                         {"inputs", problem.B.cols()},
                         {"normalization", options.normalization},
                         {"horizon_s", options.horizon}};
  if (std::holds_alternative<studies::ModalWeightCost>(spec.setup.cost)) {
    summary["q"] = summary["cost"]["q"];
    summary["r"] = summary["cost"]["r"];
  }
  std::visit(Overloaded{[](const studies::NodalLoads&) {}, [](const studies::ControlField&) {},
                        [&](const studies::PointForces&) {
                          summary["actuators_x_m"] = study.actuator_positions_m;
                        }},
             study.layout);
  const studies::ControllerPerformance& performance = result.performance;
  summary["J"] = result.J;
  summary["J_lyapunov"] = performance.J;
  summary["closed_loop_max_real"] = performance.closed_loop_max_real;
  summary["slowest_mode_damping"] = performance.slowest_mode_damping;
  summary["slowest_mode_frequency_rad_s"] = performance.slowest_mode_frequency;
  summary["lyapunov_relative_residual"] = performance.lyapunov_relative_residual;
  summary["are"] = {{"relative_residual", lqr.relative_residual},
                    {"seconds", result.seconds.care},
                    {"method", control::to_string(lqr.method)},
                    {"iterations", lqr.iterations},
                    {"newton_steps", lqr.refinement_steps},
                    {"condition_estimate", lqr.condition_estimate},
                    {"forward_error_estimate", lqr.forward_error_estimate},
                    {"symmetry_defect", lqr.symmetry_defect},
                    {"info", to_string(lqr.info)}};
  const studies::LqrStudyTimings& seconds = result.seconds;
  summary["phase_seconds"] = {{"care", seconds.care},
                              {"performance", seconds.performance},
                              {"responses", seconds.responses},
                              {"saturated", seconds.saturated},
                              {"cross_check", seconds.cross_check},
                              {"bands", seconds.bands}};
  if (result.saturated) {
    summary["saturation"] = {
        {"limit", spec.saturation_limit},
        {"settling_time_s", optional_number(result.saturated->settling_time_s)},
        {"peak_control_effort", result.saturated->peak_control_effort},
        {"steps", result.saturated->trajectory.steps}};
  }
  const studies::ClosedLoopResponse &closed = result.closed, &open = result.open;
  summary["settling_time_s"] = optional_number(closed.settling_time_s);
  summary["peak_control_effort"] = closed.peak_control_effort;
  summary["open_loop"] = {
      {"settling_time_s", optional_number(open.settling_time_s)},
      {"energy_ratio_at_horizon", open.energy(open.energy.size() - 1) / open.energy(0)},
      {"closed_loop_max_real", result.open_loop.closed_loop_max_real}};
  summary["energy_ratio_at_horizon"] = closed.energy(closed.energy.size() - 1) / closed.energy(0);
  summary["propagation"] = {{"method", closed.trajectory.method},
                            {"eigenvector_condition", closed.trajectory.eigenvector_condition}};
  const studies::PropagationCrossCheck& check = result.cross_check;
  summary["cross_check"] = {
      {"method", check.method}, {"window_s", check.window_s},
      {"steps", check.steps},   {"max_abs_difference", check.max_abs_difference},
      {"bound", check.bound},   {"agrees", check.agrees}};
  return summary;
}

void run_lqr(const LqrOptions& options) {
  const studies::LqrStudySpec spec = make_spec(options);
  const ResourceEstimate need = resource_estimate(spec);
  const studies::LqrStudyResult result = run_study(
      "lqr", limits_of(options), need,
      [&](Progress& progress) {
        progress.step(std::string("Riccati equation, responses") +
                      (spec.saturation_limit < std::numeric_limits<double>::infinity()
                           ? " and the saturated simulation"
                           : "") +
                      " (about " + format_duration(need.seconds) + ")");
        return studies::run_lqr_study(spec);
      },
      [&](io::AtomicOutputDirectory& out, const studies::LqrStudyResult& run) {
        nlohmann::json summary = summarize(options, spec, run);
        if (run.collocated) write_collocated(out, run, summary);
        write_response(out, run);
        if (run.gain_maps.blocks) write_gain_blocks(out, *run.gain_maps.blocks);
        if (run.gain_maps.profiles) write_gain_profiles(out, run.study, *run.gain_maps.profiles);
        write_locality(out, run.gain_maps);
        if (!run.bands.empty()) summary["band_tradeoff"] = write_band_tradeoff(out, run.bands);
        return summary;
      });
  std::cout << studies::to_string(spec.setup.layout) << " layout, "
            << studies::to_string(spec.controller) << ", " << options.elements << " elements, "
            << studies::to_string(spec.setup.cost) << " cost: J = " << result.J
            << (result.collocated
                    ? " (J / J_LQR = " + std::to_string(result.performance.J / result.J_lqr) + ")"
                    : "")
            << "; settling "
            << (result.closed.settling_time_s
                    ? std::to_string(*result.closed.settling_time_s) + " s"
                    : std::string("not within the horizon"))
            << "; " << result.lqr.report() << "\n";
}

}  // namespace

void add_lqr_command(CLI::App& app, CommandRun& chosen) {
  auto options = std::make_shared<LqrOptions>();
  CLI::App* sub = app.add_subcommand("lqr",
                                     "Control studies of the finite element beam "
                                     "(paper Section 3.4): LQR with nodal, field or "
                                     "point actuators, the collocated decentralized "
                                     "controller; J, response, gain locality");
  sub->add_option("--layout", options->layout,
                  "actuators: " + names_text(alternative_names<studies::ActuatorLayout>()) +
                      " (nodal: a force and a torque at every free node; field: a control "
                      "field in the Hermite basis; point: point forces at --actuators)")
      ->capture_default_str();
  sub->add_option("--controller", options->controller,
                  "lqr (the optimal state feedback) | collocated (velocity feedback at the "
                  "point actuators, gains inherited from the LQR; needs --layout point)")
      ->capture_default_str();
  add_damping_option(sub, options->damping);
  sub->add_option("--cost", options->cost,
                  "paper (modal weights, --q, --r) | l2 (int rho A (a w^2 + b w_t^2 + c u^2)) | "
                  "energy (int a EI w_xx^2 + rho A (b w_t^2 + c u^2))")
      ->capture_default_str();
  sub->add_option("--weights", options->weights,
                  "a,b,c of --cost l2 or energy (default 1,0.01,0.01)");
  sub->add_option("--bc", options->boundary_condition,
                  "clamped-clamped | clamped-free | pinned-pinned")
      ->capture_default_str();
  sub->add_option("--elements", options->elements, "finite elements N_e")
      ->transform(decimal_integer())
      ->capture_default_str()
      ->check(CLI::Range(3, std::numeric_limits<int>::max()));
  sub->add_option("--method", options->method,
                  "CARE method: " + names_text(names_of(control::kCareMethods)))
      ->capture_default_str();
  add_real_option(sub, "--q", options->velocity_weight,
                  "velocity weight w in Q = diag(I, w I) (default: 0.01 "
                  "nodal and field, 0.1 point)");
  add_real_option(sub, "--r", options->input_weight,
                  "input weight r in R = r I (default: 0.01 nodal and field, 0.1 point)");
  CLI::Option* actuators =
      sub->add_option("--actuators", options->actuators,
                      "point force positions as fractions of L in (0, 1), e.g. 1/3,1/2,2/3")
          ->capture_default_str();
  add_real_option(sub, "--horizon", options->horizon, "simulated time, s");
  sub->add_option("--samples", options->samples, "output times of the response")
      ->transform(decimal_integer())
      ->capture_default_str()
      ->check(CLI::Range(2, 100000));
  CLI::Option* normalization =
      sub->add_option("--normalization", options->normalization,
                      "modal normalisation of x = (q_m, q_m') of --cost paper: " +
                          names_text({to_string(ModeNormalization::MassNormalized),
                                      to_string(ModeNormalization::UnitMaximum)}))
          ->capture_default_str();
  add_real_option(sub, "--saturation", options->saturation,
                  "actuator limit (N or N m): also simulate u = sat(-F x) with GSL rk8pd "
                  "over the "
                  "horizon (slow: the explicit stepper is limited by omega_max)");
  add_max_memory_option(sub, options->max_memory_gib);
  add_max_time_option(sub, options->max_time_seconds);
  add_quiet_flag(sub, options->quiet);
  sub->add_option("--out", options->out, "write the CSVs and summary.json into this folder")
      ->required();
  sub->callback([options, actuators, normalization, &chosen] {
    options->actuators_given = actuators->count() > 0;
    options->normalization_given = normalization->count() > 0;
    chosen = [options] { run_lqr(*options); };
  });
}

}  // namespace beamlqr::cli
