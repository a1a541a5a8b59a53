// The FEM feedback kernel: it reproduces the control law it is read from, the discrete
// identity reproduces the FEM space, and the fitted delta weight of a multiple of the identity.
#include "beamlqr/fem/feedback_kernel.hpp"

#include <Eigen/Dense>
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <vector>

#include "beamlqr/fem/consistent_cost.hpp"
#include "beamlqr/fem/loads.hpp"

using namespace beamlqr::fem;

namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();

// 4-point Gauss-Legendre on every element: exact for the degree-6 products psi_i psi_j.
struct Quadrature {
  std::vector<double> points;
  Eigen::VectorXd weights;
};

Quadrature element_gauss(const BeamModel& model) {
  const double a = std::sqrt(3.0 / 7.0 - 2.0 / 7.0 * std::sqrt(6.0 / 5.0));
  const double b = std::sqrt(3.0 / 7.0 + 2.0 / 7.0 * std::sqrt(6.0 / 5.0));
  const double wa = (18.0 + std::sqrt(30.0)) / 36.0;
  const double wb = (18.0 - std::sqrt(30.0)) / 36.0;
  const double nodes[4] = {-b, -a, a, b};
  const double weights[4] = {wb, wa, wa, wb};
  Quadrature q;
  std::vector<double> w;
  const int elements = model.parameters().elements;
  for (int e = 0; e < elements; ++e) {
    const double left = model.node_position(e);
    const double half = (model.node_position(e + 1) - left) / 2.0;
    for (int g = 0; g < 4; ++g) {
      q.points.push_back(left + half * (nodes[g] + 1.0));
      w.push_back(half * weights[g]);
    }
  }
  q.weights = Eigen::Map<Eigen::VectorXd>(w.data(), static_cast<Eigen::Index>(w.size()));
  return q;
}

}  // namespace

TEST_CASE("the FEM kernel integrated against a FEM state is the control law", "[fem]") {
  for (const int elements : {4, 15, 40}) {
    BeamParameters parameters;  // SI beam (Table 1): rho A != 1 enters C = rho A F M^-1
    parameters.elements = elements;
    const BeamModel model(parameters);
    const Eigen::Index n = model.free_dofs();
    const Eigen::MatrixXd F = Eigen::MatrixXd::Random(n, n);
    const Eigen::VectorXd q = Eigen::VectorXd::Random(n);
    const FemFeedbackKernel kernel = fem_feedback_kernel(model, F);
    const Quadrature quad = element_gauss(model);
    const std::vector<double> x = {0.0, 0.123, parameters.length / 3, model.node_position(1),
                                   parameters.length};
    // int K_h(x, xi) w_h(xi) dxi versus psi(x)^T F q.
    const Eigen::MatrixXd K = evaluate_fem_kernel(model, kernel.coefficients, x, quad.points);
    const Eigen::VectorXd w = deflection_basis_matrix(model, quad.points) * q;
    const Eigen::VectorXd integral = K * quad.weights.cwiseProduct(w);
    const Eigen::VectorXd law = deflection_basis_matrix(model, x) * F * q;
    // The Cholesky solve with M is backward stable; M's condition (its DOFs differ by h^2)
    // enters through C = rho A F M^-1 and returns through the Gram matrix of the quadrature:
    // rounding of n eps |psi| |F| |q| times cond(M) in the scaled norm, here < 1e3.
    const double scale = F.cwiseAbs().maxCoeff() * q.cwiseAbs().sum();
    CHECK((integral - law).cwiseAbs().maxCoeff() <= 1e3 * static_cast<double>(n) * kEps * scale);

    // The discrete identity reproduces the FEM function: int D_h(x, xi) w_h(xi) dxi = w_h(x).
    const Eigen::MatrixXd D =
        evaluate_fem_kernel(model, discrete_identity_coefficients(model), x, quad.points);
    const Eigen::VectorXd projected = D * quad.weights.cwiseProduct(w);
    const Eigen::VectorXd exact = deflection_basis_matrix(model, x) * q;
    CHECK((projected - exact).cwiseAbs().maxCoeff() <=
          1e3 * static_cast<double>(n) * kEps * q.cwiseAbs().sum());
  }
}

TEST_CASE("the fitted delta weight of w times the identity is w", "[fem]") {
  const BeamModel model(normalized_beam_parameters(30));
  const Eigen::Index n = model.free_dofs();
  for (const double w : {1.0, std::sqrt(2.0), 0.5, 1e-8}) {
    // u = -w q: C = w D, so tr(C K) / tr(D K) = w.
    const FemFeedbackKernel kernel =
        fem_feedback_kernel(model, w * Eigen::MatrixXd::Identity(n, n));
    CHECK(kernel.fitted_delta_weight == Approx(w).epsilon(100 * static_cast<double>(n) * kEps));
  }
}

TEST_CASE("fem_feedback_kernel rejects blocks of the wrong size or with NaN", "[fem]") {
  const BeamModel model(normalized_beam_parameters(5));
  const Eigen::Index n = model.free_dofs();
  CHECK_THROWS_WITH(fem_feedback_kernel(model, Eigen::MatrixXd::Zero(n, n + 1)),
                    Catch::Contains("must be " + std::to_string(n) + " x " + std::to_string(n)));
  Eigen::MatrixXd bad = Eigen::MatrixXd::Zero(n, n);
  bad(1, 2) = std::nan("");
  CHECK_THROWS_WITH(fem_feedback_kernel(model, bad), Catch::Contains("non-finite"));
  CHECK_THROWS_WITH(evaluate_fem_kernel(model, Eigen::MatrixXd::Zero(n, n), {0.5}, {1.5}),
                    Catch::Contains("position must be in [0, L]"));
}
