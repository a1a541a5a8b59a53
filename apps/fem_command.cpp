// beamlqr fem: the finite element beam (seed paper Sections 3.1-3.2, eqs. 33-35)
// cross-validated against the analytic spectra and modes (eqs. 7-8), the study of
// studies/fem_validation_study.hpp. This file parses the options into a FemValidationSpec,
// runs it and writes the result.
#include <algorithm>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "beamlqr/core/error.hpp"
#include "beamlqr/io/atomic_output_directory.hpp"
#include "beamlqr/io/csv_table.hpp"
#include "beamlqr/io/number_format.hpp"
#include "beamlqr/studies/fem_validation_study.hpp"
#include "cli_support.hpp"
#include "commands.hpp"
#include "memory_estimate.hpp"
#include "progress.hpp"
#include "study_run.hpp"
#include "time_estimate.hpp"

namespace beamlqr::cli {
namespace {

struct FemOptions {
  int elements = 50;
  std::string bc = "clamped-clamped";
  std::string modes = "all";
  std::string convergence = "5,10,20,40,80,160";
  int convergence_modes = 5;
  double max_memory_gib = kDefaultMaxMemoryGib;
  double max_time_seconds = kDefaultMaxTimeSeconds;
  bool quiet = false;
  std::string out;
};

int parse_modes(const std::string& text) {
  if (text == "all") return -1;
  const std::vector<int> values = parse_positive_int_list(text, "fem --modes");
  require(values.size() == 1,
          "fem --modes: expected 'all' or one positive integer, got '" + text + "'");
  return values.front();
}

studies::FemValidationSpec make_spec(const FemOptions& options) {
  studies::FemValidationSpec spec;
  spec.parameters.elements = options.elements;
  spec.boundary_condition = fem::parse_boundary_condition(options.bc);
  spec.modes = parse_modes(options.modes);
  spec.convergence_elements = parse_positive_int_list(options.convergence, "fem --convergence");
  spec.convergence_modes = options.convergence_modes;
  return spec;
}

// Bytes at the peak: the dense modal solve of the main mesh (stiffness, its Cholesky factor,
// the reduced mass, the eigensolver's vectors and workspace, the kept shapes; 2 (N_e + 1)
// DOFs at most), alive while the largest convergence mesh is solved, and the tables.
double memory_estimate(const studies::FemValidationSpec& spec) {
  constexpr double kDenseMatrices = 6.0;
  const auto dofs = [](int elements) { return 2.0 * (elements + 1.0); };
  const int elements = spec.parameters.elements;
  const int largest =
      *std::max_element(spec.convergence_elements.begin(), spec.convergence_elements.end());
  const double overlay_rows = studies::kFemOverlaySamplesPerElement * (elements + 1.0);
  const double overlay_columns = 1.0 + 2.0 * studies::kFemOverlayModes;
  return dense_matrices_bytes(kDenseMatrices, dofs(elements)) +
         dense_matrices_bytes(kDenseMatrices, dofs(largest)) +
         csv_table_bytes(dofs(elements), 5.0) +
         (sizeof(double) * overlay_rows + csv_table_bytes(overlay_rows, 1.0)) * overlay_columns;
}

// Seconds on one core: the dense modal solves of the main mesh and of every convergence mesh.
double time_estimate(const studies::FemValidationSpec& spec) {
  double seconds = dense_modal_solve_seconds(spec.parameters.elements);
  for (const int elements : spec.convergence_elements)
    seconds += dense_modal_solve_seconds(elements);
  return seconds;
}

std::vector<double> to_vector(const Eigen::VectorXd& values) {
  return {values.data(), values.data() + values.size()};
}

// Stages the frequency, convergence, shape and MAC tables and returns the summary.
nlohmann::json write_result(io::AtomicOutputDirectory& out,
                            const studies::FemValidationResult& result) {
  const studies::FemValidationSpec& spec = result.spec;
  const fem::BeamParameters& parameters = spec.parameters;
  const char* bc_name = fem::to_string(spec.boundary_condition);

  io::CsvTable frequencies(
      {"mode", "omega_fem", "omega_analytic", "relative_error", "rounding_bound"});
  for (Eigen::Index i = 0; i < result.omega_fem.size(); ++i)
    frequencies.add_row({static_cast<double>(i + 1), result.omega_fem(i), result.omega_analytic(i),
                         result.relative_error(i), result.rounding_bound(i)});
  io::CsvTable convergence({"elements", "element_length_m", "mode", "omega_fem", "omega_analytic",
                            "relative_error", "rounding_bound", "in_fit"});
  for (const studies::FemConvergenceSample& s : result.convergence)
    convergence.add_row({static_cast<double>(s.elements), s.element_length_m,
                         static_cast<double>(s.mode), s.omega_fem, s.omega_analytic,
                         s.relative_error, s.rounding_bound, s.in_fit ? 1.0 : 0.0});
  io::CsvTable orders({"mode", "convergence_order"});
  for (Eigen::Index i = 0; i < result.convergence_order.size(); ++i)
    orders.add_row({static_cast<double>(i + 1), result.convergence_order(i)});
  io::CsvTable mac_table({"mode", "mac"});
  for (Eigen::Index i = 0; i < result.mac.size(); ++i)
    mac_table.add_row({static_cast<double>(i + 1), result.mac(i)});
  // mode_shapes.csv: x, then per mode the FEM shape and (clamped-clamped) the analytic one.
  std::vector<std::string> overlay_header = {"x_m"};
  for (Eigen::Index i = 0; i < result.overlay_fem.cols(); ++i) {
    overlay_header.push_back("fem_" + std::to_string(i + 1));
    if (result.has_analytic_shapes()) overlay_header.push_back("analytic_" + std::to_string(i + 1));
  }
  io::CsvTable overlay(overlay_header);
  for (Eigen::Index j = 0; j < result.overlay_positions_m.size(); ++j) {
    std::vector<io::CsvCell> row = {result.overlay_positions_m(j)};
    for (Eigen::Index i = 0; i < result.overlay_fem.cols(); ++i) {
      row.emplace_back(result.overlay_fem(j, i));
      if (result.has_analytic_shapes()) row.emplace_back(result.overlay_analytic(j, i));
    }
    overlay.add_row(row);
  }

  out.write("frequencies.csv", frequencies.to_string());
  out.write("convergence.csv", convergence.to_string());
  out.write("convergence_order.csv", orders.to_string());
  out.write("mode_shapes.csv", overlay.to_string());
  if (result.has_analytic_shapes()) out.write("mac.csv", mac_table.to_string());
  return nlohmann::json(
      {{"study", "fem"},
       {"units", "SI: omega in rad/s, x in m, mode shapes mass-normalised (1/sqrt(kg))"},
       {"boundary_condition", bc_name},
       {"elements", parameters.elements},
       {"parameters",
        {{"length", parameters.length},
         {"width", parameters.width},
         {"thickness", parameters.thickness},
         {"density", parameters.density},
         {"youngs_modulus", parameters.youngs_modulus},
         {"damping_ratio", parameters.damping_ratio}}},
       {"omega_fem", to_vector(result.omega_fem)},
       {"omega_analytic", to_vector(result.omega_analytic)},
       {"relative_error", to_vector(result.relative_error)},
       {"convergence_elements", spec.convergence_elements},
       {"convergence_order", to_vector(result.convergence_order)},
       {"mac", to_vector(result.mac)}});
}

void run_fem(const FemOptions& options) {
  require(!options.out.empty(), "fem: --out DIR is required");
  const studies::FemValidationSpec requested = make_spec(options);
  // The estimate first: a mesh far too large is refused with what it would need, before the
  // spec's own checks (the dense solve's cap) could refuse it without.
  const ResourceEstimate need{memory_estimate(requested), time_estimate(requested)};
  require_memory(need.memory_bytes, options.max_memory_gib, "fem");
  requested.validate();
  const studies::FemValidationResult result = run_study(
      "fem", limits_of(options), need,
      [&](Progress& progress) {
        progress.step("modal solves of " +
                      std::to_string(requested.convergence_elements.size() + 1) +
                      " meshes (about " + format_duration(need.seconds) + ")");
        return studies::run_fem_validation_study(requested);
      },
      &write_result);
  const fem::BeamParameters& parameters = result.spec.parameters;
  const char* bc_name = fem::to_string(result.spec.boundary_condition);
  std::cout << "fem: " << bc_name << ", " << parameters.elements << " elements, "
            << result.omega_fem.size() << " modes\n"
            << "omega_1 = " << io::format_double(result.omega_fem(0)) << " rad/s (analytic "
            << io::format_double(result.omega_analytic(0)) << ", relative error "
            << io::format_double(result.relative_error(0)) << ")\n";
  for (Eigen::Index i = 0; i < result.convergence_order.size(); ++i)
    std::cout << "convergence order, mode " << i + 1 << ": "
              << io::format_double(result.convergence_order(i)) << "\n";
  if (result.mac.size() > 0)
    std::cout << "min MAC, first " << result.mac.size()
              << " modes: " << io::format_double(result.mac.minCoeff()) << "\n";
}

}  // namespace

void add_fem_command(CLI::App& app, CommandRun& chosen) {
  auto options = std::make_shared<FemOptions>();
  CLI::App* sub = app.add_subcommand(
      "fem", "Finite element beam (paper eqs. 33-35) cross-validated against the analytic one");
  sub->add_option("--elements", options->elements, "number of elements N_e (default 50)")
      ->transform(decimal_integer());
  sub->add_option("--bc", options->bc,
                  "boundary condition: clamped-clamped (default), clamped-free, pinned-pinned");
  sub->add_option("--modes", options->modes, "modes kept: 'all' (default) or a count");
  sub->add_option("--convergence", options->convergence,
                  "element counts of the convergence study (default 5,10,20,40,80,160)");
  sub->add_option("--convergence-modes", options->convergence_modes,
                  "modes whose convergence order is fitted (default 5)")
      ->transform(decimal_integer());
  add_max_memory_option(sub, options->max_memory_gib);
  add_max_time_option(sub, options->max_time_seconds);
  add_quiet_flag(sub, options->quiet);
  sub->add_option("--out", options->out,
                  "write frequencies.csv, convergence.csv, convergence_order.csv, mac.csv "
                  "(clamped-clamped), mode_shapes.csv and summary.json into this folder")
      ->required();
  sub->callback([options, &chosen] { chosen = [options] { run_fem(*options); }; });
}

}  // namespace beamlqr::cli
