#include "beamlqr/analytic/infinite_beam_kernel.hpp"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>

#include <boost/math/constants/constants.hpp>
#include <boost/math/special_functions/gamma.hpp>
#include <boost/math/tools/roots.hpp>
#include <cmath>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>

#include "beamlqr/core/error.hpp"

namespace beamlqr::analytic {
namespace {

constexpr double kPi = boost::math::constants::pi<double>();
constexpr double kAbsoluteTolerance = 1e-14;
constexpr std::size_t kWorkspaceIntervals = 1000;

// sqrt(t^8 + 1) - t^4 written as 1 / (sqrt(t^8 + 1) + t^4): no cancellation, ~ 1/(2 t^4).
double symbol(double t, void* /*unused*/) {
  const double t4 = (t * t) * (t * t);
  return 1.0 / (std::hypot(t4, 1.0) + t4);
}

// kappa(0) = (1/pi) int_0^inf (sqrt(t^8 + 1) - t^4) dt; with u = t^8 the integral is a Beta
// function, (1/8) B(1/8, -5/8) continued analytically = Gamma(1/8) Gamma(3/8) / (10 sqrt pi).
double kernel_at_zero() {
  return boost::math::tgamma(0.125) * boost::math::tgamma(0.375) / (10.0 * kPi * std::sqrt(kPi));
}

struct WorkspaceDeleter {
  void operator()(gsl_integration_workspace* w) const { gsl_integration_workspace_free(w); }
  void operator()(gsl_integration_qawo_table* t) const { gsl_integration_qawo_table_free(t); }
};

void check(int status, const char* routine, double sigma) {
  if (status != GSL_SUCCESS)
    throw NumericalError(std::string("universal_position_kernel: ") + routine +
                         " failed at sigma = " + std::to_string(sigma) + ": " +
                         gsl_strerror(status));
}

struct Integrand {
  double sigma;
};

// g(t) - r(t) with r(t) = 1 / (2 (t^4 + 1)), the comparison function below: both fall like
// 1/(2 t^4), so the difference falls like 1/(2 t^8).
double corrected_symbol_times_cosine(double t, void* data) {
  const double t4 = (t * t) * (t * t);
  return (symbol(t, nullptr) - 0.5 / (t4 + 1.0)) *
         std::cos(t * static_cast<Integrand*>(data)->sigma);
}

// int_0^inf cos(sigma t) / (2 (t^4 + 1)) dt = pi / (4 sqrt 2) e^(-s) (cos s + sin s),
// s = sigma / sqrt 2
// (the residues at e^(i pi/4) and e^(3 i pi/4)).
double comparison_transform(double sigma) {
  const double s = sigma / std::sqrt(2.0);
  return kPi / (4.0 * std::sqrt(2.0)) * std::exp(-s) * (std::cos(s) + std::sin(s));
}

// (1/pi) int_0^inf g(t) cos(t sigma) dt for sigma > 0. From kOscillatorySigma on by QAWF
// (Piessens et al. 1983, QUADPACK: Fourier integrals by extrapolation over the half periods).
// Below it a period is longer than the region where g matters and QAWF loses the slowly
// decaying tail, so the comparison function r is transformed in closed form and g - r,
// which falls like t^-8, by Gauss-Kronrod on [0, kCutoff] (neglected tail
// <= 1/(14 kCutoff^7) < 2e-14).
constexpr double kOscillatorySigma = 1.0;
constexpr double kCutoff = 64.0;

double fourier_integral(double sigma) {
  static std::once_flag once;
  std::call_once(once, [] { gsl_set_error_handler_off(); });
  const std::unique_ptr<gsl_integration_workspace, WorkspaceDeleter> work(
      gsl_integration_workspace_alloc(kWorkspaceIntervals));
  if (!work) throw NumericalError("universal_position_kernel: cannot allocate a GSL workspace");
  double value = 0.0;
  double error = 0.0;
  if (sigma < kOscillatorySigma) {
    Integrand data{sigma};
    gsl_function f{&corrected_symbol_times_cosine, &data};
    check(gsl_integration_qag(&f, 0.0, kCutoff, kAbsoluteTolerance * kPi, 0.0, kWorkspaceIntervals,
                              GSL_INTEG_GAUSS61, work.get(), &value, &error),
          "QAG", sigma);
    return (value + comparison_transform(sigma)) / kPi;
  }
  const std::unique_ptr<gsl_integration_workspace, WorkspaceDeleter> cycles(
      gsl_integration_workspace_alloc(kWorkspaceIntervals));
  const std::unique_ptr<gsl_integration_qawo_table, WorkspaceDeleter> table(
      gsl_integration_qawo_table_alloc(sigma, 1.0, GSL_INTEG_COSINE, 50));
  if (!cycles || !table)
    throw NumericalError("universal_position_kernel: cannot allocate the GSL workspaces");
  gsl_function g{&symbol, nullptr};
  check(gsl_integration_qawf(&g, 0.0, kAbsoluteTolerance * kPi, kWorkspaceIntervals, work.get(),
                             cycles.get(), table.get(), &value, &error),
        "QAWF", sigma);
  return value / kPi;
}

// W = 2 sigma_half with kappa(sigma_half) = kappa(0) / 2: bracketed by steps of 1/4 from 0
// (kappa falls monotonically to its first zero) and refined by TOMS 748.
double universal_fwhm() {
  static const double width = [] {
    const double half = kernel_at_zero() / 2.0;
    auto f = [half](double sigma) { return universal_position_kernel(sigma) - half; };
    double upper = 0.25;
    while (f(upper) > 0.0) upper += 0.25;
    std::uintmax_t iterations = 100;
    const auto bracket = boost::math::tools::toms748_solve(
        f, upper - 0.25, upper, boost::math::tools::eps_tolerance<double>(50), iterations);
    return bracket.first + bracket.second;  // 2 x the midpoint of the final bracket
  }();
  return width;
}

}  // namespace

double universal_position_kernel(double sigma) {
  require(std::isfinite(sigma),
          "universal_position_kernel: sigma must be finite, got " + std::to_string(sigma));
  if (sigma == 0.0) return kernel_at_zero();
  return fourier_integral(std::abs(sigma));
}

InfiniteBeamKernelScales infinite_beam_kernel_scales(double control_weight) {
  require(std::isfinite(control_weight) && control_weight > 0.0,
          "infinite_beam_kernel_scales: the control weight c must be finite and positive, got " +
              std::to_string(control_weight));
  InfiniteBeamKernelScales scales;
  scales.control_weight = control_weight;
  scales.lambda = std::pow(control_weight, -0.125);
  // lambda^5 = c^(-5/8) is finite and positive for every finite positive double c.
  const double lambda5 = std::pow(scales.lambda, 5.0);
  scales.decay_rate = scales.lambda * std::sin(kPi / 8.0);
  scales.wavenumber = scales.lambda * std::cos(kPi / 8.0);
  scales.peak = lambda5 * kernel_at_zero();
  scales.fwhm = universal_fwhm() / scales.lambda;
  return scales;
}

double infinite_beam_position_kernel(double s, double control_weight) {
  const InfiniteBeamKernelScales scales = infinite_beam_kernel_scales(control_weight);
  require(std::isfinite(s),
          "infinite_beam_position_kernel: s must be finite, got " + std::to_string(s));
  return std::pow(scales.lambda, 5.0) * universal_position_kernel(scales.lambda * s);
}

}  // namespace beamlqr::analytic
