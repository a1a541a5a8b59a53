#include "beamlqr/studies/decay_rate_calibration.hpp"

#include <boost/math/tools/roots.hpp>
#include <cmath>
#include <cstdint>
#include <sstream>
#include <string>

#include "beamlqr/core/error.hpp"
#include "beamlqr/fem/beam_model.hpp"
#include "beamlqr/fem/modal_model.hpp"

namespace beamlqr::studies {
namespace {

constexpr int kPointsPerDecade = 32;
constexpr int kToleranceBits = 45;

std::string number(double value) {
  std::ostringstream text;
  text.precision(17);
  text << value;
  return text.str();
}

}  // namespace

DecayRateCalibration calibrate_decay_rate(const DecayRateCalibrationSpec& spec) {
  LocalityLawSpec law = spec.law;
  law.locality_numbers = {spec.min_locality_number};
  law.damping_models = {spec.damping};
  law.costs = {spec.cost};
  law.min_elements = spec.elements;
  law.max_elements = std::max(law.max_elements, 2 * spec.elements);
  law.validate();
  require(std::isfinite(spec.target_decay_rate) && spec.target_decay_rate > 0.0,
          "calibrate_decay_rate: the target decay rate must be finite and > 0, got " +
              number(spec.target_decay_rate));
  require(std::isfinite(spec.min_locality_number) && std::isfinite(spec.max_locality_number) &&
              0.0 < spec.min_locality_number && spec.min_locality_number < spec.max_locality_number,
          "calibrate_decay_rate: the Lambda range needs 0 < min < max, got [" +
              number(spec.min_locality_number) + ", " + number(spec.max_locality_number) + "]");
  fem::BeamParameters beam = law.beam;
  beam.elements = spec.elements;
  const Eigen::VectorXd frequencies = fem::compute_modal_model(fem::BeamModel(beam)).frequencies;
  const auto weight_at = [&](double lambda) { return locality_law_control_weight(law, lambda); };
  const auto rate_at = [&](double lambda) {
    return analytic::optimal_decay_rate(fem_law_modes(law, frequencies, spec.cost, spec.damping,
                                                      analytic::InitialStates::EqualAmplitude,
                                                      weight_at(lambda)));
  };
  const double decades = std::log10(spec.max_locality_number / spec.min_locality_number);
  const int points = std::max(2, static_cast<int>(std::ceil(decades * kPointsPerDecade)) + 1);
  double previous_lambda = spec.min_locality_number;
  double previous_rate = rate_at(previous_lambda);
  require(previous_rate < spec.target_decay_rate,
          "calibrate_decay_rate: the target " + number(spec.target_decay_rate) +
              " 1/s is already reached at the range's smallest Lambda " +
              number(spec.min_locality_number) + " (decay rate " + number(previous_rate) +
              " 1/s): lower min_locality_number");
  double best_rate = previous_rate, best_lambda = previous_lambda;
  for (int j = 1; j < points; ++j) {
    const double lambda = spec.min_locality_number * std::pow(10.0, decades * j / (points - 1));
    const double rate = rate_at(lambda);
    if (rate > best_rate) {
      best_rate = rate;
      best_lambda = lambda;
    }
    if (previous_rate < spec.target_decay_rate && rate >= spec.target_decay_rate) {
      std::uintmax_t iterations = 200;
      const auto [a, b] = boost::math::tools::toms748_solve(
          [&](double log_lambda) { return rate_at(std::exp(log_lambda)) - spec.target_decay_rate; },
          std::log(previous_lambda), std::log(lambda),
          boost::math::tools::eps_tolerance<double>(kToleranceBits), iterations);
      DecayRateCalibration result;
      result.locality_number = std::exp(0.5 * (a + b));
      result.control_weight = weight_at(result.locality_number);
      result.decay_rate = rate_at(result.locality_number);
      result.relative_error =
          std::abs(result.decay_rate - spec.target_decay_rate) / spec.target_decay_rate;
      return result;
    }
    previous_lambda = lambda;
    previous_rate = rate;
  }
  throw NumericalError("calibrate_decay_rate: the target decay rate " +
                       number(spec.target_decay_rate) + " 1/s is unreachable for the " +
                       fem::to_string(spec.cost) + " cost with " + to_string(spec.damping) +
                       " damping: the best reachable is " + number(best_rate) +
                       " 1/s, at Lambda = " + number(best_lambda));
}

}  // namespace beamlqr::studies
