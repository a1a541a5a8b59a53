#include "beamlqr/studies/fem_validation_study.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "beamlqr/analytic/beam_spectra.hpp"
#include "beamlqr/analytic/modes.hpp"
#include "beamlqr/analytic/spectrum.hpp"
#include "beamlqr/core/allocation_budget.hpp"
#include "beamlqr/core/error.hpp"
#include "beamlqr/fem/beam_model.hpp"
#include "beamlqr/fem/convergence.hpp"
#include "beamlqr/fem/loads.hpp"
#include "beamlqr/fem/modal_model.hpp"

namespace beamlqr::studies {
namespace {

using fem::BoundaryCondition;

// k_n of the normalised beam under `bc` (analytic/spectrum.hpp, analytic/beam_spectra.hpp).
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

// omega_n = k_n^2 sqrt(EI / (rho A)) / L^2, rad/s.
double analytic_frequency(const fem::BeamParameters& p, BoundaryCondition bc, int n) {
  const double k = analytic_root(bc, n);
  return k * k * std::sqrt(p.bending_stiffness() / p.mass_per_length()) / (p.length * p.length);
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

void require_mesh_size(int elements, const std::string& field) {
  require(elements >= 1 && elements <= kFemMaxElements,
          "FemValidationSpec: " + field + " = " + std::to_string(elements) + " outside 1.." +
              std::to_string(kFemMaxElements) + " (dense eigensolver)");
}

// The convergence rows and the per-mode order fits.
void run_convergence(const FemValidationSpec& spec, FemValidationResult& result) {
  const int modes = spec.convergence_modes;
  const BoundaryCondition bc = spec.boundary_condition;
  std::vector<std::vector<double>> lengths(static_cast<std::size_t>(modes));
  std::vector<std::vector<double>> errors(static_cast<std::size_t>(modes));
  for (const int elements : spec.convergence_elements) {
    fem::BeamParameters p = spec.parameters;
    p.elements = elements;
    const fem::BeamModel model(p, bc);
    require(model.free_dofs() >= modes,
            "FemValidationSpec: convergence_elements = " + std::to_string(elements) +
                " give fewer than convergence_modes = " + std::to_string(modes) + " modes");
    const fem::ModalModel modal = fem::compute_modal_model(model, {modes});
    const Eigen::VectorXd rounding = fem::frequency_rounding_bound(model, modal);
    for (int n = 1; n <= modes; ++n) {
      FemConvergenceSample sample;
      sample.elements = elements;
      sample.element_length_m = p.element_length();
      sample.mode = n;
      sample.omega_fem = modal.frequencies(n - 1);
      sample.omega_analytic = analytic_frequency(p, bc, n);
      sample.relative_error = std::abs(sample.omega_fem / sample.omega_analytic - 1);
      sample.rounding_bound = rounding(n - 1);
      sample.in_fit = analytic_root(bc, n) / elements <= kFemAsymptoticLimit &&
                      sample.relative_error >= kFemRoundingMargin * sample.rounding_bound;
      if (sample.in_fit) {
        lengths[static_cast<std::size_t>(n - 1)].push_back(sample.element_length_m);
        errors[static_cast<std::size_t>(n - 1)].push_back(sample.relative_error);
      }
      result.convergence.push_back(sample);
    }
  }
  result.convergence_order.resize(modes);
  for (std::size_t i = 0; i < lengths.size(); ++i) {
    const bool fittable =
        lengths[i].size() >= 2 && *std::min_element(lengths[i].begin(), lengths[i].end()) <
                                      *std::max_element(lengths[i].begin(), lengths[i].end());
    result.convergence_order(static_cast<Eigen::Index>(i)) =
        fittable ? fem::fitted_convergence_order(lengths[i], errors[i])
                 : std::numeric_limits<double>::quiet_NaN();
  }
}

// The model and modal solve of `elements` elements keeping `modes` modes (-1: all), and what
// stays alive after the solve (the model and the kept shapes).
struct MeshPeak {
  ByteCount solve, kept;
};

MeshPeak mesh_peak(int elements, int modes) {
  const Eigen::Index dofs = 2 * (Eigen::Index{elements} + 1);
  const Eigen::Index kept = modes == -1 ? dofs : std::min<Eigen::Index>(modes, dofs);
  const ByteCount model = fem::beam_model_bytes(elements);
  return {model + fem::modal_model_bytes(dofs, kept),
          model + ByteCount::dense_matrix(dofs, kept) + ByteCount::doubles(3 * kept)};
}

ByteCount fem_validation_peak(const FemValidationSpec& spec) {
  const MeshPeak main = mesh_peak(spec.parameters.elements, spec.modes);
  ByteCount convergence;
  for (const int elements : spec.convergence_elements)
    convergence = larger(convergence, mesh_peak(elements, spec.convergence_modes).solve);
  // The overlay: positions, the FEM and the analytic deflections of kFemOverlayModes modes.
  const std::int64_t samples =
      std::int64_t{kFemOverlaySamplesPerElement} * spec.parameters.elements + 1;
  const ByteCount overlay = ByteCount::dense_matrix(samples, 2 * kFemOverlayModes + 2);
  return larger(main.solve, main.kept + convergence) + overlay;
}

}  // namespace

double FemValidationSpec::estimated_bytes() const { return fem_validation_peak(*this).to_double(); }

void FemValidationSpec::validate() const {
  parameters.validate();
  require_mesh_size(parameters.elements, "parameters.elements");
  require(modes == -1 || modes >= 1,
          "FemValidationSpec: modes = " + std::to_string(modes) + ", expected -1 (all) or >= 1");
  require(!convergence_elements.empty(), "FemValidationSpec: convergence_elements is empty");
  for (const int elements : convergence_elements)
    require_mesh_size(elements, "convergence_elements");
  require(convergence_modes >= 1, "FemValidationSpec: convergence_modes = " +
                                      std::to_string(convergence_modes) + ", expected >= 1");
  const int finest = *std::max_element(convergence_elements.begin(), convergence_elements.end());
  require_allocation("FemValidationSpec: the dense modal solves of " +
                         std::to_string(parameters.elements) + " elements (main mesh) and of " +
                         std::to_string(finest) + " elements (finest convergence mesh)",
                     fem_validation_peak(*this));
}

bool FemValidationResult::has_analytic_shapes() const noexcept {
  return spec.boundary_condition == BoundaryCondition::ClampedClamped;
}

FemValidationResult run_fem_validation_study(const FemValidationSpec& spec) {
  spec.validate();
  FemValidationResult result;
  result.spec = spec;
  const fem::BeamParameters& parameters = spec.parameters;
  const BoundaryCondition bc = spec.boundary_condition;
  const fem::BeamModel model(parameters, bc);
  const fem::ModalModel modal = fem::compute_modal_model(model, {spec.modes});
  const Eigen::Index kept = modal.frequencies.size();

  // Frequencies of every kept mode against the analytic ones.
  result.omega_fem = modal.frequencies;
  result.omega_analytic.resize(kept);
  for (Eigen::Index i = 0; i < kept; ++i)
    result.omega_analytic(i) = analytic_frequency(parameters, bc, static_cast<int>(i + 1));
  result.relative_error = (result.omega_fem.array() / result.omega_analytic.array() - 1).matrix();
  result.rounding_bound = fem::frequency_rounding_bound(model, modal);

  run_convergence(spec, result);

  // Mode shapes: MAC on the nodal DOFs and the overlay of the Hermite interpolant.
  const bool analytic_shapes = result.has_analytic_shapes();
  if (analytic_shapes) {
    result.mac.resize(std::min<Eigen::Index>(kFemMacModes, kept));
    for (Eigen::Index i = 0; i < result.mac.size(); ++i)
      result.mac(i) = fem::modal_assurance_criterion(
          modal.shapes.col(i), analytic_nodal_shape(model, static_cast<int>(i + 1)));
  }
  const int samples = kFemOverlaySamplesPerElement * parameters.elements;
  std::vector<double> positions;
  for (int i = 0; i <= samples; ++i)
    positions.push_back(i == samples ? parameters.length : parameters.length * i / samples);
  result.overlay_positions_m =
      Eigen::Map<const Eigen::VectorXd>(positions.data(), static_cast<Eigen::Index>(samples + 1));
  const Eigen::Index overlay_modes = std::min<Eigen::Index>(kFemOverlayModes, kept);
  result.overlay_fem.resize(samples + 1, overlay_modes);
  result.overlay_analytic.resize(samples + 1, analytic_shapes ? overlay_modes : 0);
  // Analytic overlay mass-normalised like the FEM shapes: h_n(x / L) / sqrt(rho A L).
  const double mass_scale = 1.0 / std::sqrt(parameters.mass_per_length() * parameters.length);
  for (Eigen::Index i = 0; i < overlay_modes; ++i) {
    const Eigen::VectorXd shape = modal.shapes.col(i);
    result.overlay_fem.col(i) = fem::interpolate_deflection(model, shape, positions);
    if (!analytic_shapes) continue;
    const int n = static_cast<int>(i + 1);
    const double sign = shape.dot(analytic_nodal_shape(model, n)) < 0.0 ? -1.0 : 1.0;
    const analytic::ClampedClampedMode mode(n);
    for (std::size_t j = 0; j < positions.size(); ++j)
      result.overlay_analytic(static_cast<Eigen::Index>(j), i) =
          sign * mass_scale * mode.value(std::min(1.0, positions[j] / parameters.length));
  }
  return result;
}

}  // namespace beamlqr::studies
