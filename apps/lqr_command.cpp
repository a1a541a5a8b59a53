// beamlqr lqr: the control studies of the seed paper's Section 3.4 on the
// finite element beam.
//   distributed  3.4.1: a force and a torque at every free node, Q = diag(I,
//   0.01 I), R = 0.01 I point        3.4.2: point forces at 1/3, 1/2, 2/3 L, Q
//   = diag(I, 0.1 I), R = 0.1 I collocated   3.4.3: u_i = -g_i dw/dt(x_i) at
//   the point actuators, g_i inherited from the
//                point LQR's nodal velocity gains (eq. 44), plus the best
//                single gain scale.
// For each: the stabilizing Riccati solution and its diagnostics, J (Lyapunov;
// x0^T P x0 for LQR), closed-loop poles, the exact closed- and open-loop
// response (energy, nodal deflection, control effort, 1% energy settling time),
// a GSL rk8pd cross-check over a short window, optional saturated actuators
// (GSL), the nodal gain maps and their locality, and the banded-gain trade-off
// J(k) / J_LQR. The set-up is studies::make_beam_study.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "beamlqr/analysis/gain_locality.hpp"
#include "beamlqr/control/care.hpp"
#include "beamlqr/control/lqr.hpp"
#include "beamlqr/core/error.hpp"
#include "beamlqr/io/atomic_output_directory.hpp"
#include "beamlqr/io/csv_table.hpp"
#include "beamlqr/studies/beam_study.hpp"
#include "beamlqr/studies/closed_loop_study.hpp"
#include "beamlqr/studies/collocated_controller.hpp"
#include "beamlqr/studies/lqr_scenario.hpp"
#include "beamlqr/studies/nodal_gains.hpp"
#include "cli_support.hpp"
#include "commands.hpp"

namespace beamlqr::cli {
namespace {

// Dense O(n^3) in the 4 N_e states: 400 elements take tens of seconds.
constexpr int kMaxElements = 400;
// Nodal deflection of every node over the first kDeflectionWindow seconds at
// kDeflectionWindowSamples times (a 50 us step: ~60 samples per period of mode 15,
// the fastest the initial condition excites, 2.96 ms at 50 elements); over the
// whole horizon, the envelope over the nodes at every sample. A plot of every node
// at a step coarser than the periods would show aliasing, not the beam.
constexpr double kDeflectionWindow = 0.05;
constexpr int kDeflectionWindowSamples = 1001;
// GSL rk8pd cross-check window and its per-step tolerances (sim::OdeOptions):
// the explicit stepper is limited by omega_max h, so the window is short.
constexpr double kCrossCheckWindow = 0.02;
constexpr int kCrossCheckSamples = 21;
constexpr double kCrossCheckAbsolute = 1e-14;
constexpr double kCrossCheckRelative = 1e-11;
// Collocated gain scale sweep: log grid, then golden section
// (studies::gain_scale_search).
constexpr double kMinScale = 0.01;
constexpr double kMaxScale = 100.0;
constexpr int kScaleGrid = 41;
// Inputs written one column each to control.csv (the distributed case has
// ~100).
constexpr Eigen::Index kMaxInputColumns = 10;

struct LqrOptions {
  std::string scenario = "distributed";
  int elements = 50;
  std::string method = "schur";
  std::optional<double> velocity_weight;  // empty: the scenario's
  std::optional<double> input_weight;
  std::string actuators = "1/3,1/2,2/3";
  double horizon = 2.0;
  int samples = 2001;
  std::string normalization = "mass";
  double saturation = std::numeric_limits<double>::infinity();
  std::string out;
};

control::CareMethod parse_method(const std::string &text) {
  if (text == "schur") return control::CareMethod::Schur;
  if (text == "sign-function") return control::CareMethod::SignFunction;
  if (text == "doubling") return control::CareMethod::Doubling;
  throw std::invalid_argument("lqr: unknown --method '" + text +
                              "' (expected 'schur', 'sign-function' or 'doubling')");
}

fem::ModeNormalization parse_normalization(const std::string &text) {
  if (text == "mass") return fem::ModeNormalization::MassNormalized;
  if (text == "unit-max") return fem::ModeNormalization::UnitMaximum;
  throw std::invalid_argument("lqr: unknown --normalization '" + text +
                              "' (expected 'mass' or 'unit-max')");
}

nlohmann::json optional_number(const std::optional<double> &value) {
  return value ? nlohmann::json(*value) : nlohmann::json(nullptr);
}

// Locality metrics of one gain matrix: one row of locality.csv, its distance
// profile rows.
void add_locality(const std::string &name, const analysis::GainLocality &locality,
                  io::CsvTable &metrics, io::CsvTable &profile) {
  double rate = std::numeric_limits<double>::quiet_NaN(), rms = rate;
  try {
    const analysis::DecayFit fit = locality.fit_decay();
    rate = fit.rate;
    rms = fit.rms_log_residual;
  } catch (const NumericalError &) {
    // fewer than two bins above the noise floor: no decay to fit (NaN in the
    // table)
  }
  std::vector<io::CsvCell> row{name, rate, rms};
  for (const analysis::BandFraction &fraction : locality.band_fractions()) {
    row.emplace_back(fraction.minimum);
    row.emplace_back(fraction.mean);
  }
  row.emplace_back(locality.bandwidth(0.99));
  metrics.add_row(std::move(row));
  for (const analysis::DistanceBin &bin : locality.distance_profile()) {
    if (bin.entries == 0) continue;
    profile.add_row({name, static_cast<double>(bin.distance), bin.mean_abs, bin.max_abs});
  }
}

io::CsvTable locality_table() {
  return io::CsvTable({"gain", "decay_rate_per_node", "decay_rms_log_residual", "fraction_0_min",
                       "fraction_0_mean", "fraction_1_min", "fraction_1_mean", "fraction_2_min",
                       "fraction_2_mean", "fraction_5_min", "fraction_5_mean",
                       "bandwidth_99_nodes"});
}

io::CsvTable distance_table() {
  return io::CsvTable({"gain", "distance_nodes", "mean_abs", "max_abs"});
}

// Time histories: energy and control effort at every sample, the deflection
// envelope over the nodes at every sample, every node's deflection in the window.
void write_response(io::AtomicOutputDirectory &out, const studies::BeamStudy &study,
                    const studies::ClosedLoopResponse &closed,
                    const studies::ClosedLoopResponse &open,
                    const studies::ClosedLoopResponse &closed_window,
                    const studies::ClosedLoopResponse &open_window,
                    const std::optional<studies::ClosedLoopResponse> &saturated) {
  const Eigen::VectorXd &times = closed.trajectory.times;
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

  const int elements = study.model.parameters().elements;
  io::CsvTable envelope({"t_s", "open_min_m", "open_max_m", "open_mid_m", "closed_min_m",
                         "closed_max_m", "closed_mid_m"});
  for (Eigen::Index k = 0; k < times.size(); ++k) {
    std::vector<io::CsvCell> row{times(k)};
    for (const auto *response : {&open, &closed}) {
      const auto column = response->deflection.col(k);
      row.insert(row.end(), {column.minCoeff(), column.maxCoeff(), column(elements / 2)});
    }
    envelope.add_row(std::move(row));
  }
  out.write("deflection_envelope.csv", envelope.to_string());

  std::vector<std::string> header{"t_s"};
  for (int node = 0; node <= elements; ++node) header.push_back("w_" + std::to_string(node) + "_m");
  auto deflection_csv = [&](const studies::ClosedLoopResponse &response) {
    io::CsvTable table(header);
    for (Eigen::Index k = 0; k < response.trajectory.times.size(); ++k) {
      std::vector<io::CsvCell> row{response.trajectory.times(k)};
      for (int node = 0; node <= elements; ++node) row.emplace_back(response.deflection(node, k));
      table.add_row(std::move(row));
    }
    return table.to_string();
  };
  out.write("deflection_closed.csv", deflection_csv(closed_window));
  out.write("deflection_open.csv", deflection_csv(open_window));
  io::CsvTable nodes({"node", "x_m"});
  for (int node = 0; node <= elements; ++node)
    nodes.add_row({static_cast<double>(node), study.model.node_position(node)});
  out.write("nodes.csv", nodes.to_string());
}

// The eight distributed gain blocks (long format) with their locality.
void write_distributed_gains(io::AtomicOutputDirectory &out, const studies::BeamStudy &study,
                             const studies::NodalGains &nodal) {
  const studies::DistributedGainBlocks blocks =
      studies::distributed_gain_blocks(nodal, study.model);
  const std::vector<std::pair<std::string, const Eigen::MatrixXd *>> named{
      {"f_1z", &blocks.f_1z},
      {"f_2z", &blocks.f_2z},
      {"f_1theta", &blocks.f_1theta},
      {"f_2theta", &blocks.f_2theta},
      {"tau_1z", &blocks.tau_1z},
      {"tau_2z", &blocks.tau_2z},
      {"tau_1theta", &blocks.tau_1theta},
      {"tau_2theta", &blocks.tau_2theta}};
  std::vector<std::string> header{"actuator_node", "sensor_node"};
  for (const auto &[name, block] : named) header.push_back(name);
  io::CsvTable maps(header);
  const Eigen::Index n = blocks.nodes.size();
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = 0; j < n; ++j) {
      std::vector<io::CsvCell> row{static_cast<double>(blocks.nodes(i)),
                                   static_cast<double>(blocks.nodes(j))};
      for (const auto &[name, block] : named) row.emplace_back((*block)(i, j));
      maps.add_row(std::move(row));
    }
  }
  out.write("gain_blocks.csv", maps.to_string());
  io::CsvTable metrics = locality_table(), profile = distance_table();
  const Eigen::VectorXd positions = blocks.nodes.cast<double>();
  for (const auto &[name, block] : named)
    add_locality(name, analysis::GainLocality(*block, positions, positions), metrics, profile);
  out.write("locality.csv", metrics.to_string());
  out.write("distance_profile.csv", profile.to_string());
}

// f_1z, f_2z along the beam for each point actuator, with their locality.
void write_point_gains(io::AtomicOutputDirectory &out, const studies::BeamStudy &study,
                       const studies::NodalGains &nodal) {
  const studies::DeflectionGainProfiles profiles =
      studies::deflection_gain_profiles(nodal, study.model);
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
  const double spacing = study.model.parameters().element_length();
  Eigen::VectorXd rows(static_cast<Eigen::Index>(study.actuator_positions_m.size()));
  for (Eigen::Index i = 0; i < rows.size(); ++i)
    rows(i) = study.actuator_positions_m[static_cast<std::size_t>(i)] / spacing;
  const Eigen::VectorXd columns = profiles.nodes.cast<double>();
  io::CsvTable metrics = locality_table(), profile = distance_table();
  add_locality("f_1z", analysis::GainLocality(profiles.displacement, rows, columns), metrics,
               profile);
  add_locality("f_2z", analysis::GainLocality(profiles.velocity, rows, columns), metrics, profile);
  out.write("locality.csv", metrics.to_string());
  out.write("distance_profile.csv", profile.to_string());
}

// k = 0, 1, 2, 4, 8, ... and the full width N_e.
std::vector<int> band_half_widths(int elements) {
  std::vector<int> widths{0};
  for (int k = 1; k < elements; k *= 2) widths.push_back(k);
  widths.push_back(elements);
  return widths;
}

nlohmann::json write_band_tradeoff(io::AtomicOutputDirectory &out, const studies::BeamStudy &study,
                                   const Eigen::MatrixXd &gain, double J_lqr) {
  const std::vector<studies::BandedGainResult> results = studies::band_tradeoff(
      study, gain, J_lqr, band_half_widths(study.model.parameters().elements));
  io::CsvTable table({"half_width_nodes", "stabilizing", "J", "J_ratio_to_lqr",
                      "closed_loop_max_real", "kept_abs_fraction",
                      "displacement_banded_max_real", "velocity_banded_max_real"});
  nlohmann::json rows = nlohmann::json::array();
  for (const studies::BandedGainResult &result : results) {
    const bool stable = result.performance.stabilizing;
    const double nan = std::numeric_limits<double>::quiet_NaN();
    table.add_row({static_cast<double>(result.half_width), stable ? 1.0 : 0.0,
                   stable ? result.performance.J : nan, stable ? result.cost_ratio : nan,
                   result.performance.closed_loop_max_real, result.kept_fraction,
                   result.displacement_banded_max_real, result.velocity_banded_max_real});
    rows.push_back(
        {{"half_width", result.half_width},
         {"stabilizing", stable},
         {"J_ratio_to_lqr", stable ? nlohmann::json(result.cost_ratio) : nlohmann::json(nullptr)},
         {"closed_loop_max_real", result.performance.closed_loop_max_real},
         {"displacement_banded_max_real", result.displacement_banded_max_real},
         {"velocity_banded_max_real", result.velocity_banded_max_real}});
  }
  out.write("band_tradeoff.csv", table.to_string());
  return rows;
}

void run_lqr(const LqrOptions &options) {
  // Everything the user typed is checked before any file is staged.
  const bool collocated = options.scenario == "collocated";
  require(collocated || options.scenario == "distributed" || options.scenario == "point",
          "lqr: unknown --scenario '" + options.scenario +
              "' (expected 'distributed', 'point' or 'collocated')");
  studies::BeamStudyOptions study_options;
  study_options.scenario =
      collocated ? studies::LqrScenario::Point : studies::parse_lqr_scenario(options.scenario);
  study_options.parameters.elements = options.elements;
  for (const auto &[weight, name] :
       {std::pair{options.velocity_weight, "--q"}, std::pair{options.input_weight, "--r"}}) {
    require(!weight || (std::isfinite(*weight) && *weight > 0.0),
            std::string("lqr: ") + name + " must be a positive number, got " +
                std::to_string(weight.value_or(0.0)));
  }
  study_options.velocity_weight = options.velocity_weight;
  study_options.input_weight = options.input_weight;
  study_options.actuator_fractions = parse_number_list(options.actuators, "lqr --actuators");
  study_options.normalization = parse_normalization(options.normalization);
  require(std::isfinite(options.horizon) && options.horizon > 0.0,
          "lqr: --horizon must be positive, got " + std::to_string(options.horizon));
  require(options.saturation > 0.0,
          "lqr: --saturation must be positive, got " + std::to_string(options.saturation));
  control::CareOptions care_options;
  care_options.method = parse_method(options.method);
  const studies::BeamStudy study = studies::make_beam_study(study_options);
  const studies::LqrProblem &problem = study.problem;

  io::AtomicOutputDirectory out(options.out);
  const auto start = std::chrono::steady_clock::now();
  const control::CareResult lqr =
      control::lqr(problem.A, problem.B, problem.Q, problem.R, care_options);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const double J_lqr = problem.x0.dot(lqr.P * problem.x0);
  const studies::NodalGains nodal = studies::nodal_gains(lqr.gain, study.modal, study.model.mass());

  nlohmann::json summary{{"study", "lqr"},
                         {"scenario", options.scenario},
                         {"elements", options.elements},
                         {"states", problem.A.rows()},
                         {"inputs", problem.B.cols()},
                         {"normalization", options.normalization},
                         {"q", problem.Q(problem.Q.rows() - 1, problem.Q.rows() - 1)},
                         {"r", problem.R(0, 0)},
                         {"horizon_s", options.horizon}};
  if (!study.actuator_positions_m.empty()) summary["actuators_x_m"] = study.actuator_positions_m;

  Eigen::MatrixXd gain = lqr.gain;
  if (collocated) {
    const Eigen::VectorXd gains =
        studies::inherited_collocated_gains(nodal.velocity, study.nodal_input);
    gain = studies::collocated_modal_gain(gains, study.nodal_input, study.modal);
    const studies::GainScaleSearch search =
        studies::gain_scale_search(problem.A, problem.B, problem.Q, problem.R, gain, problem.x0,
                                   kMinScale, kMaxScale, kScaleGrid);
    io::CsvTable gain_table({"actuator", "x_m", "g_inherited_N_s_per_m", "g_best_scale_N_s_per_m"});
    for (Eigen::Index i = 0; i < gains.size(); ++i)
      gain_table.add_row({static_cast<double>(i),
                          study.actuator_positions_m[static_cast<std::size_t>(i)], gains(i),
                          search.best_scale * gains(i)});
    out.write("collocated_gains.csv", gain_table.to_string());
    io::CsvTable sweep({"scale", "J", "J_ratio_to_lqr"});
    for (std::size_t k = 0; k < search.scales.size(); ++k)
      sweep.add_row({search.scales[k], search.costs[k], search.costs[k] / J_lqr});
    out.write("scale_sweep.csv", sweep.to_string());
    summary["gains"] = std::vector<double>(gains.data(), gains.data() + gains.size());
    summary["J_lqr"] = J_lqr;
    summary["best_scale"] = {{"scale", search.best_scale},
                             {"J", search.best_cost},
                             {"J_ratio_to_lqr", search.best_cost / J_lqr},
                             {"evaluations", search.evaluations}};
  }

  const studies::ControllerPerformance performance = studies::controller_performance(problem, gain);
  require(performance.stabilizing || !collocated, "lqr: the collocated loop is not stable");
  const double J = collocated ? performance.J : J_lqr;
  if (collocated) summary["J_ratio_to_lqr"] = performance.J / J_lqr;
  summary["J"] = J;
  summary["J_lyapunov"] = performance.J;
  summary["closed_loop_max_real"] = performance.closed_loop_max_real;
  summary["slowest_mode_damping"] = performance.slowest_mode_damping;
  summary["slowest_mode_frequency_rad_s"] = performance.slowest_mode_frequency;
  summary["lyapunov_relative_residual"] = performance.lyapunov_relative_residual;
  summary["are"] = {{"relative_residual", lqr.relative_residual},
                    {"seconds", seconds},
                    {"method", control::to_string(lqr.method)},
                    {"iterations", lqr.iterations},
                    {"newton_steps", lqr.refinement_steps},
                    {"condition_estimate", lqr.condition_estimate},
                    {"forward_error_estimate", lqr.forward_error_estimate},
                    {"symmetry_defect", lqr.symmetry_defect},
                    {"info", to_string(lqr.info)}};

  // Response: exact closed and open loop; GSL cross-check; saturated actuators.
  studies::ResponseOptions response_options;
  response_options.horizon_s = options.horizon;
  response_options.samples = options.samples;
  const studies::ClosedLoopResponse closed =
      studies::simulate_linear_response(study, gain, response_options);
  const Eigen::MatrixXd no_gain = Eigen::MatrixXd::Zero(gain.rows(), gain.cols());
  const studies::ClosedLoopResponse open =
      studies::simulate_linear_response(study, no_gain, response_options);
  studies::ResponseOptions window_options = response_options;
  window_options.horizon_s = std::min(kDeflectionWindow, options.horizon);
  window_options.samples = kDeflectionWindowSamples;
  const studies::ClosedLoopResponse closed_window =
      studies::simulate_linear_response(study, gain, window_options);
  const studies::ClosedLoopResponse open_window =
      studies::simulate_linear_response(study, no_gain, window_options);
  std::optional<studies::ClosedLoopResponse> saturated;
  if (std::isfinite(options.saturation)) {
    saturated = studies::simulate_ode_response(study, gain, response_options, options.saturation);
    summary["saturation"] = {{"limit", options.saturation},
                             {"settling_time_s", optional_number(saturated->settling_time_s)},
                             {"peak_control_effort", saturated->peak_control_effort},
                             {"steps", saturated->trajectory.steps}};
  }
  summary["settling_time_s"] = optional_number(closed.settling_time_s);
  summary["peak_control_effort"] = closed.peak_control_effort;
  summary["open_loop"] = {
      {"settling_time_s", optional_number(open.settling_time_s)},
      {"energy_ratio_at_horizon", open.energy(open.energy.size() - 1) / open.energy(0)},
      {"closed_loop_max_real",
       studies::controller_performance(problem, no_gain).closed_loop_max_real}};
  summary["energy_ratio_at_horizon"] = closed.energy(closed.energy.size() - 1) / closed.energy(0);
  summary["propagation"] = {{"method", closed.trajectory.method},
                            {"eigenvector_condition", closed.trajectory.eigenvector_condition}};

  studies::ResponseOptions window;
  window.horizon_s = std::min(kCrossCheckWindow, options.horizon);
  window.samples = kCrossCheckSamples;
  const studies::ClosedLoopResponse exact_window =
      studies::simulate_linear_response(study, gain, window);
  const studies::ClosedLoopResponse ode_window =
      studies::simulate_ode_response(study, gain, window, std::numeric_limits<double>::infinity(),
                                     kCrossCheckAbsolute, kCrossCheckRelative);
  // Global error <= steps * (local tolerance) * sup ||e^{A_cl t}||, the last
  // bounded by the eigenvector condition of the balanced closed loop (as in the
  // studies tests).
  const double difference =
      (ode_window.trajectory.states - exact_window.trajectory.states).cwiseAbs().maxCoeff();
  const double bound =
      static_cast<double>(ode_window.trajectory.steps) *
      (kCrossCheckAbsolute +
       kCrossCheckRelative * exact_window.trajectory.states.cwiseAbs().maxCoeff()) *
      exact_window.trajectory.eigenvector_condition;
  summary["cross_check"] = {{"method", ode_window.trajectory.method},
                            {"window_s", window.horizon_s},
                            {"steps", ode_window.trajectory.steps},
                            {"max_abs_difference", difference},
                            {"bound", bound},
                            {"agrees", difference <= bound}};

  write_response(out, study, closed, open, closed_window, open_window, saturated);
  if (study_options.scenario == studies::LqrScenario::Distributed) {
    write_distributed_gains(out, study, nodal);
  } else {
    write_point_gains(out, study, nodal);
  }
  if (!collocated) summary["band_tradeoff"] = write_band_tradeoff(out, study, lqr.gain, J_lqr);
  write_summary(out, summary);
  out.commit();
  std::cout << options.scenario << ", " << options.elements << " elements: J = " << J
            << (collocated ? " (J / J_LQR = " + std::to_string(performance.J / J_lqr) + ")" : "")
            << "; settling "
            << (closed.settling_time_s ? std::to_string(*closed.settling_time_s) + " s"
                                       : std::string("not within the horizon"))
            << "; " << lqr.report() << "\n";
}

}  // namespace

void add_lqr_command(CLI::App &app) {
  auto options = std::make_shared<LqrOptions>();
  CLI::App *sub = app.add_subcommand("lqr",
                                     "Control studies of the finite element beam "
                                     "(paper Section 3.4): LQR with distributed or "
                                     "point actuators, the collocated decentralized "
                                     "controller; J, response, gain locality");
  sub->add_option("--scenario", options->scenario,
                  "distributed | point | collocated (velocity feedback at the "
                  "point actuators)")
      ->capture_default_str();
  sub->add_option("--elements", options->elements, "finite elements N_e")
      ->capture_default_str()
      ->check(CLI::Range(3, kMaxElements));
  sub->add_option("--method", options->method, "CARE method: schur | sign-function | doubling")
      ->capture_default_str();
  sub->add_option("--q", options->velocity_weight,
                  "velocity weight w in Q = diag(I, w I) (default: 0.01 "
                  "distributed, 0.1 point)");
  sub->add_option("--r", options->input_weight,
                  "input weight r in R = r I (default: 0.01 distributed, 0.1 point)");
  sub->add_option("--actuators", options->actuators,
                  "point force positions as fractions of L in (0, 1), e.g. 1/3,1/2,2/3")
      ->capture_default_str();
  sub->add_option("--horizon", options->horizon, "simulated time, s")->capture_default_str();
  sub->add_option("--samples", options->samples, "output times of the response")
      ->capture_default_str()
      ->check(CLI::Range(2, 100000));
  sub->add_option("--normalization", options->normalization,
                  "modal normalisation of x = (q_m, q_m'): mass | unit-max")
      ->capture_default_str();
  sub->add_option("--saturation", options->saturation,
                  "actuator limit (N or N m): also simulate u = sat(-F x) with GSL rk8pd "
                  "over the "
                  "horizon (slow: the explicit stepper is limited by omega_max)");
  sub->add_option("--out", options->out, "write the CSVs and summary.json into this folder")
      ->required();
  sub->callback([options] { run_lqr(*options); });
}

}  // namespace beamlqr::cli
