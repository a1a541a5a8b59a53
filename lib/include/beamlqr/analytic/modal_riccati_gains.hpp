#pragma once
/// @file
/// Modal Riccati gains of the normalised clamped-clamped beam w_tt = -w_xxxx + u: the
/// paper's gains (eqs. 26-27) and the exact solution of the decoupled 2x2 modal ARE.

#include <array>
#include <string>

namespace beamlqr::analytic {

/// Which quadratic cost the regulator minimises (normalised beam, unit length, EI = rho A = 1).
enum class CostWeighting {
  State,  ///< J = int ( ||w||^2 + ||w_t||^2 + ||u||^2 ) dt, the paper's cost (Section 2)
  Energy  ///< J = int ( ||w_xx||^2 + ||w_t||^2 + ||u||^2 ) dt, the energy norm of the state
          ///< space H_0^2 x L^2 (Curtain & Zwart 2020, Section 2.3)
};

/// Every CostWeighting in declaration order: the one list its names are built from.
inline constexpr std::array<CostWeighting, 2> kCostWeightings = {CostWeighting::State,
                                                                 CostWeighting::Energy};

/// Short name of a CostWeighting: "state" or "energy".
[[nodiscard]] const char* to_string(CostWeighting cost) noexcept;

/// Inverse of to_string(CostWeighting). @throws std::invalid_argument naming the text.
[[nodiscard]] CostWeighting parse_cost_weighting(const std::string& text);

/// Stabilizing solution P = [[p11, p12], [p12, p22]] of the ARE of one unit-norm mode,
///   q'' = -gamma q + u:  A = [[0, 1], [-gamma, 0]], B = [0; 1],
///   Q = diag(q_pos, 1), R = 1, with q_pos = 1 (State) or gamma (Energy);
/// the optimal modal feedback is u = -(p12 q + p22 q').
struct ModalRiccatiGains {
  double p11 = 0.0;  ///< position-position entry (~ gamma for large gamma)
  double p12 = 0.0;  ///< position gain: sqrt(gamma^2 + q_pos) - gamma
  double p22 = 0.0;  ///< velocity gain: sqrt(1 + 2 p12)
};

/// Closed-form stabilizing solution of the 2x2 modal ARE for the modal stiffness
/// gamma = k_n^4 > 0:
///   p12 = q_pos / (hypot(gamma, sqrt(q_pos)) + gamma),  p22 = sqrt(1 + 2 p12),
///   p11 = p22 (gamma + p12),
/// written so that nothing cancels or overflows for gamma up to 1e150.
/// @throws std::invalid_argument unless gamma is finite and positive.
[[nodiscard]] ModalRiccatiGains modal_riccati_gains(double gamma,
                                                    CostWeighting cost = CostWeighting::State);

/// The same mode with the control weighted by c: R = c. Its ARE solution is c times that of
/// Q / c with R = 1, whose entries are returned, so that the optimal feedback is still
/// u = -(p12 q + p22 q'): p12 = q_pos / (c (hypot(gamma, sqrt(q_pos / c)) + gamma)) and
/// p22 = sqrt(1 / c + 2 p12). The position gain depends on c through q_pos / c = 1 / c
/// (State) only, so its kernel's length scale is c^(1/8) (infinite_beam_kernel.hpp).
/// @throws std::invalid_argument unless gamma and c are finite and positive.
[[nodiscard]] ModalRiccatiGains modal_riccati_gains(double gamma, CostWeighting cost,
                                                    double control_weight);

/// The paper's velocity gain beta_n = 1 / ||h_n|| = sqrt(1 + k_n^4) / k_n^2 (paper eq. 26),
/// evaluated as sqrt(1 + 1/gamma) with gamma = k_n^4. It is the weight of the kernel in the
/// unit-norm modes, sum beta_n h^_n(x) h^_n(xi); beta_n -> beta_inf = 1.
/// @throws std::invalid_argument unless gamma is finite and positive.
[[nodiscard]] double paper_velocity_gain(double gamma);

/// The paper's kernel coefficient alpha_n = 1 / ||h_n||^3 = beta_n^3 (paper eq. 27), the weight
/// of eq. 30 with the paper's normalisation ||h_n||^2 = k_n^4 / (1 + k_n^4).
/// @throws std::invalid_argument unless gamma is finite and positive.
[[nodiscard]] double paper_kernel_coefficient(double gamma);

}  // namespace beamlqr::analytic
