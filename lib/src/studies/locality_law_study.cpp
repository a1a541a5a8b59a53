#include "beamlqr/studies/locality_law_study.hpp"

#include <algorithm>
#include <boost/math/tools/roots.hpp>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <tuple>
#include <utility>

#include "beamlqr/analytic/decoupled_response.hpp"
#include "beamlqr/analytic/spectrum.hpp"
#include "beamlqr/core/error.hpp"
#include "beamlqr/fem/beam_model.hpp"
#include "beamlqr/fem/modal_model.hpp"
#include "beamlqr/studies/decay_rate_calibration.hpp"

namespace beamlqr::studies {
namespace {

// The width of the optimal position kernel, 3.27 / Lambda (derivations/kernel-width.md).
constexpr double kWidthTimesLambda = 3.27;
constexpr double kPaperInitialVariance = 1e-10;  // (1e-5)^2, paper Section 3.4
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string number(double value) {
  std::ostringstream text;
  text.precision(17);
  text << value;
  return text.str();
}

analytic::CostWeighting weighting_of(fem::FieldCost cost) {
  return cost == fem::FieldCost::L2 ? analytic::CostWeighting::State
                                    : analytic::CostWeighting::Energy;
}

// J* and both uniform laws of `modes`; gains scaled to SI by 1/T (d) and 1/T^2 (k).
LawEvaluation evaluate(const analytic::DecoupledModes& modes, double time_unit = 1.0) {
  LawEvaluation e;
  e.optimal_cost = analytic::optimal_cost(modes);
  e.damping = analytic::best_uniform_damping(modes);
  e.stiffness_damping = analytic::best_uniform_law(modes);
  for (analytic::UniformLaw* law : {&e.damping, &e.stiffness_damping}) {
    law->velocity_gain /= time_unit;
    law->position_gain /= time_unit * time_unit;
  }
  return e;
}

double excess(const LawEvaluation& e, UniformLawKind law) {
  return law == UniformLawKind::Damping ? e.damping_excess() : e.stiffness_damping_excess();
}

// Crossings of excess(Lambda) = threshold over the grid: the window [lower, upper] (see
// LocalityThreshold), each located between grid points j, j+1 by `locate`.
std::pair<double, double> window(const std::vector<double>& lambdas,
                                 const std::vector<double>& excesses, double threshold,
                                 const std::function<double(std::size_t)>& locate) {
  const std::size_t n = lambdas.size();
  std::size_t upper_at = n;  // j of the last upward crossing (excess[j] <= t < excess[j+1])
  for (std::size_t j = 0; j + 1 < n; ++j)
    if (excesses[j] <= threshold && excesses[j + 1] > threshold) upper_at = j;
  const std::size_t limit = upper_at == n ? n - 1 : upper_at;
  std::size_t lower_at = n;  // last downward crossing before it
  for (std::size_t j = 0; j < limit; ++j)
    if (excesses[j] > threshold && excesses[j + 1] <= threshold) lower_at = j;
  return {lower_at == n ? kNaN : locate(lower_at), upper_at == n ? kNaN : locate(upper_at)};
}

// log-log interpolation of the crossing between grid points j and j+1.
double interpolate_crossing(const std::vector<double>& lambdas, const std::vector<double>& excesses,
                            double threshold, std::size_t j) {
  const double f0 = std::log(std::max(excesses[j], std::numeric_limits<double>::min()));
  const double f1 = std::log(std::max(excesses[j + 1], std::numeric_limits<double>::min()));
  const double t = (std::log(threshold) - f0) / (f1 - f0);
  return std::exp(std::log(lambdas[j]) + t * (std::log(lambdas[j + 1]) - std::log(lambdas[j])));
}

// TOMS748 on log Lambda of excess(Lambda) - threshold between grid points j and j+1.
double refine_crossing(const std::function<double(double)>& excess_at,
                       const std::vector<double>& lambdas, double threshold, std::size_t j) {
  std::uintmax_t iterations = 100;
  const auto f = [&](double log_lambda) { return excess_at(std::exp(log_lambda)) - threshold; };
  const auto [a, b] = boost::math::tools::toms748_solve(
      f, std::log(lambdas[j]), std::log(lambdas[j + 1]),
      boost::math::tools::eps_tolerance<double>(33), iterations);  // 1e-10 relative
  return std::exp(0.5 * (a + b));
}

// Settling times and peak efforts of the LQR and of the best u = -d w_t from the paper's x0.
void set_speed(const LocalityLawSpec& spec, const analytic::DecoupledModes& modes,
               analytic::InitialStates states, LocalityLawPoint& p) {
  constexpr long kSweepSamples = 200'000;
  if (states != analytic::InitialStates::EqualAmplitude) {
    p.optimal_settling_time = p.damping_settling_time = kNaN;
    p.optimal_peak_effort = p.damping_peak_effort = kNaN;
    return;
  }
  const double rms = std::sqrt(spec.beam.mass_per_length() * spec.beam.length);
  const auto optimal =
      analytic::decoupled_response(modes, analytic::optimal_modal_law(modes), kSweepSamples);
  const auto uniform = analytic::decoupled_response(
      modes, analytic::uniform_modal_law(modes, 0.0, p.fem.damping.velocity_gain), kSweepSamples);
  p.optimal_settling_time = optimal.settling_time;
  p.damping_settling_time = uniform.settling_time;
  p.optimal_peak_effort = optimal.peak_effort / rms;
  p.damping_peak_effort = uniform.peak_effort / rms;
}

MatchedLaw matched_law(const LocalityLawSpec& spec, fem::FieldCost cost,
                       const DampingModel& damping, const Eigen::VectorXd& frequencies) {
  MatchedLaw m;
  m.cost = cost;
  m.damping = damping;
  DecayRateCalibrationSpec calibration_spec;
  calibration_spec.law = spec;
  calibration_spec.cost = cost;
  calibration_spec.damping = damping;
  calibration_spec.target_decay_rate = spec.target_decay_rate;
  calibration_spec.elements = spec.min_elements;
  DecayRateCalibration calibration;
  try {
    calibration = calibrate_decay_rate(calibration_spec);
  } catch (const NumericalError&) {
    // Unreachable: record the best rate of the same scan.
    double best = 0.0;
    for (int j = 0; j <= 128; ++j) {
      const double lambda =
          calibration_spec.min_locality_number *
          std::pow(calibration_spec.max_locality_number / calibration_spec.min_locality_number,
                   j / 128.0);
      best = std::max(best,
                      analytic::optimal_decay_rate(fem_law_modes(
                          spec, frequencies, cost, damping, analytic::InitialStates::EqualAmplitude,
                          locality_law_control_weight(spec, lambda))));
    }
    m.best_decay_rate = best;
    for (double* field : {&m.control_weight, &m.locality_number, &m.optimal_decay_rate,
                          &m.damping_decay_rate, &m.optimal_settling_time, &m.damping_settling_time,
                          &m.optimal_peak_effort, &m.damping_peak_effort})
      *field = kNaN;
    return m;
  }
  m.reachable = true;
  m.best_decay_rate = calibration.decay_rate;
  m.control_weight = calibration.control_weight;
  m.locality_number = calibration.locality_number;
  const analytic::DecoupledModes modes = fem_law_modes(
      spec, frequencies, cost, damping, analytic::InitialStates::EqualAmplitude, m.control_weight);
  m.law = evaluate(modes);
  m.equal_energy = evaluate(fem_law_modes(spec, frequencies, cost, damping,
                                          analytic::InitialStates::EqualEnergy, m.control_weight));
  m.optimal_decay_rate = analytic::optimal_decay_rate(modes);
  m.damping_decay_rate = analytic::uniform_law_decay_rate(modes, 0.0, m.law.damping.velocity_gain);
  const auto optimal = analytic::decoupled_response(modes, analytic::optimal_modal_law(modes));
  const auto uniform = analytic::decoupled_response(
      modes, analytic::uniform_modal_law(modes, 0.0, m.law.damping.velocity_gain));
  // sqrt(sum v_i^2) = sqrt(int rho A u^2 dx): divided by sqrt(rho A L), the RMS of u.
  const double rms = std::sqrt(spec.beam.mass_per_length() * spec.beam.length);
  m.optimal_settling_time = optimal.settling_time;
  m.damping_settling_time = uniform.settling_time;
  m.optimal_peak_effort = optimal.peak_effort / rms;
  m.damping_peak_effort = uniform.peak_effort / rms;
  return m;
}

}  // namespace

const char* to_string(UniformLawKind law) noexcept {
  return law == UniformLawKind::Damping ? "damping" : "stiffness-damping";
}

double normalised_time_unit(const fem::BeamParameters& beam) {
  return beam.length * beam.length * std::sqrt(beam.mass_per_length() / beam.bending_stiffness());
}

std::vector<DampingModel> default_law_damping_models(const fem::BeamParameters& beam) {
  beam.validate();
  constexpr double kZeta = 5e-5;  // BeamParameters' (the paper's) modal damping ratio
  const double T = normalised_time_unit(beam);
  const double k1 = analytic::clamped_clamped_root(1);
  const double k15 = analytic::clamped_clamped_root(15);
  const double omega1 = k1 * k1 / T;
  const double omega15 = k15 * k15 / T;
  // Rayleigh through zeta at omega_1 and omega_15: zeta = (alpha / omega + beta omega) / 2.
  const double beta = 2.0 * kZeta / (omega1 + omega15);
  const double alpha = beta * omega1 * omega15;
  return {DampingModel::none(), DampingModel::modal(kZeta),
          DampingModel::external(2.0 * kZeta * omega1),
          DampingModel::kelvin_voigt(2.0 * kZeta / omega1), DampingModel::rayleigh(alpha, beta)};
}

double locality_law_control_weight(const LocalityLawSpec& spec, double lambda) {
  // Lambda^8 = (a / c) T^4, T = L^2 sqrt(rho A / EI).
  const double T = normalised_time_unit(spec.beam);
  return spec.displacement_weight * std::pow(T, 4.0) / std::pow(lambda, 8.0);
}

int locality_law_elements(const LocalityLawSpec& spec, double lambda) {
  const double needed = std::ceil(spec.elements_per_width * lambda / kWidthTimesLambda);
  const double rounded = 10.0 * std::ceil(needed / 10.0);
  return std::max(spec.min_elements,
                  static_cast<int>(std::min(rounded, static_cast<double>(1 << 24))));
}

void LocalityLawSpec::validate() const {
  beam.validate();
  require(beam.damping_ratio == 0.0,
          "LocalityLawSpec: beam.damping_ratio must be 0 (the damping is damping_models), got " +
              number(beam.damping_ratio));
  require(!locality_numbers.empty() && !costs.empty() && !damping_models.empty() &&
              !initial_states.empty(),
          "LocalityLawSpec: empty list of Lambda, costs, damping models or initial states");
  for (std::size_t j = 0; j < locality_numbers.size(); ++j) {
    const double lambda = locality_numbers[j];
    require(std::isfinite(lambda) && lambda > 0.0,
            "LocalityLawSpec: Lambda must be finite and > 0, got " + number(lambda));
    if (j > 0)  // the message names the previous Lambda: only where there is one
      require(lambda > locality_numbers[j - 1],
              "LocalityLawSpec: Lambda must be strictly ascending, got " +
                  number(locality_numbers[j - 1]) + " then " + number(lambda));
  }
  for (const DampingModel& model : damping_models) model.validate();
  require(std::isfinite(displacement_weight) && std::isfinite(velocity_weight) &&
              displacement_weight > 0.0 && velocity_weight >= 0.0,
          "LocalityLawSpec: needs finite a > 0 and b >= 0, got a = " + number(displacement_weight) +
              ", b = " + number(velocity_weight));
  require(excited_modes >= 1 && 2 * (min_elements - 1) >= excited_modes && min_elements >= 2,
          "LocalityLawSpec: min_elements = " + std::to_string(min_elements) +
              " must be >= 2 and hold the " + std::to_string(excited_modes) +
              " excited modes (2 (N_e - 1) >= m >= 1)");
  require(elements_per_width >= 1 && analytic_modes >= excited_modes,
          "LocalityLawSpec: needs elements_per_width >= 1 and analytic_modes >= m");
  const int finest = 2 * locality_law_elements(*this, locality_numbers.back());
  if (finest > max_elements) {
    const double largest =
        kWidthTimesLambda * (max_elements / 2) / static_cast<double>(elements_per_width);
    throw std::invalid_argument(
        "LocalityLawSpec: Lambda = " + number(locality_numbers.back()) + " needs " +
        std::to_string(finest) +
        " elements (its refined mesh) > max_elements = " + std::to_string(max_elements) +
        "; the largest Lambda this limit resolves is about " + number(largest));
  }
  // c = a T^4 / Lambda^8 (and c / T^4 on the normalised beam) over the whole sweep: a weight
  // that underflows or overflows is refused here, naming it, not deep in a closed form.
  const double T = normalised_time_unit(beam);
  for (const double lambda : {locality_numbers.front(), locality_numbers.back()}) {
    const double c = locality_law_control_weight(*this, lambda);
    require(std::isnormal(c) && std::isnormal(c / std::pow(T, 4.0)),
            "LocalityLawSpec: the control weight c = a T^4 / Lambda^8 = " + number(c) +
                " at Lambda = " + number(lambda) + " (a = " + number(displacement_weight) +
                ") is not a normal positive double: choose a or Lambda within range");
  }
  for (const double t : thresholds)
    require(std::isfinite(t) && t > 0.0,
            "LocalityLawSpec: a threshold must be finite and > 0, got " + number(t));
  require(std::isfinite(target_decay_rate) && target_decay_rate > 0.0,
          "LocalityLawSpec: the target decay rate must be finite and > 0, got " +
              number(target_decay_rate));
}

analytic::NormalisedLawProblem normalised_law_problem(const LocalityLawSpec& spec,
                                                      fem::FieldCost cost,
                                                      const DampingModel& damping,
                                                      analytic::InitialStates states,
                                                      double control_weight) {
  const double T = normalised_time_unit(spec.beam);
  analytic::NormalisedLawProblem problem;
  problem.cost = weighting_of(cost);
  problem.displacement_weight =
      cost == fem::FieldCost::L2 ? spec.displacement_weight : spec.displacement_weight / (T * T);
  problem.velocity_weight = spec.velocity_weight / (T * T);
  problem.control_weight = control_weight / std::pow(T, 4.0);
  problem.damping = damping.in_time_unit(T);
  problem.excited_modes = spec.excited_modes;
  problem.initial_states = states;
  return problem;
}

analytic::DecoupledModes fem_law_modes(const LocalityLawSpec& spec,
                                       const Eigen::VectorXd& frequencies, fem::FieldCost cost,
                                       const DampingModel& damping, analytic::InitialStates states,
                                       double control_weight) {
  const Eigen::Index n = frequencies.size();
  require(n >= spec.excited_modes, "fem_law_modes: " + std::to_string(n) +
                                       " frequencies cannot hold the " +
                                       std::to_string(spec.excited_modes) + " excited modes");
  analytic::DecoupledModes modes;
  modes.stiffness = frequencies.array().square();
  modes.damping = frequencies.unaryExpr([&](double w) { return damping.modal_coefficient(w); });
  modes.displacement_weight = cost == fem::FieldCost::L2
                                  ? Eigen::VectorXd::Constant(n, spec.displacement_weight)
                                  : Eigen::VectorXd(spec.displacement_weight * modes.stiffness);
  require(modes.displacement_weight.allFinite(),
          "fem_law_modes: the energy weight a omega_i^2 overflows (a = " +
              number(spec.displacement_weight) + ", omega_max = " + number(frequencies.maxCoeff()) +
              " rad/s)");
  modes.velocity_weight = spec.velocity_weight;
  modes.control_weight = control_weight;
  modes.initial_variance = Eigen::VectorXd::Zero(n);
  for (Eigen::Index i = 0; i < spec.excited_modes; ++i)
    modes.initial_variance(i) = states == analytic::InitialStates::EqualAmplitude
                                    ? kPaperInitialVariance
                                    : 1.0 / (spec.excited_modes * modes.stiffness(i));
  return modes;
}

LocalityLawResult run_locality_law(const LocalityLawSpec& spec) {
  spec.validate();
  const double T = normalised_time_unit(spec.beam);
  std::map<int, Eigen::VectorXd> frequencies;  // per mesh, computed once
  const auto mesh_frequencies = [&](int elements) -> const Eigen::VectorXd& {
    auto found = frequencies.find(elements);
    if (found == frequencies.end()) {
      fem::BeamParameters beam = spec.beam;
      beam.elements = elements;
      found =
          frequencies.emplace(elements, fem::compute_modal_model(fem::BeamModel(beam)).frequencies)
              .first;
    }
    return found->second;
  };

  LocalityLawResult result;
  for (const fem::FieldCost cost : spec.costs)
    for (const DampingModel& damping : spec.damping_models)
      result.matched.push_back(
          matched_law(spec, cost, damping, mesh_frequencies(spec.min_elements)));
  for (const fem::FieldCost cost : spec.costs) {
    for (const DampingModel& damping : spec.damping_models) {
      for (const analytic::InitialStates states : spec.initial_states) {
        const std::size_t first = result.points.size();
        for (const double lambda : spec.locality_numbers) {
          LocalityLawPoint p;
          p.cost = cost;
          p.damping = damping;
          p.initial_states = states;
          p.locality_number = lambda;
          p.control_weight = locality_law_control_weight(spec, lambda);
          p.energy_locality_number =
              std::pow(spec.displacement_weight / p.control_weight, 0.25) * std::sqrt(T);
          p.width_m = kWidthTimesLambda * spec.beam.length / lambda;
          p.elements = locality_law_elements(spec, lambda);
          const analytic::DecoupledModes coarse = fem_law_modes(
              spec, mesh_frequencies(p.elements), cost, damping, states, p.control_weight);
          p.fem = evaluate(coarse);
          p.refined = evaluate(fem_law_modes(spec, mesh_frequencies(2 * p.elements), cost, damping,
                                             states, p.control_weight));
          const analytic::NormalisedLawProblem problem =
              normalised_law_problem(spec, cost, damping, states, p.control_weight);
          const analytic::DecoupledModes clamped =
              analytic::clamped_beam_modes(problem, spec.analytic_modes);
          p.analytic = evaluate(clamped, T);
          p.infinite = evaluate(analytic::infinite_beam_modes(problem), T);
          p.optimal_decay_rate = analytic::optimal_decay_rate(coarse);
          p.damping_decay_rate =
              analytic::uniform_law_decay_rate(coarse, 0.0, p.fem.damping.velocity_gain);
          p.stiffness_damping_decay_rate = analytic::uniform_law_decay_rate(
              coarse, p.fem.stiffness_damping.position_gain, p.fem.stiffness_damping.velocity_gain);
          p.analytic_optimal_decay_rate = analytic::optimal_decay_rate(clamped) / T;
          set_speed(spec, coarse, states, p);
          for (const UniformLawKind law :
               {UniformLawKind::Damping, UniformLawKind::StiffnessDamping})
            result.max_refinement_change = std::max(
                result.max_refinement_change,
                std::abs(excess(p.fem, law) - excess(p.refined, law)) / (1.0 + excess(p.fem, law)));
          result.points.push_back(p);
        }
        // Thresholds of this cost x damping x states.
        const std::vector<double>& lambdas = spec.locality_numbers;
        for (const UniformLawKind law :
             {UniformLawKind::Damping, UniformLawKind::StiffnessDamping}) {
          std::vector<double> fem_excess, analytic_excess, infinite_excess;
          for (std::size_t j = first; j < result.points.size(); ++j) {
            fem_excess.push_back(excess(result.points[j].fem, law));
            analytic_excess.push_back(excess(result.points[j].analytic, law));
            infinite_excess.push_back(excess(result.points[j].infinite, law));
          }
          const auto analytic_at = [&](double lambda) {
            const analytic::NormalisedLawProblem problem = normalised_law_problem(
                spec, cost, damping, states, locality_law_control_weight(spec, lambda));
            return excess(evaluate(analytic::clamped_beam_modes(problem, spec.excited_modes)), law);
          };
          const auto infinite_at = [&](double lambda) {
            const analytic::NormalisedLawProblem problem = normalised_law_problem(
                spec, cost, damping, states, locality_law_control_weight(spec, lambda));
            return excess(evaluate(analytic::infinite_beam_modes(problem)), law);
          };
          for (const double t : spec.thresholds) {
            LocalityThreshold threshold{cost, damping, states, law, t};
            std::tie(threshold.analytic_lower, threshold.analytic_upper) =
                window(lambdas, analytic_excess, t,
                       [&](std::size_t j) { return refine_crossing(analytic_at, lambdas, t, j); });
            std::tie(threshold.infinite_lower, threshold.infinite_upper) =
                window(lambdas, infinite_excess, t,
                       [&](std::size_t j) { return refine_crossing(infinite_at, lambdas, t, j); });
            std::tie(threshold.fem_lower, threshold.fem_upper) = window(
                lambdas, fem_excess, t,
                [&](std::size_t j) { return interpolate_crossing(lambdas, fem_excess, t, j); });
            result.thresholds.push_back(threshold);
          }
        }
      }
    }
  }
  return result;
}

}  // namespace beamlqr::studies
