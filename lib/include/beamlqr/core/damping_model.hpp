#pragma once
/// @file
/// The damping of a beam as a model choice. Every model here is diagonal in the undamped
/// modes, x_i'' + gamma_i x_i' + omega_i^2 x_i = v_i, so the modal LQR problems of a control
/// field with a consistent cost stay 2x2 per mode.
///
/// PDE forms (normalised beam, derivations/locality-law.md, Section 4):
///   none           w_tt + w_xxxx = u                              gamma(omega) = 0
///   modal          constant ratio zeta on every mode              gamma(omega) = 2 zeta omega
///                  (the operator 2 zeta A0^(1/2), unbounded)
///   external       viscous, mu w_t                                gamma(omega) = alpha
///   kelvin-voigt   internal, eta w_xxxxt                          gamma(omega) = beta omega^2
///   rayleigh       alpha M + beta K, both of the above            gamma(omega) = alpha + beta
///   omega^2

#include <array>
#include <string>

namespace beamlqr {

enum class DampingKind { None, Modal, External, KelvinVoigt, Rayleigh };

/// Every DampingKind in declaration order: the one list the name table below is built from.
inline constexpr std::array<DampingKind, 5> kDampingKinds = {
    DampingKind::None, DampingKind::Modal, DampingKind::External, DampingKind::KelvinVoigt,
    DampingKind::Rayleigh};

/// "none", "modal", "external", "kelvin-voigt" or "rayleigh".
[[nodiscard]] const char* to_string(DampingKind kind) noexcept;

/// Inverse of to_string(DampingKind). @throws std::invalid_argument naming the text.
[[nodiscard]] DampingKind parse_damping_kind(const std::string& text);

/// A damping model and its coefficients. Units are those of the modes' time: SI (1/s, s) on
/// the FEM beam, normalised time on the analytic beam.
struct DampingModel {
  DampingKind kind = DampingKind::None;
  double ratio = 0.0;  ///< zeta (Modal)
  double alpha = 0.0;  ///< 1/s: the mass-proportional part (External, Rayleigh)
  double beta = 0.0;   ///< s: the stiffness-proportional part (KelvinVoigt, Rayleigh)

  [[nodiscard]] static DampingModel none() { return {}; }
  [[nodiscard]] static DampingModel modal(double zeta);
  [[nodiscard]] static DampingModel external(double alpha);
  [[nodiscard]] static DampingModel kelvin_voigt(double beta);
  [[nodiscard]] static DampingModel rayleigh(double alpha, double beta);

  /// Checks that the coefficients the kind uses are finite and >= 0 and the others are 0.
  /// @throws std::invalid_argument naming the model and the value.
  void validate() const;

  /// gamma(omega), the modal damping coefficient of a mode of frequency omega >= 0 (table
  /// above): twice the modal damping ratio times omega.
  [[nodiscard]] double modal_coefficient(double omega) const noexcept;

  /// The same model on a time axis stretched by `time_scale` (t = time_scale * tau): gamma
  /// scales as 1/time, so alpha * T, beta / T, zeta unchanged. Maps SI damping onto the
  /// normalised beam (T = L^2 sqrt(rho A / EI)).
  [[nodiscard]] DampingModel in_time_unit(double time_scale) const;
};

/// "none", "modal:ZETA", "external:ALPHA", "kelvin-voigt:BETA" or "rayleigh:ALPHA,BETA"
/// (the form parse_damping_model reads), numbers in shortest round-trip form.
[[nodiscard]] std::string to_string(const DampingModel& model);

/// Parses the form of to_string(DampingModel); the numbers are decimals.
/// @throws std::invalid_argument naming the text on an unknown kind, a missing, extra,
///   malformed, non-finite or negative coefficient.
[[nodiscard]] DampingModel parse_damping_model(const std::string& text);

}  // namespace beamlqr
