#include "beamlqr/sim/ode_integration.hpp"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>

#include <exception>
#include <memory>
#include <mutex>
#include <new>
#include <string>

#include "input_checks.hpp"

namespace beamlqr::sim {
namespace {

constexpr const char* kFunction = "integrate_ode";

// GSL's default handler calls abort() on any error, including a step size underflow that is
// a legitimate outcome here. It is process-global state: switch it off once, for good, and
// read every return code instead (the only channel we rely on).
void disable_gsl_abort_handler() {
  static std::once_flag once;
  std::call_once(once, [] { gsl_set_error_handler_off(); });
}

const gsl_odeiv2_step_type* stepper(OdeMethod method) {
  switch (method) {
    case OdeMethod::ImplicitGauss4:
      return gsl_odeiv2_step_rk4imp;
    case OdeMethod::Bdf:
      return gsl_odeiv2_step_msbdf;
    case OdeMethod::RungeKuttaPrinceDormand8:
      break;
  }
  return gsl_odeiv2_step_rk8pd;
}

const char* method_name(OdeMethod method) {
  switch (method) {
    case OdeMethod::ImplicitGauss4:
      return "gsl-rk4imp";
    case OdeMethod::Bdf:
      return "gsl-msbdf";
    case OdeMethod::RungeKuttaPrinceDormand8:
      break;
  }
  return "gsl-rk8pd";
}

// What the C callbacks see. Exceptions must not cross GSL's C frames: they are caught here,
// stored, and rethrown once GSL has returned.
struct System {
  const Eigen::Ref<const Eigen::MatrixXd>& A;
  const Eigen::Ref<const Eigen::MatrixXd>& B;
  const ControlLaw& law;
  Eigen::VectorXd input;
  Eigen::MatrixXd input_jacobian;
  std::exception_ptr error;
  bool non_finite = false;
};

using RowMajorMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// Runs the body of a GSL callback, which returns whether its output is finite: a
// non-finite output or an exception becomes GSL_EBADFUNC, the exception kept for the caller
// (GSL is C: nothing may propagate through it).
template <class Body>
int guarded(System& s, Body&& body) {
  try {
    if (!body()) {
      s.non_finite = true;
      return GSL_EBADFUNC;
    }
  } catch (...) {
    s.error = std::current_exception();
    return GSL_EBADFUNC;
  }
  return GSL_SUCCESS;
}

// x' = A x + B u(t, x)
int right_hand_side(double t, const double y[], double dydt[], void* params) {
  System& s = *static_cast<System*>(params);
  return guarded(s, [&] {
    const Eigen::Index n = s.A.rows();
    const Eigen::Map<const Eigen::VectorXd> x(y, n);
    Eigen::Map<Eigen::VectorXd> derivative(dydt, n);
    s.law.input(t, x, s.input);
    derivative.noalias() = s.A * x;
    derivative.noalias() += s.B * s.input;
    return derivative.allFinite();
  });
}

// df/dx = A + B du/dx; df/dt = 0 (an explicit time dependence of the law is left to the
// Newton iteration of the implicit steppers: it affects their convergence, not the error
// control).
int jacobian(double t, const double y[], double* dfdy, double dfdt[], void* params) {
  System& s = *static_cast<System*>(params);
  return guarded(s, [&] {
    const Eigen::Index n = s.A.rows();
    const Eigen::Map<const Eigen::VectorXd> x(y, n);
    Eigen::Map<RowMajorMatrix> df_dx(dfdy, n, n);
    Eigen::Map<Eigen::VectorXd>(dfdt, n).setZero();
    df_dx = s.A;  // without input_jacobian: only the explicit stepper, which ignores it
    if (s.law.input_jacobian) {
      s.law.input_jacobian(t, x, s.input_jacobian);
      df_dx.noalias() += s.B * s.input_jacobian;
    }
    return df_dx.allFinite();
  });
}

struct DriverDeleter {
  void operator()(gsl_odeiv2_driver* d) const { gsl_odeiv2_driver_free(d); }
};

void validate(const Eigen::Ref<const Eigen::MatrixXd>& A,
              const Eigen::Ref<const Eigen::MatrixXd>& B, const ControlLaw& law,
              const Eigen::Ref<const Eigen::VectorXd>& x0,
              const Eigen::Ref<const Eigen::VectorXd>& times, const OdeOptions& options) {
  const std::string f = kFunction;
  detail::require_system(A, x0, f);
  detail::require_output_times(times, f);
  require(B.rows() == A.rows() && B.cols() > 0,
          f + ": B must have A's " + std::to_string(A.rows()) +
              " rows and at least one column, got " + detail::shape(B));
  detail::require_finite(B, f + ": B");
  require(static_cast<bool>(law.input), f + ": the control law has no input function");
  const bool implicit = options.method != OdeMethod::RungeKuttaPrinceDormand8;
  require(
      !implicit || static_cast<bool>(law.input_jacobian),
      f + ": method " + method_name(options.method) + " needs the control law's input_jacobian");
  require(options.absolute_tolerance >= 0.0 && options.relative_tolerance >= 0.0 &&
              options.absolute_tolerance + options.relative_tolerance > 0.0,
          f + ": tolerances must be >= 0 and not both 0, got absolute " +
              std::to_string(options.absolute_tolerance) + ", relative " +
              std::to_string(options.relative_tolerance));
  require(options.initial_step >= 0.0 && std::isfinite(options.initial_step),
          f + ": initial_step must be >= 0 (0: automatic), got " +
              std::to_string(options.initial_step));
  require(options.max_steps > 0,
          f + ": max_steps must be positive, got " + std::to_string(options.max_steps));
}

}  // namespace

Trajectory integrate_ode(const Eigen::Ref<const Eigen::MatrixXd>& A,
                         const Eigen::Ref<const Eigen::MatrixXd>& B, const ControlLaw& law,
                         const Eigen::Ref<const Eigen::VectorXd>& x0,
                         const Eigen::Ref<const Eigen::VectorXd>& times,
                         const OdeOptions& options) {
  validate(A, B, law, x0, times, options);
  disable_gsl_abort_handler();

  const Eigen::Index n = A.rows();
  const Eigen::Index count = times.size();
  System system{
      A,       B,    law, Eigen::VectorXd::Zero(B.cols()), Eigen::MatrixXd::Zero(B.cols(), n),
      nullptr, false};
  gsl_odeiv2_system gsl_system{right_hand_side, jacobian, static_cast<size_t>(n), &system};

  Trajectory result;
  result.method = method_name(options.method);
  result.times = times;
  result.states.resize(n, count);
  result.states.col(0) = x0;
  if (count == 1) {
    result.info = ComputationInfo::Success;
    return result;
  }

  const double initial_step =
      options.initial_step > 0.0 ? options.initial_step : 1e-3 * (times(1) - times(0));
  const std::unique_ptr<gsl_odeiv2_driver, DriverDeleter> driver(
      gsl_odeiv2_driver_alloc_y_new(&gsl_system, stepper(options.method), initial_step,
                                    options.absolute_tolerance, options.relative_tolerance));
  if (!driver) throw std::bad_alloc();

  Eigen::VectorXd y = x0;
  double t = times(0);
  for (Eigen::Index k = 1; k < count; ++k) {
    while (t < times(k)) {
      if (result.steps >= options.max_steps) {
        result.info = ComputationInfo::NoConvergence;
        result.message = std::string(kFunction) + ": step budget of " +
                         std::to_string(options.max_steps) +
                         " exhausted at t = " + std::to_string(t);
        result.times.conservativeResize(k);
        result.states.conservativeResize(n, k);
        return result;
      }
      const int status = gsl_odeiv2_evolve_apply(driver->e, driver->c, driver->s, &gsl_system, &t,
                                                 times(k), &driver->h, y.data());
      ++result.steps;
      if (system.error) std::rethrow_exception(system.error);
      if (status == GSL_ENOMEM) throw std::bad_alloc();
      if (status != GSL_SUCCESS) {
        result.info = ComputationInfo::NumericalIssue;
        result.message = std::string(kFunction) + ": " + result.method +
                         " stopped at t = " + std::to_string(t) + ": " +
                         (system.non_finite ? std::string("non-finite right-hand side or Jacobian")
                                            : std::string(gsl_strerror(status)));
        result.times.conservativeResize(k);
        result.states.conservativeResize(n, k);
        return result;
      }
    }
    result.states.col(k) = y;
  }
  result.info = ComputationInfo::Success;
  return result;
}

}  // namespace beamlqr::sim
