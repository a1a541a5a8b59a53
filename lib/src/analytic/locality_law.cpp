#include "beamlqr/analytic/locality_law.hpp"

#include <boost/math/constants/constants.hpp>
#include <boost/math/quadrature/gauss.hpp>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "beamlqr/analytic/spectrum.hpp"
#include "beamlqr/core/error.hpp"
#include "beamlqr/core/name_table.hpp"

namespace beamlqr::analytic {
namespace {

constexpr int kNodesPerCell = 20;  // Gauss-Legendre: exact to degree 39 on each cell

double modal_displacement_weight(const NormalisedLawProblem& problem, double omega2) {
  return problem.cost == CostWeighting::State ? problem.displacement_weight
                                              : problem.displacement_weight * omega2;
}

double initial_variance(const NormalisedLawProblem& problem, double omega2) {
  return problem.initial_states == InitialStates::EqualAmplitude
             ? 1.0
             : 1.0 / (problem.excited_modes * omega2);
}

DecoupledModes empty_modes(const NormalisedLawProblem& problem, Eigen::Index n) {
  DecoupledModes modes;
  modes.stiffness.resize(n);
  modes.damping.resize(n);
  modes.displacement_weight.resize(n);
  modes.initial_variance.resize(n);
  modes.velocity_weight = problem.velocity_weight;
  modes.control_weight = problem.control_weight;
  return modes;
}

void set_mode(const NormalisedLawProblem& problem, double k, double variance_scale, bool excited,
              Eigen::Index i, DecoupledModes& modes) {
  const double omega2 = k * k * k * k;
  modes.stiffness(i) = omega2;
  modes.damping(i) = problem.damping.modal_coefficient(k * k);
  modes.displacement_weight(i) = modal_displacement_weight(problem, omega2);
  modes.initial_variance(i) = excited ? variance_scale * initial_variance(problem, omega2) : 0.0;
}

}  // namespace

const char* to_string(InitialStates states) noexcept {
  switch (states) {
    case InitialStates::EqualAmplitude:
      return "equal-amplitude";
    case InitialStates::EqualEnergy:
      return "equal-energy";
  }
  return "unknown";
}

InitialStates parse_initial_states(const std::string& text) {
  return parse_name(text, kInitialStates, "initial states");
}

void NormalisedLawProblem::validate() const {
  std::ostringstream text;
  text.precision(17);
  text << "NormalisedLawProblem: needs finite a, b >= 0 with a + b > 0, c > 0 and m >= 1, got a = "
       << displacement_weight << ", b = " << velocity_weight << ", c = " << control_weight
       << ", m = " << excited_modes;
  require(std::isfinite(displacement_weight) && std::isfinite(velocity_weight) &&
              std::isfinite(control_weight) && displacement_weight >= 0.0 &&
              velocity_weight >= 0.0 && displacement_weight + velocity_weight > 0.0 &&
              control_weight > 0.0 && excited_modes >= 1,
          text.str());
  damping.validate();
}

double locality_number(const NormalisedLawProblem& problem) noexcept {
  return std::pow(problem.displacement_weight / problem.control_weight, 0.125);
}

DecoupledModes clamped_beam_modes(const NormalisedLawProblem& problem, int modes) {
  problem.validate();
  require(modes >= problem.excited_modes,
          "clamped_beam_modes: " + std::to_string(modes) + " modes cannot hold the " +
              std::to_string(problem.excited_modes) + " excited ones");
  const std::vector<double> roots = clamped_clamped_roots(modes);
  DecoupledModes result = empty_modes(problem, modes);
  for (int n = 0; n < modes; ++n)
    set_mode(problem, roots[static_cast<std::size_t>(n)], 1.0, n < problem.excited_modes, n,
             result);
  return result;
}

DecoupledModes infinite_beam_modes(const NormalisedLawProblem& problem) {
  problem.validate();
  using Rule = boost::math::quadrature::gauss<double, kNodesPerCell>;
  const double pi = boost::math::constants::pi<double>();
  const auto& abscissa = Rule::abscissa();  // the non-negative half, ascending
  const auto& weights = Rule::weights();
  std::vector<std::pair<double, double>> nodes;  // (t in [-1, 1], weight)
  for (std::size_t j = 0; j < abscissa.size(); ++j) {
    nodes.emplace_back(abscissa[j], weights[j]);
    if (abscissa[j] != 0.0) nodes.emplace_back(-abscissa[j], weights[j]);
  }
  const Eigen::Index cells = problem.excited_modes;
  DecoupledModes result = empty_modes(problem, cells * static_cast<Eigen::Index>(nodes.size()));
  Eigen::Index i = 0;
  for (Eigen::Index n = 1; n <= cells; ++n) {
    const double middle = (static_cast<double>(n) + 0.5) * pi;
    for (const auto& [t, weight] : nodes) {
      // dkappa / pi = (pi / 2) dt / pi on the cell [n pi, (n + 1) pi].
      set_mode(problem, middle + 0.5 * pi * t, 0.5 * weight, true, i++, result);
    }
  }
  return result;
}

}  // namespace beamlqr::analytic
