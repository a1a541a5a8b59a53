// beamlqr fem: the finite element beam (seed paper Sections 3.1-3.2, eqs. 33-35)
// cross-validated against the analytic spectra and modes (eqs. 7-8): frequency errors of
// every mode of the mesh, their convergence order in the element size, the MAC of the mode
// shapes and the Hermite-interpolated shapes overlaid on the analytic ones.
//
// Analytic frequencies omega_n = k_n^2 sqrt(EI / (rho A)) / L^2 with k_n from
// analytic/spectrum.hpp (clamped-clamped) and analytic/beam_spectra.hpp (the others);
// analytic mode shapes (clamped-clamped only) h_n(x / L), slopes h_n'(x / L) / L.
#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "beamlqr/analytic/beam_spectra.hpp"
#include "beamlqr/analytic/modes.hpp"
#include "beamlqr/analytic/spectrum.hpp"
#include "beamlqr/core/error.hpp"
#include "beamlqr/fem/beam_model.hpp"
#include "beamlqr/fem/convergence.hpp"
#include "beamlqr/fem/loads.hpp"
#include "beamlqr/fem/modal_model.hpp"
#include "beamlqr/io/atomic_output_directory.hpp"
#include "beamlqr/io/csv_table.hpp"
#include "beamlqr/io/number_format.hpp"
#include "cli_support.hpp"
#include "commands.hpp"

namespace beamlqr::cli {
namespace {

using fem::BoundaryCondition;

constexpr int kMacModes = 10;          // issue 4: MAC of the first 10 modes
constexpr int kOverlayModes = 4;       // mode shapes drawn in the overlay
constexpr int kOverlayPerElement = 8;  // overlay samples per element
// Convergence fit: the asymptotic range q = k h <= 1, and errors at least ten times the
// worst-case rounding level (fem::frequency_rounding_bound).
constexpr double kAsymptoticLimit = 1.0;
constexpr double kRoundingMargin = 10.0;
// The modal solve is dense O(n^3) in the 2 N_e DOFs: 2000 elements take seconds.
constexpr int kMaxElements = 2000;

struct FemOptions {
  int elements = 50;
  std::string bc = "clamped-clamped";
  std::string modes = "all";
  std::string convergence = "5,10,20,40,80,160";
  int convergence_modes = 5;
  std::string out;
};

double analytic_root(BoundaryCondition bc, int n) {
  switch (bc) {
    case BoundaryCondition::ClampedFree:
      return analytic::clamped_free_root(n);
    case BoundaryCondition::PinnedPinned:
      return analytic::pinned_pinned_root(n);
    case BoundaryCondition::ClampedClamped:
      break;
  }
  return analytic::clamped_clamped_root(n);
}

double analytic_frequency(const fem::BeamParameters& p, BoundaryCondition bc, int n) {
  const double k = analytic_root(bc, n);
  return k * k * std::sqrt(p.bending_stiffness() / p.mass_per_length()) / (p.length * p.length);
}

int parse_modes(const std::string& text) {
  if (text == "all") return -1;
  const std::vector<int> values = parse_positive_int_list(text, "fem --modes");
  require(values.size() == 1,
          "fem --modes: expected 'all' or one positive integer, got '" + text + "'");
  return values.front();
}

// The analytic clamped-clamped mode n on the free DOFs: w = h(x/L), slope h'(x/L) / L.
Eigen::VectorXd analytic_nodal_shape(const fem::BeamModel& model, int n) {
  const analytic::ClampedClampedMode mode(n);
  const double length = model.parameters().length;
  Eigen::VectorXd shape(model.free_dofs());
  for (Eigen::Index i = 0; i < shape.size(); ++i) {
    const int dof = model.free_dof_indices()[static_cast<std::size_t>(i)];
    const double x = std::min(1.0, model.node_position(dof / 2) / length);
    const analytic::ModeDerivatives d = mode.derivatives(x);
    shape(i) = dof % 2 == 0 ? d.value : d.first / length;
  }
  return shape;
}

struct ConvergenceStudy {
  io::CsvTable table{{"elements", "element_length_m", "mode", "omega_fem", "omega_analytic",
                      "relative_error", "rounding_bound", "in_fit"}};
  std::vector<double> orders;  // NaN where fewer than two meshes qualify
};

ConvergenceStudy run_convergence(const fem::BeamParameters& base, BoundaryCondition bc,
                                 const std::vector<int>& meshes, int modes) {
  ConvergenceStudy study;
  std::vector<std::vector<double>> lengths(static_cast<std::size_t>(modes));
  std::vector<std::vector<double>> errors(static_cast<std::size_t>(modes));
  for (const int elements : meshes) {
    fem::BeamParameters p = base;
    p.elements = elements;
    const fem::BeamModel model(p, bc);
    require(model.free_dofs() >= modes, "fem --convergence: " + std::to_string(elements) +
                                            " element(s) have fewer than --convergence-modes " +
                                            std::to_string(modes) + " modes");
    const fem::ModalModel modal = fem::compute_modal_model(model, {modes});
    const Eigen::VectorXd rounding = fem::frequency_rounding_bound(model, modal);
    for (int n = 1; n <= modes; ++n) {
      const double exact = analytic_frequency(p, bc, n);
      const double error = std::abs(modal.frequencies(n - 1) / exact - 1);
      const bool in_fit = analytic_root(bc, n) / elements <= kAsymptoticLimit &&
                          error >= kRoundingMargin * rounding(n - 1);
      if (in_fit) {
        lengths[static_cast<std::size_t>(n - 1)].push_back(p.element_length());
        errors[static_cast<std::size_t>(n - 1)].push_back(error);
      }
      study.table.add_row({static_cast<double>(elements), p.element_length(),
                           static_cast<double>(n), modal.frequencies(n - 1), exact, error,
                           rounding(n - 1), in_fit ? 1.0 : 0.0});
    }
  }
  for (std::size_t i = 0; i < lengths.size(); ++i) {
    const bool fittable =
        lengths[i].size() >= 2 && *std::min_element(lengths[i].begin(), lengths[i].end()) <
                                      *std::max_element(lengths[i].begin(), lengths[i].end());
    study.orders.push_back(fittable ? fem::fitted_convergence_order(lengths[i], errors[i])
                                    : std::numeric_limits<double>::quiet_NaN());
  }
  return study;
}

void run_fem(const FemOptions& options) {
  require(!options.out.empty(), "fem: --out DIR is required");
  const BoundaryCondition bc = fem::parse_boundary_condition(options.bc);
  const int modes = parse_modes(options.modes);
  const std::vector<int> meshes = parse_positive_int_list(options.convergence, "fem --convergence");
  require(options.convergence_modes >= 1, "fem --convergence-modes: must be >= 1, got " +
                                              std::to_string(options.convergence_modes));
  require(options.elements <= kMaxElements,
          "fem --elements: at most " + std::to_string(kMaxElements) + " (dense eigensolver), got " +
              std::to_string(options.elements));
  for (const int elements : meshes)
    require(elements <= kMaxElements, "fem --convergence: at most " + std::to_string(kMaxElements) +
                                          " elements, got " + std::to_string(elements));
  fem::BeamParameters parameters;
  parameters.elements = options.elements;
  const fem::BeamModel model(parameters, bc);  // validates
  const fem::ModalModel modal = fem::compute_modal_model(model, {modes});
  const Eigen::VectorXd rounding = fem::frequency_rounding_bound(model, modal);
  const Eigen::Index kept = modal.frequencies.size();

  // Frequencies of every kept mode against the analytic ones.
  io::CsvTable frequencies(
      {"mode", "omega_fem", "omega_analytic", "relative_error", "rounding_bound"});
  std::vector<double> omega_fem, omega_analytic, relative_error;
  for (int n = 1; n <= kept; ++n) {
    omega_fem.push_back(modal.frequencies(n - 1));
    omega_analytic.push_back(analytic_frequency(parameters, bc, n));
    relative_error.push_back(omega_fem.back() / omega_analytic.back() - 1);
    frequencies.add_row({static_cast<double>(n), omega_fem.back(), omega_analytic.back(),
                         relative_error.back(), rounding(n - 1)});
  }

  const ConvergenceStudy convergence =
      run_convergence(parameters, bc, meshes, options.convergence_modes);

  // Mode shapes: MAC on the nodal DOFs, overlay of the Hermite interpolant (clamped-clamped,
  // the boundary condition with analytic modes in the analytic module).
  const bool has_analytic_shapes = bc == BoundaryCondition::ClampedClamped;
  io::CsvTable mac_table({"mode", "mac"});
  std::vector<double> mac;
  const int overlay_modes = static_cast<int>(std::min<Eigen::Index>(kOverlayModes, kept));
  std::vector<std::string> overlay_header = {"x_m"};
  for (int n = 1; n <= overlay_modes; ++n) {
    overlay_header.push_back("fem_" + std::to_string(n));
    if (has_analytic_shapes) overlay_header.push_back("analytic_" + std::to_string(n));
  }
  io::CsvTable overlay(overlay_header);
  std::vector<double> positions;
  const int samples = kOverlayPerElement * parameters.elements;
  for (int i = 0; i <= samples; ++i)
    positions.push_back(i == samples ? parameters.length : parameters.length * i / samples);
  if (has_analytic_shapes) {
    for (int n = 1; n <= std::min<Eigen::Index>(kMacModes, kept); ++n) {
      mac.push_back(
          fem::modal_assurance_criterion(modal.shapes.col(n - 1), analytic_nodal_shape(model, n)));
      mac_table.add_row({static_cast<double>(n), mac.back()});
    }
  }
  std::vector<Eigen::VectorXd> overlay_columns;
  // Analytic overlay mass-normalised like the FEM shapes: h_n(x / L) / sqrt(rho A L).
  const double mass_scale = 1.0 / std::sqrt(parameters.mass_per_length() * parameters.length);
  for (int n = 1; n <= overlay_modes; ++n) {
    const Eigen::VectorXd shape = modal.shapes.col(n - 1);
    overlay_columns.push_back(fem::interpolate_deflection(model, shape, positions));
    if (!has_analytic_shapes) continue;
    const double sign = shape.dot(analytic_nodal_shape(model, n)) < 0.0 ? -1.0 : 1.0;
    const analytic::ClampedClampedMode mode(n);
    Eigen::VectorXd exact(static_cast<Eigen::Index>(positions.size()));
    for (std::size_t j = 0; j < positions.size(); ++j)
      exact(static_cast<Eigen::Index>(j)) =
          sign * mass_scale * mode.value(std::min(1.0, positions[j] / parameters.length));
    overlay_columns.push_back(exact);
  }
  for (std::size_t j = 0; j < positions.size(); ++j) {
    std::vector<io::CsvCell> row = {positions[j]};
    for (const Eigen::VectorXd& column : overlay_columns)
      row.emplace_back(column(static_cast<Eigen::Index>(j)));
    overlay.add_row(row);
  }

  io::AtomicOutputDirectory out(options.out);
  out.write("frequencies.csv", frequencies.to_string());
  out.write("convergence.csv", convergence.table.to_string());
  io::CsvTable orders({"mode", "convergence_order"});
  for (std::size_t i = 0; i < convergence.orders.size(); ++i)
    orders.add_row({static_cast<double>(i + 1), convergence.orders[i]});
  out.write("convergence_order.csv", orders.to_string());
  out.write("mode_shapes.csv", overlay.to_string());
  if (has_analytic_shapes) out.write("mac.csv", mac_table.to_string());
  write_summary(out,
                {{"study", "fem"},
                 {"units", "SI: omega in rad/s, x in m, mode shapes mass-normalised (1/sqrt(kg))"},
                 {"boundary_condition", fem::to_string(bc)},
                 {"elements", parameters.elements},
                 {"parameters",
                  {{"length", parameters.length},
                   {"width", parameters.width},
                   {"thickness", parameters.thickness},
                   {"density", parameters.density},
                   {"youngs_modulus", parameters.youngs_modulus},
                   {"damping_ratio", parameters.damping_ratio}}},
                 {"omega_fem", omega_fem},
                 {"omega_analytic", omega_analytic},
                 {"relative_error", relative_error},
                 {"convergence_elements", meshes},
                 {"convergence_order", convergence.orders},
                 {"mac", mac}});
  out.commit();

  std::cout << "fem: " << fem::to_string(bc) << ", " << parameters.elements << " elements, " << kept
            << " modes\n"
            << "omega_1 = " << io::format_double(omega_fem.front()) << " rad/s (analytic "
            << io::format_double(omega_analytic.front()) << ", relative error "
            << io::format_double(relative_error.front()) << ")\n";
  for (std::size_t i = 0; i < convergence.orders.size(); ++i)
    std::cout << "convergence order, mode " << i + 1 << ": "
              << io::format_double(convergence.orders[i]) << "\n";
  if (!mac.empty())
    std::cout << "min MAC, first " << mac.size()
              << " modes: " << io::format_double(*std::min_element(mac.begin(), mac.end())) << "\n";
}

}  // namespace

void add_fem_command(CLI::App& app) {
  auto options = std::make_shared<FemOptions>();
  CLI::App* sub = app.add_subcommand(
      "fem", "Finite element beam (paper eqs. 33-35) cross-validated against the analytic one");
  sub->add_option("--elements", options->elements, "number of elements N_e (default 50)");
  sub->add_option("--bc", options->bc,
                  "boundary condition: clamped-clamped (default), clamped-free, pinned-pinned");
  sub->add_option("--modes", options->modes, "modes kept: 'all' (default) or a count");
  sub->add_option("--convergence", options->convergence,
                  "element counts of the convergence study (default 5,10,20,40,80,160)");
  sub->add_option("--convergence-modes", options->convergence_modes,
                  "modes whose convergence order is fitted (default 5)");
  sub->add_option("--out", options->out,
                  "write frequencies.csv, convergence.csv, convergence_order.csv, mac.csv "
                  "(clamped-clamped), mode_shapes.csv and summary.json into this folder")
      ->required();
  sub->callback([options] { run_fem(*options); });
}

}  // namespace beamlqr::cli
