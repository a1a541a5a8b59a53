#include "beamlqr/studies/locality_law_coupled.hpp"

#include <algorithm>
#include <boost/math/tools/minima.hpp>
#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>
#include <string>

#include "beamlqr/analysis/gain_locality.hpp"
#include "beamlqr/control/lqr.hpp"
#include "beamlqr/control/lyapunov.hpp"
#include "beamlqr/core/error.hpp"
#include "beamlqr/studies/beam_study.hpp"
#include "beamlqr/studies/closed_loop_study.hpp"
#include "beamlqr/studies/collocated_controller.hpp"
#include "beamlqr/studies/nodal_gains.hpp"
#include "proven_solution.hpp"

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

// trace(S X0) of u = -F x, S the closed loop's cost-to-go (A_F^T S + S A_F + Q + F^T R F = 0),
// X0 = diag(x0_variance); +inf if F does not stabilize.
double covariance_cost(const LqrProblem& problem, const Eigen::MatrixXd& gain,
                       const Eigen::VectorXd& x0_variance) {
  if (!controller_performance(problem, gain).stabilizing)
    return std::numeric_limits<double>::infinity();
  const Eigen::MatrixXd closed = problem.A - problem.B * gain;
  Eigen::MatrixXd weight = problem.Q + gain.transpose() * problem.R * gain;
  weight = (0.5 * (weight + weight.transpose())).eval();
  const Eigen::MatrixXd S = control::solve_lyapunov(closed, weight);
  return S.diagonal().dot(x0_variance);
}

// The sweep's equal-energy covariance in modal coordinates (q_m, q_m'): 1 / (m omega_i^2) on
// the first m displacements.
Eigen::VectorXd equal_energy_variance(const BeamStudy& study, int excited) {
  const Eigen::Index modes = study.modal.frequencies.size();
  Eigen::VectorXd variance = Eigen::VectorXd::Zero(2 * modes);
  for (Eigen::Index i = 0; i < std::min<Eigen::Index>(excited, modes); ++i)
    variance(i) = 1.0 / (excited * study.modal.frequencies(i) * study.modal.frequencies(i));
  return variance;
}

// The LQR's nodal gains truncated to `half_width` node spacings (as band_tradeoff does), in
// modal coordinates.
Eigen::MatrixXd banded_gain(const BeamStudy& study, const Eigen::MatrixXd& modal_gain,
                            int half_width) {
  const NodalGains nodal = nodal_gains(modal_gain, study.modal, study.model.mass());
  const Eigen::VectorXd rows = input_node_positions(study);
  const Eigen::VectorXd columns = free_dof_node_positions(study.model);
  const analysis::GainLocality displacement(nodal.displacement, rows, columns);
  const analysis::GainLocality velocity(nodal.velocity, rows, columns);
  return modal_gain_from_nodal({displacement.banded(half_width), velocity.banded(half_width)},
                               study.modal);
}

std::string exact(double value) {
  std::ostringstream text;
  text.precision(17);
  text << value;
  return text.str();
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
            "run_coupled_law: a band width must be finite and > 0, got " + exact(w));
  require(damping_grid_points >= 3, "run_coupled_law: damping_grid_points must be >= 3, got " +
                                        std::to_string(damping_grid_points));
}

std::vector<CoupledLawPoint> run_coupled_law(const CoupledLawSpec& spec) {
  spec.validate();
  std::vector<CoupledLawPoint> points;
  for (const fem::FieldCost cost : spec.costs) {
    for (const DampingModel& damping : spec.damping_models) {
      for (const double lambda : spec.locality_numbers) {
        CoupledLawPoint p;
        p.cost = cost;
        p.damping = damping;
        p.locality_number = lambda;
        p.elements = locality_law_elements(spec.law, lambda);
        const double c = locality_law_control_weight(spec.law, lambda);

        // The control field: its LQR, checked against the decoupled closed forms, and bands.
        const BeamStudy field =
            make_beam_study(setup(spec, ControlField{}, cost, damping, c, p.elements));
        const LqrProblem& problem = field.problem;
        const control::CareResult lqr =
            control::lqr(problem.A, problem.B, problem.Q, problem.R, spec.care);
        detail::require_proven(lqr, "locality law coupled check");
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
        const Eigen::VectorXd variance = equal_energy_variance(field, spec.law.excited_modes);
        p.J_lqr_equal_energy = lqr.P.diagonal().dot(variance);
        for (std::size_t j = 0; j < banded.size(); ++j) {
          CoupledBand band;
          band.cost_ratio_equal_energy =
              covariance_cost(problem, banded_gain(field, lqr.gain, nodes[j]), variance) /
              p.J_lqr_equal_energy;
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
        // Its own best d for the covariance: Brent on log s within a decade of the x0 optimum,
        // to 2^-20 relative in s (the cost is flat at its minimum: J'' (ds)^2 ~ 1e-12 J).
        const Eigen::VectorXd nodal_variance = equal_energy_variance(nodal, spec.law.excited_modes);
        std::uintmax_t iterations = 100;
        const auto [log_scale, trace] = boost::math::tools::brent_find_minima(
            [&](double t) { return covariance_cost(np, std::exp(t) * base, nodal_variance); },
            std::log(search.best_scale) - std::log(10.0),
            std::log(search.best_scale) + std::log(10.0), 20, iterations);
        p.node_local_damping_equal_energy = std::exp(log_scale) * reference;
        p.node_local_cost_ratio_equal_energy = trace / p.J_lqr_equal_energy;
        points.push_back(std::move(p));
      }
    }
  }
  return points;
}

}  // namespace beamlqr::studies
