// The damped modal kernel weights of analytic/damped_feedback_kernel.hpp against the FEM LQR of
// a control field with the consistent L2 cost and Rayleigh damping C = alpha M + beta K on the
// normalised beam (EI = rho A = 1, L = 1: SI time is normalised time).
//
// Modal gains of the FEM law. With L = M (control field), Q_q = a M, Q_v = b M, R = c M and
// mass-normalised modes Phi (Phi^T M Phi = I, Phi^T K Phi = Omega^2, Phi^T C Phi = alpha +
// beta Omega^2), q = Phi eta and v = Phi^T M u turn the problem into the damped modes
//   eta_i'' + (alpha + beta omega_i^2) eta_i' + omega_i^2 eta_i = v_i,
//   J = int sum_i (a eta_i^2 + b eta_i'^2 + c v_i^2) dt        (u^T c M u = c |v|^2),
// whose optimal law v = -(G_1 eta + G_2 eta') (diagonal G, damped_mode_lqr at omega_i) is
// u = Phi v = -Phi G_1 Phi^T M q - Phi G_2 Phi^T M q'. So F_2 Phi = Phi G_2 and the modal
// velocity gains are G_2 = Phi^T M F_2 Phi (likewise G_1 from F_1), diagonal.
//
// Tolerance. The FEM gain is the analytic closed form at the FEM frequency omega_i^2 instead of
// k_i^4, so the two differ by the elasticity of the gain times the relative frequency error
// e_i = |omega_i^2 / k_i^4 - 1| (measured with compute_modal_model against
// clamped_clamped_root). With R = b + 2 p12, g = alpha + beta Omega, s = sqrt(g^2 + R/c) and
// w = R / (c (g + s)):  d ln w / d ln Omega = e_R (s + g) / (2 s) - e_g g / s with the
// elasticities e_R = (2 p12 / R) e_p12 in [-1, 0] and e_g = beta Omega / g in [0, 1], so
// |d ln w / d ln Omega| <= 2; the position gain p12 / c has elasticity in [-1, 0]. The checks
// allow (2 or 1) e_i (1 + 1e-2) (the 1e-2 covers the second order in e_i <= 1e-3) plus the
// rounding of the FEM's modal solve, 1e-11 relative at 40 elements (measured against the
// closed form at the FEM's frequency: <= 2e-12 for the velocity gains, 2e-13 for the position
// gains).
#include <Eigen/Dense>
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <string>
#include <vector>

#include "beamlqr/analytic/damped_feedback_kernel.hpp"
#include "beamlqr/analytic/damped_mode_lqr.hpp"
#include "beamlqr/analytic/spectrum.hpp"
#include "beamlqr/control/structural_lqr.hpp"
#include "beamlqr/core/damping_model.hpp"
#include "beamlqr/fem/beam_model.hpp"
#include "beamlqr/fem/consistent_cost.hpp"
#include "beamlqr/fem/modal_model.hpp"
#include "beamlqr/fem/stiffness_factor.hpp"

namespace {

using beamlqr::DampingModel;
using beamlqr::analytic::CostWeighting;
using beamlqr::analytic::damped_feedback_kernel_weights;
using beamlqr::analytic::FeedbackKernel;
using beamlqr::analytic::ModalKernelWeights;

constexpr int kElements = 40;
constexpr int kModes = 10;
constexpr double kRounding = 1e-11;  // relative rounding of the FEM's modal gains (header)

struct FemModalGains {
  Eigen::MatrixXd position;  // G_1 = Phi^T M F_1 Phi
  Eigen::MatrixXd velocity;  // G_2 = Phi^T M F_2 Phi
};

FemModalGains fem_modal_gains(const beamlqr::fem::BeamModel& model,
                              const beamlqr::fem::ModalModel& modal,
                              const beamlqr::fem::FieldCostWeights& weights,
                              const DampingModel& damping, bool closed_form) {
  const beamlqr::fem::NodalCost nodal =
      beamlqr::fem::consistent_cost(model, beamlqr::fem::FieldCost::L2, weights);
  beamlqr::control::StructuralSystem system;
  system.mass = Eigen::MatrixXd(model.mass());
  system.stiffness = Eigen::MatrixXd(model.stiffness());
  system.damping = damping.alpha * system.mass + damping.beta * system.stiffness;
  system.input = beamlqr::fem::control_field_input_matrix(model);
  system.stiffness_factor = Eigen::MatrixXd(beamlqr::fem::stiffness_factor(model));
  const beamlqr::control::StructuralCost cost{Eigen::MatrixXd(nodal.displacement),
                                              Eigen::MatrixXd(nodal.velocity),
                                              Eigen::MatrixXd(nodal.control), Eigen::MatrixXd()};
  beamlqr::control::StructuralLqrOptions options;
  options.use_closed_form = closed_form;
  const beamlqr::control::StructuralLqrResult lqr =
      beamlqr::control::structural_lqr(system, cost, options);
  CHECK(lqr.closed_form == closed_form);
  const Eigen::MatrixXd mass_phi = system.mass * modal.shapes;
  return {mass_phi.transpose() * lqr.displacement_gain * modal.shapes,
          mass_phi.transpose() * lqr.velocity_gain * modal.shapes};
}

}  // namespace

TEST_CASE("the FEM's modal LQR gains with Rayleigh damping are the analytic damped weights",
          "[fem][kernel][damping]") {
  const beamlqr::fem::BeamModel model(beamlqr::fem::normalized_beam_parameters(kElements));
  beamlqr::fem::ModalOptions modal_options;
  modal_options.modes = kModes;
  const beamlqr::fem::ModalModel modal = beamlqr::fem::compute_modal_model(model, modal_options);

  // The FEM's relative error in omega_i^2 on these modes at this mesh.
  std::vector<double> frequency_error(kModes);
  for (int i = 0; i < kModes; ++i) {
    const double k = beamlqr::analytic::clamped_clamped_root(i + 1);
    const double omega2 = modal.frequencies(i) * modal.frequencies(i);
    frequency_error[i] = std::abs(omega2 / ((k * k) * (k * k)) - 1.0);
  }
  // h^4 convergence of the cubic Hermite element: measured 2.7e-7 at mode 1, 6.3e-4 at mode 10.
  CHECK(frequency_error[kModes - 1] < 1e-3);
  CHECK(frequency_error[kModes - 1] > 1e-6);

  const beamlqr::fem::FieldCostWeights weights{1.5, 0.5, 2.0};
  for (const DampingModel& damping :
       {DampingModel::external(0.3), DampingModel::kelvin_voigt(0.01),
        DampingModel::rayleigh(0.3, 0.01), DampingModel::external(20.0),
        DampingModel::kelvin_voigt(1e-3)}) {
    const ModalKernelWeights velocity = damped_feedback_kernel_weights(
        FeedbackKernel::Velocity, CostWeighting::State, weights.displacement, weights.velocity,
        weights.control, damping, kModes);
    const ModalKernelWeights position = damped_feedback_kernel_weights(
        FeedbackKernel::Position, CostWeighting::State, weights.displacement, weights.velocity,
        weights.control, damping, kModes);
    for (const bool closed_form : {true, false}) {
      INFO(beamlqr::to_string(damping) << (closed_form ? " closed form" : " coupled CARE"));
      const FemModalGains fem = fem_modal_gains(model, modal, weights, damping, closed_form);
      // Diagonal: the modes decouple, to rounding relative to the largest gain in the energy
      // coordinates z = (Omega eta, eta') that structural_lqr solves in, where the position gains
      // are G_1 Omega^-1 (the coupled CARE leaves ~ 1e-12 absolute in G_1 between the upper
      // modes, 4e-11 of max |G_2|; measured in z: <= 6e-14 for G_1, 1.3e-13 for G_2).
      const Eigen::MatrixXd position_z =
          fem.position * modal.frequencies.cwiseInverse().asDiagonal();
      const double largest =
          std::max(fem.velocity.cwiseAbs().maxCoeff(), position_z.cwiseAbs().maxCoeff());
      const auto off_diagonal = [](const Eigen::MatrixXd& gains) {
        return (gains - Eigen::MatrixXd(gains.diagonal().asDiagonal())).cwiseAbs().maxCoeff();
      };
      CHECK(off_diagonal(fem.velocity) <= kRounding * largest);
      CHECK(off_diagonal(position_z) <= kRounding * largest);
      double worst_velocity = 0.0;
      double worst_position = 0.0;
      for (int i = 0; i < kModes; ++i) {
        // The closed form at the FEM's own frequency: agreement to rounding.
        const double omega2 = modal.frequencies(i) * modal.frequencies(i);
        const beamlqr::analytic::DampedModeRiccati at_fem = beamlqr::analytic::damped_mode_lqr(
            {omega2, damping.modal_coefficient(modal.frequencies(i)), weights.displacement,
             weights.velocity, weights.control});
        CHECK(std::abs(fem.velocity(i, i) / at_fem.velocity_gain - 1) <= kRounding);
        CHECK(std::abs(fem.position(i, i) / at_fem.position_gain - 1) <= kRounding);
        // The analytic weight at the analytic k_n: to the FEM's frequency error.
        const double velocity_error = std::abs(fem.velocity(i, i) / velocity.weights(i) - 1);
        const double position_error = std::abs(fem.position(i, i) / position.weights(i) - 1);
        INFO("mode " << i + 1 << ": frequency error " << frequency_error[i] << ", velocity gain "
                     << velocity_error << ", position gain " << position_error);
        CHECK(velocity_error <= 2 * frequency_error[i] * 1.01 + kRounding);
        CHECK(position_error <= frequency_error[i] * 1.01 + kRounding);
        worst_velocity = std::max(worst_velocity, velocity_error / frequency_error[i]);
        worst_position = std::max(worst_position, position_error / frequency_error[i]);
      }
      // Measured: the Kelvin-Voigt and Rayleigh velocity gains and every position
      // gain have elasticity ~ -1 (w ~ 1 / Omega), so the ratio is ~ 1; the external
      // ones much less.
      CAPTURE(worst_velocity, worst_position);
      CHECK(worst_velocity <= 2.02);
      CHECK(worst_position <= 1.01);
    }
  }
}
