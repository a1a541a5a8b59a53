#include "beamlqr/analytic/modal_riccati_gains.hpp"

#include <cmath>
#include <string>

#include "beamlqr/core/error.hpp"
#include "beamlqr/core/name_table.hpp"

namespace beamlqr::analytic {
namespace {

void require_modal_stiffness(double gamma, const char* function) {
  require(std::isfinite(gamma) && gamma > 0.0,
          std::string(function) + ": the modal stiffness gamma must be finite and positive, got " +
              std::to_string(gamma));
}

}  // namespace

const char* to_string(CostWeighting cost) noexcept {
  return cost == CostWeighting::State ? "state" : "energy";
}

CostWeighting parse_cost_weighting(const std::string& text) {
  return parse_name(text, kCostWeightings, "cost");
}

// Derivation. In the unit-norm modes, w = sum q_n h^_n, the beam, the state cost and the
// energy cost decouple: q'' = -gamma q + u with A = [[0, 1], [-gamma, 0]], B = [0; 1],
// Q = diag(q_pos, 1), R = 1. With P = [[p11, p12], [p12, p22]] the ARE
// A^T P + P A - P B B^T P + Q = 0 reads entrywise
//   (1,1):  -2 gamma p12 - p12^2 + q_pos = 0   =>  p12 = -gamma +- sqrt(gamma^2 + q_pos),
//   (2,2):   2 p12 - p22^2 + 1 = 0            =>  p22 = +- sqrt(1 + 2 p12),
//   (1,2):   p11 - gamma p22 - p12 p22 = 0     =>  p11 = p22 (gamma + p12).
// The closed loop A - B B^T P = [[0, 1], [-(gamma + p12), -p22]] is Hurwitz iff
// gamma + p12 > 0 and p22 > 0, which selects the + roots (the - root of p12 gives
// gamma + p12 = -sqrt(gamma^2 + q_pos) < 0). The pair (A, B) is controllable and (A, Q^1/2)
// observable, so this stabilizing solution is the unique positive definite one.
// p12 = sqrt(gamma^2 + q_pos) - gamma is evaluated as q_pos / (sqrt(gamma^2 + q_pos) + gamma),
// which does not cancel, with hypot so that gamma^2 never overflows.
// With R = c the entries of the (1,1) and (2,2) equations are divided by c:
// p12 = (q_pos / c) / (sqrt(gamma^2 + q_pos / c) + gamma), p22 = sqrt(1 / c + 2 p12).
ModalRiccatiGains modal_riccati_gains(double gamma, CostWeighting cost, double control_weight) {
  require_modal_stiffness(gamma, "modal_riccati_gains");
  require(std::isfinite(control_weight) && control_weight > 0.0,
          "modal_riccati_gains: the control weight c must be finite and positive, got " +
              std::to_string(control_weight));
  const double q_pos = (cost == CostWeighting::State ? 1.0 : gamma) / control_weight;
  const double q_vel = 1.0 / control_weight;
  ModalRiccatiGains gains;
  gains.p12 = q_pos / (std::hypot(gamma, std::sqrt(q_pos)) + gamma);
  gains.p22 = std::sqrt(q_vel + 2.0 * gains.p12);
  gains.p11 = gains.p22 * (gamma + gains.p12);
  return gains;
}

ModalRiccatiGains modal_riccati_gains(double gamma, CostWeighting cost) {
  return modal_riccati_gains(gamma, cost, 1.0);
}

double paper_velocity_gain(double gamma) {
  require_modal_stiffness(gamma, "paper_velocity_gain");
  return std::sqrt(1.0 + 1.0 / gamma);
}

double paper_kernel_coefficient(double gamma) {
  require_modal_stiffness(gamma, "paper_kernel_coefficient");
  const double beta = std::sqrt(1.0 + 1.0 / gamma);
  return beta * beta * beta;
}

}  // namespace beamlqr::analytic
