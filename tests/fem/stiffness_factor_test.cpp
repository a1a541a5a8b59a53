// K = B^T B for the Hermite beam, and |B q| is the curvature norm of the FEM function.
#include "beamlqr/fem/stiffness_factor.hpp"

#include <Eigen/Dense>
#include <catch2/catch.hpp>
#include <limits>

using namespace beamlqr::fem;

TEST_CASE("the stiffness factor reproduces K for every boundary condition", "[fem]") {
  for (const BoundaryCondition bc :
       {BoundaryCondition::ClampedClamped, BoundaryCondition::ClampedFree,
        BoundaryCondition::PinnedPinned}) {
    for (const int elements : {2, 7, 50}) {
      BeamParameters parameters;
      parameters.elements = elements;
      const BeamModel model(parameters, bc);
      const Eigen::MatrixXd B(stiffness_factor(model));
      REQUIRE(B.rows() == 2 * elements);
      REQUIRE(B.cols() == model.free_dofs());
      const Eigen::MatrixXd K(model.stiffness());
      // Each entry of B^T B sums at most 8 products: rounding of 8 eps of max(|B|^T |B|).
      const double bound = 8 * std::numeric_limits<double>::epsilon() *
                           (B.cwiseAbs().transpose() * B.cwiseAbs()).maxCoeff();
      CAPTURE(to_string(bc), elements);
      CHECK((B.transpose() * B - K).cwiseAbs().maxCoeff() <= bound);
    }
  }
}

TEST_CASE("B q is the curvature: a parabola has constant curvature", "[fem]") {
  // w = x (1 - x) on the pinned-pinned beam (w = 0 at both ends): w'' = -2, so every row of
  // B q is -2 sqrt(EI h / 2).
  BeamParameters parameters;
  parameters.elements = 9;
  parameters.length = 1.0;
  const BeamModel model(parameters, BoundaryCondition::PinnedPinned);
  Eigen::VectorXd q(model.free_dofs());
  for (int node = 0; node <= parameters.elements; ++node) {
    const double x = model.node_position(node);
    const int w = model.free_index(2 * node);
    const int slope = model.free_index(2 * node + 1);
    if (w >= 0) q(w) = x * (1 - x);
    if (slope >= 0) q(slope) = 1 - 2 * x;
  }
  const Eigen::VectorXd curvature = Eigen::MatrixXd(stiffness_factor(model)) * q;
  const double expected =
      -2.0 * std::sqrt(parameters.bending_stiffness() * parameters.element_length() / 2.0);
  CHECK((curvature.array() - expected).abs().maxCoeff() <=
        1e3 * std::numeric_limits<double>::epsilon() * std::abs(expected));
}
