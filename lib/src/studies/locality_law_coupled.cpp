#include "beamlqr/studies/locality_law_coupled.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "beamlqr/control/lqr.hpp"
#include "beamlqr/core/error.hpp"
#include "beamlqr/studies/beam_study.hpp"
#include "beamlqr/studies/closed_loop_study.hpp"
#include "beamlqr/studies/collocated_controller.hpp"
#include "beamlqr/studies/nodal_gains.hpp"

namespace beamlqr::studies {
namespace {

constexpr double kWidthTimesLambda = 3.27;  // derivations/kernel-width.md

BeamStudyOptions setup(const CoupledLawSpec& spec, const ActuatorLayout& layout,
                       fem::FieldCost cost, const DampingModel& damping, double c, int elements) {
  BeamStudyOptions options;
  options.parameters = spec.law.beam;
  options.parameters.elements = elements;
  options.layout = layout;
  options.cost = FieldCostSpec{cost, {spec.law.displacement_weight, spec.law.velocity_weight, c}};
  options.damping = damping;
  return options;
}

}  // namespace

void CoupledLawSpec::validate() const {
  LocalityLawSpec copy = law;
  copy.locality_numbers = locality_numbers;
  copy.costs = costs;
  copy.damping_models = damping_models;
  copy.validate();  // Lambda list, damping models, weights, meshes
  require(!band_widths.empty(), "run_coupled_law: no band widths");
  for (const double w : band_widths)
    require(std::isfinite(w) && w > 0.0,
            "run_coupled_law: a band width must be finite and > 0, got " + std::to_string(w));
  require(damping_grid_points >= 3, "run_coupled_law: damping_grid_points must be >= 3, got " +
                                        std::to_string(damping_grid_points));
}

std::vector<CoupledLawPoint> run_coupled_law(const CoupledLawSpec& spec) {
  spec.validate();
  const double T = normalised_time_unit(spec.law.beam);
  std::vector<CoupledLawPoint> points;
  for (const fem::FieldCost cost : spec.costs) {
    for (const DampingModel& damping : spec.damping_models) {
      for (const double lambda : spec.locality_numbers) {
        CoupledLawPoint p;
        p.cost = cost;
        p.damping = damping;
        p.locality_number = lambda;
        p.elements = locality_law_elements(spec.law, lambda);
        const double c = spec.law.displacement_weight * std::pow(T, 4.0) / std::pow(lambda, 8.0);

        // The control field: its LQR, checked against the decoupled closed forms, and bands.
        const BeamStudy field =
            make_beam_study(setup(spec, ControlField{}, cost, damping, c, p.elements));
        const LqrProblem& problem = field.problem;
        const control::CareResult lqr =
            control::lqr(problem.A, problem.B, problem.Q, problem.R, spec.care);
        p.care_relative_residual = lqr.relative_residual;
        p.J_lqr = problem.x0.dot(lqr.P * problem.x0);
        const analytic::DecoupledModes modes =
            fem_law_modes(spec.law, field.modal.frequencies, cost, damping,
                          analytic::InitialStates::EqualAmplitude, c);
        p.J_decoupled = analytic::optimal_cost(modes);

        const double h = field.model.parameters().element_length();
        const double width = kWidthTimesLambda * spec.law.beam.length / lambda;
        std::vector<int> nodes;
        for (const double w : spec.band_widths)
          nodes.push_back(static_cast<int>(std::lround(w * width / h)));
        const std::vector<BandedGainResult> banded = band_tradeoff(field, lqr.gain, p.J_lqr, nodes);
        for (std::size_t j = 0; j < banded.size(); ++j) {
          CoupledBand band;
          band.widths = spec.band_widths[j];
          band.half_width_nodes = nodes[j];
          band.half_width_m = nodes[j] * h;
          band.stabilizing = banded[j].performance.stabilizing;
          band.cost_ratio = banded[j].cost_ratio;
          band.closed_loop_max_real = banded[j].performance.closed_loop_max_real;
          p.bands.push_back(band);
        }

        // Nodal loads, each DOF its own velocity: f = -d diag(M) q'.
        const BeamStudy nodal =
            make_beam_study(setup(spec, NodalLoads{}, cost, damping, c, p.elements));
        const Eigen::Index dofs = nodal.model.free_dofs();
        const Eigen::VectorXd lumped = Eigen::MatrixXd(nodal.model.mass()).diagonal();
        const NodalGains rate{Eigen::MatrixXd::Zero(dofs, dofs), lumped.asDiagonal()};
        const double reference = analytic::best_uniform_damping(modes).velocity_gain;
        const Eigen::MatrixXd base = reference * modal_gain_from_nodal(rate, nodal.modal);
        const LqrProblem& np = nodal.problem;
        const GainScaleSearch search = gain_scale_search(np.A, np.B, np.Q, np.R, base, np.x0, 1e-2,
                                                         1e2, spec.damping_grid_points, 1e-4);
        p.node_local_damping = search.best_scale * reference;
        p.node_local_cost_ratio = search.best_cost / p.J_lqr;
        p.node_local_max_real =
            controller_performance(np, search.best_scale * base).closed_loop_max_real;
        points.push_back(std::move(p));
      }
    }
  }
  return points;
}

}  // namespace beamlqr::studies
