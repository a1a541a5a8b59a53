#pragma once
/// @file
/// Matched performance: the control weight c at which the LQR of the control field with a
/// consistent cost reaches a target slowest decay rate, so that costs, damping models and
/// decentralized laws are compared at the same closed-loop speed rather than at the same
/// numbers a, b, c (whose meaning changes with the cost).

#include "beamlqr/studies/locality_law_study.hpp"

namespace beamlqr::studies {

struct DecayRateCalibrationSpec {
  LocalityLawSpec law;  ///< beam, a, b, m (its Lambda list and damping list are not used)
  fem::FieldCost cost = fem::FieldCost::L2;
  DampingModel damping = DampingModel::modal(5e-5);
  /// sigma, 1/s: by default the slowest decay rate of the paper's distributed LQR (10.02 at
  /// 50 elements, to which sqrt(a/b) = 10 is the limit of the first mode's overdamped root).
  double target_decay_rate = 10.0;
  int elements = 50;  ///< the FEM mesh whose every mode counts
  /// Lambda searched over [min, max] (c over 8 log10(max / min) decades), 32 points per decade.
  double min_locality_number = 0.1;
  double max_locality_number = 1000.0;
};

struct DecayRateCalibration {
  double control_weight = 0.0;   ///< c, SI
  double locality_number = 0.0;  ///< Lambda at c
  double decay_rate = 0.0;       ///< the LQR's slowest decay rate at c, 1/s
  double relative_error = 0.0;   ///< |decay_rate - target| / target
};

/// The largest c (least control authority) whose LQR's slowest decay rate over every mode of
/// the mesh reaches the target: a scan of Lambda from min to max, then TOMS748 on log Lambda
/// between the first two grid points that bracket the target (to 2^-45 relative in Lambda).
/// The decay rate is not monotone in c (the highest modes' rate sqrt(b/c)/2 passes the first
/// mode's sqrt(a/b) limit), hence the first crossing.
/// @throws std::invalid_argument on a target that is not finite and > 0, an empty or
///   reversed Lambda range, or as LocalityLawSpec::validate.
/// @throws beamlqr::NumericalError if no Lambda in the range reaches the target, naming the
///   best decay rate reached and its Lambda.
[[nodiscard]] DecayRateCalibration calibrate_decay_rate(const DecayRateCalibrationSpec& spec);

}  // namespace beamlqr::studies
