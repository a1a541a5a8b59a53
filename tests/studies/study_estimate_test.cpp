// The studies' estimates (studies/study_estimate.hpp): the highest mesh frequency they count
// periods of, against the modal solve; the memory as the closed form of its matrices and
// response samples; the time's parts (layout, controller, saturation, cross-check window) as
// documented; the locality sweep as the sum of its runs, which its progress line relies on.
#include "beamlqr/studies/study_estimate.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <limits>

#include "beamlqr/fem/beam_model.hpp"
#include "beamlqr/fem/modal_model.hpp"

using beamlqr::studies::estimate;
using beamlqr::studies::LocalityStudySpec;
using beamlqr::studies::LqrStudySpec;
using beamlqr::studies::StudyEstimate;

namespace {

// The estimates add and multiply a handful of doubles: a few roundings of each term.
constexpr double kArithmetic = 16 * std::numeric_limits<double>::epsilon();

}  // namespace

TEST_CASE("highest_mode_frequency bounds the mesh's highest frequency from above",
          "[studies][estimate]") {
  for (const int elements : {10, 50}) {
    beamlqr::fem::BeamParameters parameters;
    parameters.elements = elements;
    const beamlqr::fem::BeamModel model(parameters);
    const double omega_max = beamlqr::fem::compute_modal_model(model).frequencies.maxCoeff();
    const double bound = beamlqr::studies::highest_mode_frequency(parameters);
    CAPTURE(elements, omega_max, bound);
    CHECK(bound >= omega_max);
    // The limit is approached like N_e^-2: 4 % above at 10 elements, 0.15 % at 50.
    CHECK(bound <= omega_max * (1.0 + 5.0 / (elements * elements)));
  }
}

TEST_CASE("the LQR study's memory is its matrices and response samples", "[studies][estimate]") {
  LqrStudySpec spec;
  spec.setup.parameters.elements = 20;
  spec.response.samples = 301;
  const double states = 4.0 * 21;  // 4 (N_e + 1)
  const double matrices = 12 * 8 * (2 * states) * (2 * states);
  const double responses = 3 * 8 * 301 * (2 * states + 21);
  CHECK(estimate(spec).bytes == Approx(matrices + responses).epsilon(kArithmetic));
  CHECK(beamlqr::studies::dense_lqr_bytes(20) == Approx(matrices).epsilon(kArithmetic));
}

TEST_CASE("the LQR study's time: layout, controller, saturation and cross-check window",
          "[studies][estimate]") {
  LqrStudySpec nodal;
  nodal.setup.parameters.elements = 30;
  const StudyEstimate base = estimate(nodal);
  CHECK(base.seconds > 0.0);

  // Point forces and the collocated controller scale the dense term only: the other terms
  // cancel in a difference, and the ratio of the two differences is that of the factors
  // (1.4 - 1) / (1.4 * 2.2 - 1).
  LqrStudySpec point = nodal;
  point.setup.layout = beamlqr::studies::PointForces{};
  LqrStudySpec collocated = point;
  collocated.controller = beamlqr::studies::CollocatedController{};
  const double point_extra = estimate(point).seconds - base.seconds;
  const double collocated_extra = estimate(collocated).seconds - base.seconds;
  REQUIRE(point_extra > 0.0);
  CHECK(point_extra / collocated_extra == Approx(0.4 / (1.4 * 2.2 - 1.0)).epsilon(1e-12));

  // A saturation limit adds the rk8pd integration, proportional to the horizon.
  LqrStudySpec saturated = nodal;
  saturated.saturation_limit = 0.01;
  const double one_horizon = estimate(saturated).seconds - base.seconds;
  CHECK(one_horizon > 0.0);
  saturated.response.horizon_s *= 3;
  nodal.response.horizon_s *= 3;
  CHECK(estimate(saturated).seconds - estimate(nodal).seconds ==
        Approx(3 * one_horizon).epsilon(1e-9));

  // The cross-check counts periods of the highest mode up to the window's maximum: beyond
  // it a longer window costs nothing more.
  LqrStudySpec fine;
  fine.setup.parameters.elements = 200;
  LqrStudySpec longer = fine;
  longer.cross_check_window_s *= 10;
  CHECK(estimate(longer).seconds == estimate(fine).seconds);
  LqrStudySpec coarse;
  coarse.setup.parameters.elements = 5;
  LqrStudySpec coarse_longer = coarse;
  coarse_longer.cross_check_window_s *= 2;
  CHECK(estimate(coarse_longer).seconds > estimate(coarse).seconds);
}

TEST_CASE("the locality sweep is estimated as the sum of its runs", "[studies][estimate]") {
  LocalityStudySpec spec;
  spec.elements = {10, 30};
  double runs = 0.0;
  for (const auto& locality_case : spec.cases) {
    for (const int elements : spec.elements) {
      LocalityStudySpec one = spec;
      one.cases = {locality_case};
      one.elements = {elements};
      runs += estimate(one).seconds;
    }
  }
  const StudyEstimate sweep = estimate(spec);
  CHECK(sweep.seconds ==
        Approx(runs).epsilon(kArithmetic * static_cast<double>(spec.cases.size())));
  // The runs come one after another: the peak is the largest mesh's dense LQR.
  CHECK(sweep.bytes == beamlqr::studies::dense_lqr_bytes(30));
}
