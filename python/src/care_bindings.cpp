// solve_care, lqr, their options and result (beamlqr/control/care.hpp, lqr.hpp).

#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>

#include <limits>
#include <string>

#include "array_arguments.hpp"
#include "beamlqr/control/care.hpp"
#include "beamlqr/control/lqr.hpp"
#include "bindings.hpp"
#include "study_options.hpp"

namespace py = pybind11;
using namespace pybind11::literals;

namespace beamlqr::python {
namespace {

using control::CareOptions;
using control::CareResult;

// The problem A, B, Q, R (and N) checked for type, shape and finiteness, named as the
// Python arguments; the library checks symmetry and definiteness itself.
struct CareProblem {
  Eigen::MatrixXd A, B, Q, R, N;
  bool has_cross_term = false;
};

CareProblem care_problem(py::object A, py::object B, py::object Q, py::object R, py::object N) {
  CareProblem problem;
  problem.A = matrix_argument(A, "A");
  const Eigen::Index n = problem.A.rows();
  problem.B = matrix_argument(B, "B", n);
  const Eigen::Index m = problem.B.cols();
  problem.Q = matrix_argument(Q, "Q", n, n);
  problem.R = matrix_argument(R, "R", m, m);
  if (!N.is_none()) {
    problem.N = matrix_argument(N, "N", n, m);
    problem.has_cross_term = true;
  }
  return problem;
}

CareOptions care_options(const std::string& method, bool balance, int max_iterations,
                         int max_refinement_steps, double refinement_target,
                         bool estimate_condition, double max_forward_error,
                         bool fallback_to_schur) {
  CareOptions options;
  options.method = parse_care_method(method);
  options.balance = balance;
  options.max_iterations = max_iterations;
  options.max_refinement_steps = max_refinement_steps;
  options.refinement_target = refinement_target;
  options.estimate_condition = estimate_condition;
  options.max_forward_error = max_forward_error;
  options.fallback_to_schur = fallback_to_schur;
  return options;
}

CareResult solve(const CareProblem& problem, const CareOptions& options) {
  const py::gil_scoped_release release;  // the inputs are copies: Python may run meanwhile
  return problem.has_cross_term
             ? control::solve_care(problem.A, problem.B, problem.Q, problem.R, problem.N, options)
             : control::solve_care(problem.A, problem.B, problem.Q, problem.R, options);
}

constexpr const char* kCareOptionsDoc =
    R"doc(The options of solve_care as a value, for the study specs (LqrStudySpec.care, ...).

method: 'schur' (default), 'sign-function' or 'doubling'; balance: symplectic balancing by
powers of two; max_iterations: sign or doubling steps; max_refinement_steps: Newton-Kleinman
steps at most; refinement_target: refine while the relative residual exceeds it;
estimate_condition: fill condition_estimate and forward_error_estimate; max_forward_error:
success requires forward_error_estimate <= it; fallback_to_schur: hand a configuration that
finds no stabilizing solution to balanced Schur (off: the method reported is the method
requested). The defaults are the C++ CareOptions'. Raises ValueError on an unknown method.)doc";

constexpr const char* kCareResultDoc =
    "Solution and diagnostics of solve_care (beamlqr::control::CareResult). Arrays are "
    "read-only views into the result.";

constexpr const char* kSolveCareDoc =
    R"doc(Stabilizing solution P of the continuous algebraic Riccati equation

    A^T P + P A - (P B + N) R^-1 (B^T P + N^T) + Q = 0

(Laub 1979; cost integrand x^T Q x + 2 x^T N u + u^T R u, gain F = R^-1 (B^T P + N^T),
u = -F x). Balances the Hamiltonian (balance), solves with `method`, refines by
Newton-Kleinman until the relative residual reaches round-off, proves the closed loop stable
with a margin and reports the diagnostics of CareResult. Q may be indefinite.

Parameters: A (n x n), B (n x m), Q (n x n, symmetric), R (m x m, symmetric positive
definite), N (n x m) or None; method: 'schur' (default, Laub's Schur method), 'sign-function'
(Byers 1987) or 'doubling' (Chu, Fan & Lin 2005); balance: symplectic balancing by powers of
two (exact); max_iterations: sign or doubling steps before info = 'no-convergence';
max_refinement_steps: Newton-Kleinman steps at most; refinement_target: refine while the
relative residual exceeds it (default 4 eps, the floor of the residual's evaluation);
estimate_condition: fill condition_estimate and forward_error_estimate; max_forward_error:
'success' requires forward_error_estimate <= it (default 0.1); fallback_to_schur: when the
requested method or balance=False finds no stabilizing solution, let balanced Schur decide
(result.method then says 'schur' and result.fallback_reason why; default off).

The result is returned whatever its info ('success', 'no-convergence', 'numerical-issue');
check it. Same equation as scipy.linalg.solve_continuous_are(A, B, Q, R, s=N).

Raises ValueError on non-conforming or empty sizes, non-finite entries, Q or R not
symmetric, R not positive definite or invalid options; TypeError on a non-real array or
None; beamlqr.NumericalError when no stabilizing solution exists to working precision (the
message names the test that showed it).)doc";

constexpr const char* kLqrDoc =
    R"doc(Linear-quadratic regulator in python-control's order: K, S, E = lqr(A, B, Q, R[, N]).

Minimises J = int_0^inf (x^T Q x + 2 x^T N u + u^T R u) dt for x' = A x + B u with
u = -K x (Kalman 1960; paper eqs. 41-42): K = R^-1 (B^T S + N^T) the gain (m x n), S the
stabilizing solution of the Riccati equation (n x n), E the closed-loop eigenvalues of
A - B K (complex, length n). Solved by solve_care with its defaults; call solve_care for the
options and diagnostics.

Raises as solve_care, and beamlqr.NumericalError when solve_care's info is not 'success'
(the iteration limit, or a closed loop not proved stable).)doc";

}  // namespace

void bind_care(py::module_& module) {
  const CareOptions defaults;
  py::class_<CareOptions>(module, "CareOptions", kCareOptionsDoc)
      .def(py::init(&care_options), py::kw_only(), "method"_a = to_string(defaults.method),
           py::arg("balance").noconvert() = defaults.balance,
           "max_iterations"_a = defaults.max_iterations,
           "max_refinement_steps"_a = defaults.max_refinement_steps,
           "refinement_target"_a = defaults.refinement_target,
           py::arg("estimate_condition").noconvert() = defaults.estimate_condition,
           "max_forward_error"_a = defaults.max_forward_error,
           py::arg("fallback_to_schur").noconvert() = defaults.fallback_to_schur)
      .def_property(
          "method", [](const CareOptions& o) { return std::string(to_string(o.method)); },
          [](CareOptions& o, const std::string& method) { o.method = parse_care_method(method); },
          "'schur', 'sign-function' or 'doubling'.")
      .def_readwrite("balance", &CareOptions::balance)
      .def_readwrite("max_iterations", &CareOptions::max_iterations)
      .def_readwrite("max_refinement_steps", &CareOptions::max_refinement_steps)
      .def_readwrite("refinement_target", &CareOptions::refinement_target)
      .def_readwrite("estimate_condition", &CareOptions::estimate_condition)
      .def_readwrite("max_forward_error", &CareOptions::max_forward_error)
      .def_readwrite("fallback_to_schur", &CareOptions::fallback_to_schur);

  py::class_<CareResult>(module, "CareResult", kCareResultDoc)
      .def_readonly("P", &CareResult::P, "Stabilizing solution, exactly symmetric (n x n).")
      .def_readonly("gain", &CareResult::gain, "F = R^-1 (B^T P + N^T) (m x n); u = -F x.")
      .def_readonly("closed_loop_poles", &CareResult::closed_loop_poles,
                    "Eigenvalues of A - B F (complex), all with Re < 0.")
      .def_readonly("stability_margin", &CareResult::stability_margin,
                    "A lower bound on the closed loop's distance from the imaginary axis (or "
                    "to instability) less its rounding error; positive for every P returned "
                    "with info 'success'.")
      .def_readonly("pole_error_bound", &CareResult::pole_error_bound,
                    "Every eigenvalue of A - B F lies within this distance of one of "
                    "closed_loop_poles (Bauer-Fike); NaN when the poles are the computed "
                    "eigenvalues of A - B F.")
      .def_readonly("relative_residual", &CareResult::relative_residual,
                    "||A^T P + P A - P G P + Q||_F / (||Q||_F + 2||A^T P||_F + ||P G P||_F), "
                    "G = B R^-1 B^T (with N: of the equivalent equation without it).")
      .def_readonly("symmetry_defect", &CareResult::symmetry_defect,
                    "||P0 - P0^T||_F / ||P0||_F of the method's unsymmetrized P0, before "
                    "refinement.")
      .def_readonly("condition_estimate", &CareResult::condition_estimate,
                    "First-order relative condition number of P (Kenney & Hewer 1990), "
                    "estimated as in SLICOT SB02RD.")
      .def_readonly("forward_error_estimate", &CareResult::forward_error_estimate,
                    "Estimated ||P - P_exact||_F / ||P||_F (SB02RD's FERR in spirit).")
      .def_property_readonly(
          "estimate_status",
          [](const CareResult& r) { return std::string(control::to_string(r.estimate_status)); },
          "'not-requested', 'estimated' or 'singular-operator' (the two estimates are then "
          "+inf).")
      .def_readonly("iterations", &CareResult::iterations,
                    "Sign-function or doubling steps (0 for Schur).")
      .def_readonly("refinement_steps", &CareResult::refinement_steps,
                    "Accepted Newton-Kleinman steps.")
      .def_readonly("reordered_schur_form", &CareResult::reordered_schur_form,
                    "Schur method: the stable subspace came from the reordered Schur form "
                    "(ill-conditioned eigenvector basis).")
      .def_property_readonly(
          "method", [](const CareResult& r) { return std::string(control::to_string(r.method)); },
          "The method that produced P: 'schur', 'sign-function' or 'doubling'.")
      .def_readonly("fallback_reason", &CareResult::fallback_reason,
                    "Empty, or why the requested method or balancing failed and the "
                    "balanced Schur method produced P.")
      .def_property_readonly(
          "info", [](const CareResult& r) { return std::string(to_string(r.info)); },
          "'success'; 'no-convergence' (the iteration limit was hit: P is the last "
          "iterate); or 'numerical-issue' (P returned but not proved stabilizing; "
          "info_detail says why).")
      .def_readonly("info_detail", &CareResult::info_detail, "Empty with 'success'.")
      .def("report", &CareResult::report,
           "One line: method, info, residual, iterations, condition and error estimates.")
      .def("__repr__",
           [](const CareResult& r) { return "<beamlqr.CareResult " + r.report() + ">"; });

  module.def(
      "solve_care",
      [](py::object A, py::object B, py::object Q, py::object R, py::object N,
         const std::string& method, bool balance, int max_iterations, int max_refinement_steps,
         double refinement_target, bool estimate_condition, double max_forward_error,
         bool fallback_to_schur) {
        const CareProblem problem = care_problem(A, B, Q, R, N);
        return solve(problem, care_options(method, balance, max_iterations, max_refinement_steps,
                                           refinement_target, estimate_condition, max_forward_error,
                                           fallback_to_schur));
      },
      kSolveCareDoc, "A"_a, "B"_a, "Q"_a, "R"_a, "N"_a = py::none(), py::kw_only(),
      "method"_a = to_string(CareOptions{}.method), py::arg("balance").noconvert() = true,
      "max_iterations"_a = CareOptions{}.max_iterations,
      "max_refinement_steps"_a = CareOptions{}.max_refinement_steps,
      "refinement_target"_a = CareOptions{}.refinement_target,
      py::arg("estimate_condition").noconvert() = true,
      "max_forward_error"_a = CareOptions{}.max_forward_error,
      py::arg("fallback_to_schur").noconvert() = false);

  module.def(
      "lqr",
      [](py::object A, py::object B, py::object Q, py::object R, py::object N) {
        CareResult result = solve(care_problem(A, B, Q, R, N), CareOptions{});
        if (result.info != ComputationInfo::Success) {
          throw NumericalError("lqr: solve_care returned info '" +
                               std::string(to_string(result.info)) + "': " + result.info_detail);
        }
        return py::make_tuple(py::cast(std::move(result.gain)), py::cast(std::move(result.P)),
                              py::cast(std::move(result.closed_loop_poles)));
      },
      kLqrDoc, "A"_a, "B"_a, "Q"_a, "R"_a, "N"_a = py::none());

  module.def(
      "care_relative_residual",
      [](py::object A, py::object B, py::object Q, py::object R, py::object P) {
        const CareProblem problem = care_problem(A, B, Q, R, py::none());
        const Eigen::MatrixXd solution =
            matrix_argument(P, "P", problem.A.rows(), problem.A.rows());
        return control::care_relative_residual(problem.A, problem.B, problem.Q, problem.R,
                                               solution);
      },
      "The relative residual of CareResult.relative_residual for a given P (no cross term), "
      "G = B R^-1 B^T formed through the Cholesky factor of R: the same measure for a P from "
      "any solver (e.g. scipy.linalg.solve_continuous_are).\n\nRaises ValueError on "
      "non-conforming sizes or R not positive definite.",
      "A"_a, "B"_a, "Q"_a, "R"_a, "P"_a);
}

}  // namespace beamlqr::python
