// Sensors and process noise: node readings, mode shapes read by Hermite interpolation, the
// patch as a slope difference, the consistent field weights, and every error path.
#include "beamlqr/fem/sensors.hpp"

#include <Eigen/Cholesky>
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "beamlqr/fem/loads.hpp"
#include "beamlqr/fem/modal_state_space.hpp"
#include "fem/modal_rounding.hpp"

namespace {

using beamlqr::fem::BeamModel;
using beamlqr::fem::BeamParameters;
using beamlqr::fem::BoundaryCondition;
using beamlqr::fem::ModalModel;
using beamlqr::fem::PatchSensor;
using beamlqr::fem::PointSensor;
using beamlqr::fem::SensorLayout;
using beamlqr::fem::SensorOutput;
using beamlqr::fem::SensorQuantity;
using Catch::Matchers::Contains;
using Eigen::MatrixXd;

constexpr double kEpsilon = std::numeric_limits<double>::epsilon();

BeamModel beam(int elements, BoundaryCondition condition = BoundaryCondition::ClampedClamped) {
  BeamParameters parameters;  // Table 1
  parameters.elements = elements;
  return BeamModel(parameters, condition);
}

template <class Call>
std::string invalid_argument_message(Call&& call) {
  try {
    call();
  } catch (const std::invalid_argument& error) {
    return error.what();
  }
  return "no exception";
}

}  // namespace

TEST_CASE("a sensor at a node reads that node's DOF exactly", "[sensors]") {
  const BoundaryCondition condition =
      GENERATE(BoundaryCondition::ClampedClamped, BoundaryCondition::ClampedFree,
               BoundaryCondition::PinnedPinned);
  const BeamModel model = beam(8, condition);
  for (int node = 0; node <= 8; ++node) {
    const double x = model.node_position(node);
    for (const SensorQuantity quantity :
         {SensorQuantity::Displacement, SensorQuantity::Slope, SensorQuantity::Velocity}) {
      const int local = quantity == SensorQuantity::Slope ? 1 : 0;
      const int free = model.free_index(2 * node + local);
      if (free < 0) continue;  // held by the support: refused, tested below
      const MatrixXd row = point_sensor_matrix(model, quantity, {x});
      MatrixXd unit = MatrixXd::Zero(1, model.free_dofs());
      unit(0, free) = 1.0;
      CAPTURE(to_string(condition), node, to_string(quantity));
      CHECK(row == unit);
    }
  }
}

TEST_CASE("a sensor reads the mode shape's Hermite interpolant", "[sensors]") {
  const BeamModel model = beam(10);
  const ModalModel modal = compute_modal_model(model);
  const double h = model.parameters().element_length();
  const std::vector<double> positions = {0.37 * h, 3.5 * h, 7.81 * h, 9.2 * h};
  const MatrixXd displacement = point_sensor_matrix(model, SensorQuantity::Displacement, positions);
  const MatrixXd slope = point_sensor_matrix(model, SensorQuantity::Slope, positions);
  for (const Eigen::Index mode : {Eigen::Index(0), Eigen::Index(4), Eigen::Index(11)}) {
    const Eigen::VectorXd phi = modal.shapes.col(mode);
    const double scale = phi.cwiseAbs().maxCoeff();
    const Eigen::VectorXd w = interpolate_deflection(model, phi, positions);
    // The same shape functions, summed in another order: a few roundings of max |phi|.
    CHECK((displacement * phi - w).cwiseAbs().maxCoeff() <= 8 * kEpsilon * scale);
    // The slope against the derivative of the interpolant: on one element w is a cubic, so
    // Richardson's (4 D(d/2) - D(d)) / 3 of central differences D is exact, up to the
    // rounding of w (eps max |w| per value, amplified ~ 4/d by the differences).
    const double d = 0.2 * h;
    for (std::size_t i = 0; i < positions.size(); ++i) {
      const auto central = [&](double step) {
        const Eigen::VectorXd values =
            interpolate_deflection(model, phi, {positions[i] - step / 2, positions[i] + step / 2});
        return (values(1) - values(0)) / step;
      };
      const double derivative = (4 * central(d / 2) - central(d)) / 3;
      CAPTURE(mode, positions[i]);
      CHECK(std::abs(slope.row(static_cast<Eigen::Index>(i)).dot(phi) - derivative) <=
            64 * kEpsilon * scale / d);
    }
  }
}

TEST_CASE("the patch sensor is the difference of two slope sensors", "[sensors]") {
  const BeamModel model = beam(10);
  const double h = model.parameters().element_length();
  const double start = GENERATE(0.0, 1.3, 2.0) * h;
  const double end = start + 2.75 * h;
  const Eigen::RowVectorXd patch = patch_sensor_row(model, start, end);
  if (start == 0.0) {
    // The clamped end holds w' = 0 (a slope sensor there is refused): the patch reads w'(end).
    CHECK(patch == point_sensor_matrix(model, SensorQuantity::Slope, {end}).row(0));
  } else {
    const MatrixXd slopes = point_sensor_matrix(model, SensorQuantity::Slope, {start, end});
    CHECK(patch == slopes.row(1) - slopes.row(0));
  }
  // Its reading of a shape is int w'' over the patch, w'(end) - w'(start), nonzero for mode 1.
  const ModalModel modal = compute_modal_model(model);
  CHECK(std::abs(patch.dot(modal.shapes.col(0))) > 0.0);
}

TEST_CASE("sensor_output places each reading in its half of the modal state", "[sensors]") {
  const BeamModel model = beam(12);
  const ModalModel modal = compute_modal_model(model);
  const double L = model.parameters().length;
  SensorLayout layout;
  layout.points = {{SensorQuantity::Displacement, L / 3, 2.0},
                   {SensorQuantity::Velocity, L / 3, 3.0},
                   {SensorQuantity::Slope, 0.6 * L, 5.0}};
  layout.patches = {{0.1 * L, 0.3 * L, 7.0}};
  const SensorOutput output = sensor_output(model, modal, layout);
  const Eigen::Index m = modal.shapes.cols();
  REQUIRE(output.C.rows() == 4);
  REQUIRE(output.C.cols() == 2 * m);
  const MatrixXd w_row = point_sensor_matrix(model, SensorQuantity::Displacement, {L / 3});
  const MatrixXd slope_row = point_sensor_matrix(model, SensorQuantity::Slope, {0.6 * L});
  const Eigen::RowVectorXd patch = patch_sensor_row(model, 0.1 * L, 0.3 * L);
  CHECK(output.C.block(0, 0, 1, m) == w_row * modal.shapes);
  CHECK(output.C.block(0, m, 1, m).isZero(0.0));
  CHECK(output.C.block(1, 0, 1, m).isZero(0.0));
  CHECK(output.C.block(1, m, 1, m) == w_row * modal.shapes);
  CHECK(output.C.block(2, 0, 1, m) == slope_row * modal.shapes);
  CHECK(output.C.block(3, 0, 1, m) == patch * modal.shapes);
  CHECK(output.C.block(2, m, 2, m).isZero(0.0));
  MatrixXd V = MatrixXd::Zero(4, 4);
  V.diagonal() << 2.0, 3.0, 5.0, 7.0;
  CHECK(output.V == V);
  // A full covariance replaces the intensities.
  MatrixXd correlated(4, 4);
  correlated << 2, 0.5, 0, 0,  //
      0.5, 3, 0, 0,            //
      0, 0, 5, 0,              //
      0, 0, 0, 7;
  layout.noise_covariance = correlated;
  CHECK(sensor_output(model, modal, layout).V == correlated);
}

TEST_CASE("sensing and force-noise fields carry the consistent weight M", "[sensors]") {
  // Mass-normalised shapes: C^T V^-1 C = [Phi^T M; 0] (v M)^-1 [M Phi, 0] = diag(I, 0) / v and
  // G W G^T = diag(0, Phi^T M Phi w) = w diag(0, I), to the modes' M-orthogonality.
  const BeamModel model = beam(8);
  const ModalModel modal = compute_modal_model(model);
  const Eigen::Index m = modal.shapes.cols();
  const double v = 0.25, w = 4.0;
  const SensorOutput field = sensing_field(model, modal, SensorQuantity::Displacement, v);
  CHECK(field.V == v * MatrixXd(model.mass()));
  const MatrixXd information = field.C.transpose() * field.V.llt().solve(field.C);
  const beamlqr::fem::ProcessNoise noise = force_noise_field(model, modal, w);
  CHECK(noise.W == w * MatrixXd(model.mass()));
  const MatrixXd intensity = noise.G * noise.W * noise.G.transpose();
  for (Eigen::Index i = 0; i < m; ++i) {
    for (Eigen::Index j = 0; j < m; ++j) {
      // The orthogonality bound, and the Cholesky solve with M (condition ~ 1e3 at the DOF
      // scaling h^2 of 8 elements: n eps cond(M) relative, covered by the factor 16).
      const double tolerance = 16 * beamlqr::test::mass_orthogonality_tolerance(modal, i, j);
      const double delta = i == j ? 1.0 : 0.0;
      CAPTURE(i, j);
      CHECK(std::abs(v * information(i, j) - delta) <= tolerance);
      CHECK(std::abs(information(m + i, m + j)) == 0.0);
      CHECK(std::abs(intensity(m + i, m + j) / w - delta) <= tolerance);
      CHECK(intensity(i, j) == 0.0);
    }
  }
  const SensorOutput velocity = sensing_field(model, modal, SensorQuantity::Velocity, v);
  CHECK(velocity.C.block(0, m, model.free_dofs(), m) == field.C.block(0, 0, model.free_dofs(), m));
  CHECK(velocity.C.block(0, 0, model.free_dofs(), m).isZero(0.0));
}

TEST_CASE("point disturbances enter as point forces", "[sensors]") {
  const BeamModel model = beam(10);
  const ModalModel modal = compute_modal_model(model);
  const double L = model.parameters().length;
  const std::vector<double> positions = {L / 3, L / 2};
  const beamlqr::fem::ProcessNoise noise = point_disturbances(model, modal, positions, {2.0, 3.0});
  CHECK(noise.G == modal_state_space(modal, point_force_matrix(model, positions)).B);
  MatrixXd W = MatrixXd::Zero(2, 2);
  W.diagonal() << 2.0, 3.0;
  CHECK(noise.W == W);
}

TEST_CASE("sensor_quantity names", "[sensors]") {
  for (const SensorQuantity quantity : beamlqr::fem::kSensorQuantities) {
    CHECK(beamlqr::fem::parse_sensor_quantity(to_string(quantity)) == quantity);
  }
  CHECK_THAT(invalid_argument_message([] { (void)beamlqr::fem::parse_sensor_quantity("strain"); }),
             Contains("unknown sensor quantity 'strain'"));
}

TEST_CASE("bad sensor input is refused, naming it", "[sensors]") {
  const BeamModel model = beam(10);
  const BeamModel pinned = beam(10, BoundaryCondition::PinnedPinned);
  const ModalModel modal = compute_modal_model(model);
  const double L = model.parameters().length;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const auto point = [&](SensorQuantity quantity, std::vector<double> x, const BeamModel& m) {
    return invalid_argument_message([&] { (void)point_sensor_matrix(m, quantity, x); });
  };
  CHECK_THAT(point(SensorQuantity::Displacement, {-0.01}, model),
             Contains("point_sensor_matrix: position must be in [0, L]"));
  CHECK_THAT(point(SensorQuantity::Slope, {1.5 * L}, model), Contains("must be in [0, L]"));
  CHECK_THAT(point(SensorQuantity::Velocity, {nan}, model), Contains("must be in [0, L]"));
  CHECK_THAT(point(SensorQuantity::Displacement, {0.0}, model),
             Contains("a displacement sensor at 0 m, a supported end"));
  CHECK_THAT(point(SensorQuantity::Velocity, {L}, model), Contains("reads zero identically"));
  CHECK_THAT(point(SensorQuantity::Slope, {L}, model), Contains("a slope sensor at"));
  CHECK_THAT(point(SensorQuantity::Displacement, {0.0}, pinned), Contains("reads zero"));
  // A pinned end holds w, not w': its slope is a reading.
  CHECK(point(SensorQuantity::Slope, {0.0}, pinned) == "no exception");
  CHECK_THAT(point(SensorQuantity::Velocity, {L / 2, L / 3, L / 2}, model),
             Contains("repeated velocity sensor position"));

  const auto patch = [&](double start, double end) {
    return invalid_argument_message([&] { (void)patch_sensor_row(model, start, end); });
  };
  CHECK_THAT(patch(0.5, 0.2), Contains("patch_sensor_row: a patch needs start < end"));
  CHECK_THAT(patch(0.3, 0.3), Contains("needs start < end"));
  CHECK_THAT(patch(0.0, 2 * L), Contains("must be in [0, L]"));
  CHECK_THAT(patch(0.0, L), Contains("between two clamped ends and reads zero identically"));
  CHECK(patch(0.0, L / 2) == "no exception");

  const auto output = [&](const SensorLayout& layout) {
    return invalid_argument_message([&] { (void)sensor_output(model, modal, layout); });
  };
  CHECK_THAT(output(SensorLayout{}), Contains("sensor_output: the layout has no sensor"));
  SensorLayout repeated;
  repeated.points = {{SensorQuantity::Displacement, L / 2, 1.0},
                     {SensorQuantity::Velocity, L / 2, 1.0},
                     {SensorQuantity::Displacement, L / 2, 2.0}};
  CHECK_THAT(output(repeated), Contains("repeated displacement sensor at"));
  SensorLayout repeated_patch;
  repeated_patch.patches = {{0.1, 0.2, 1.0}, {0.1, 0.2, 1.0}};
  CHECK_THAT(output(repeated_patch), Contains("repeated patch"));
  for (const double intensity : {0.0, -1.0, nan, std::numeric_limits<double>::infinity()}) {
    SensorLayout bad;
    bad.points = {{SensorQuantity::Displacement, L / 2, 1.0}};
    bad.patches = {{0.1, 0.2, intensity}};
    CHECK_THAT(output(bad), Contains("the noise intensity of sensor 1 must be finite and > 0"));
  }
  SensorLayout correlated;
  correlated.points = {{SensorQuantity::Displacement, L / 3, 1.0},
                       {SensorQuantity::Velocity, L / 3, 1.0}};
  correlated.noise_covariance = MatrixXd::Ones(2, 2);
  CHECK_THAT(output(correlated), Contains("noise_covariance (the sensor noise intensity V) is "
                                          "singular or not positive definite"));
  correlated.noise_covariance = MatrixXd::Identity(3, 3);
  CHECK_THAT(output(correlated), Contains("noise_covariance must be 2 x 2"));
  correlated.noise_covariance = MatrixXd::Identity(2, 2);
  correlated.noise_covariance(0, 1) = 0.5;
  CHECK_THAT(output(correlated), Contains("noise_covariance is not symmetric"));
  correlated.noise_covariance(0, 1) = nan;
  CHECK_THAT(output(correlated), Contains("noise_covariance has non-finite entries"));
  ModalModel wrong = modal;
  wrong.shapes = MatrixXd::Identity(4, 2);
  CHECK_THAT(invalid_argument_message([&] { (void)sensor_output(model, wrong, repeated); }),
             Contains("the modal shapes must have 18 rows"));

  CHECK_THAT(invalid_argument_message(
                 [&] { (void)sensing_field(model, modal, SensorQuantity::Slope, 1.0); }),
             Contains("sensing_field: a sensing field reads displacement or velocity"));
  CHECK_THAT(invalid_argument_message(
                 [&] { (void)sensing_field(model, modal, SensorQuantity::Displacement, 0.0); }),
             Contains("sensing_field: noise_intensity must be finite and > 0"));
  CHECK_THAT(invalid_argument_message([&] { (void)force_noise_field(model, modal, nan); }),
             Contains("force_noise_field: intensity must be finite and > 0"));
  const auto disturbances = [&](std::vector<double> x, std::vector<double> w) {
    return invalid_argument_message([&] { (void)point_disturbances(model, modal, x, w); });
  };
  CHECK_THAT(disturbances({}, {}), Contains("point_disturbances: no disturbance position"));
  CHECK_THAT(disturbances({0.2, 0.3}, {1.0}), Contains("2 positions but 1 intensities"));
  CHECK_THAT(disturbances({0.2}, {-1.0}),
             Contains("the intensity of disturbance 0 must be finite and > 0"));
  CHECK_THAT(disturbances({0.2, 0.2}, {1.0, 1.0}), Contains("repeated disturbance position"));
  CHECK_THAT(disturbances({0.0}, {1.0}), Contains("supported end"));
}
