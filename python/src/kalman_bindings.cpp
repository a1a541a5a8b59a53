// kalman_filter, lqe, lqg and their results (beamlqr/control/kalman_filter.hpp, lqg.hpp).

#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <optional>
#include <string>

#include "array_arguments.hpp"
#include "beamlqr/control/kalman_filter.hpp"
#include "beamlqr/control/lqg.hpp"
#include "bindings.hpp"

namespace py = pybind11;
using namespace pybind11::literals;

namespace beamlqr::python {
namespace {

using control::CareOptions;
using control::KalmanResult;
using control::LqgResult;

// A, G, C, W, V (and N) checked for type, shape and finiteness, named as the Python
// arguments; the library checks symmetry and definiteness itself.
KalmanResult filter(py::object A, py::object G, py::object C, py::object W, py::object V,
                    py::object N, const CareOptions& options) {
  const Eigen::MatrixXd a = matrix_argument(A, "A");
  const Eigen::Index n = a.rows();
  const Eigen::MatrixXd g = matrix_argument(G, "G", n);
  const Eigen::MatrixXd c = matrix_argument(C, "C", -1, n);
  const Eigen::MatrixXd w = matrix_argument(W, "W", g.cols(), g.cols());
  const Eigen::MatrixXd v = matrix_argument(V, "V", c.rows(), c.rows());
  std::optional<Eigen::MatrixXd> cross;
  if (!N.is_none()) cross = matrix_argument(N, "N", g.cols(), c.rows());
  const py::gil_scoped_release release;  // the inputs are copies: Python may run meanwhile
  return cross ? control::kalman_filter(a, g, c, w, v, *cross, options)
               : control::kalman_filter(a, g, c, w, v, options);
}

constexpr const char* kKalmanResultDoc =
    "The steady-state Kalman filter and its diagnostics (beamlqr::control::KalmanResult): "
    "L, P, E and the dual regulator's CareResult `dual`, whose residual, stability margin, "
    "condition and forward-error estimates and info are the filter's. Arrays are read-only "
    "views into the result.";

constexpr const char* kKalmanFilterDoc =
    R"doc(Steady-state Kalman filter of x' = A x + G w, y = C x + v (Kalman & Bucy 1961):
the stabilizing error covariance P of

    A P + P A^T - (P C^T + G N) V^-1 (C P + N^T G^T) + G W G^T = 0

with W, V the intensities of the white process and sensor noises and N their
cross-intensity (E[w v^T] = N delta), and the gain L = (P C^T + G N) V^-1 of the estimator
x^' = A x^ + L (y - C x^). Solved as the regulator of the dual data (A^T, C^T, G W G^T, V,
G N) by solve_care (Kalman 1960 duality), so with its balancing, refinement, stability proof
and estimates; `options` is a CareOptions (default: CareOptions()).

Parameters: A (n x n), G (n x q), C (p x n), W (q x q, symmetric, need not be
semidefinite), V (p x p, symmetric positive definite), N (q x p) or None.

Raises ValueError on non-conforming or empty sizes, non-finite entries, W or V not
symmetric, V not positive definite or invalid options, naming the filter's argument;
TypeError on a non-real array or None; beamlqr.NumericalError when no stabilizing solution
exists to working precision. The result is returned whatever its dual.info; check it. Same
P as scipy.linalg.solve_continuous_are(A.T, C.T, G @ W @ G.T, V, s=G @ N).)doc";

constexpr const char* kLqeDoc =
    R"doc(Kalman filter in python-control's order: L, P, E = lqe(A, G, C, W, V[, N]).

L = (P C^T + G N) V^-1 the filter gain (n x p), P the steady-state error covariance (n x n),
E the estimator poles, eigenvalues of A - L C (complex, length n); see kalman_filter for the
equation, the options and the diagnostics. Unlike python-control's lqe, N is supported.

Raises as kalman_filter, and beamlqr.NumericalError when its dual.info is not 'success'
(the iteration limit, or an estimator not proved stable).)doc";

constexpr const char* kLqgDoc =
    R"doc(The LQG controller of x' = A x + B u + G w, y = C x + v with the cost
E[x^T Q x + u^T R u]: the regulator solve_care(A, B, Q, R) (gain K) and the filter
kalman_filter(A, G, C, W, V) (gain L) assembled into x^' = (A - B K - L C) x^ + L y,
u = -K x^ (the separation principle), with the closed loop on (x, x^), its poles, their
distance to the union of the regulator's and the estimator's (separation_defect), and the
cost J from the closed loop's Lyapunov equation beside tr(P_c G W G^T) + tr(P_f K^T R K).
`options` is a CareOptions for both Riccati solves.

Raises as solve_care and kalman_filter, and beamlqr.NumericalError when either is not
proved stabilizing.)doc";

}  // namespace

void bind_kalman(py::module_& module) {
  py::class_<KalmanResult>(module, "KalmanResult", kKalmanResultDoc)
      .def_readonly("L", &KalmanResult::L, "Filter gain (P C^T + G N) V^-1 (n x p).")
      .def_readonly("P", &KalmanResult::P,
                    "Stabilizing error covariance (n x n), exactly symmetric.")
      .def_readonly("E", &KalmanResult::E,
                    "Estimator poles, eigenvalues of A - L C (complex), all with Re < 0.")
      .def_readonly("dual", &KalmanResult::dual,
                    "The dual regulator's CareResult (A^T, C^T, G W G^T, V, G N): dual.P is P, "
                    "dual.gain is L^T, dual.closed_loop_poles is E; its relative_residual, "
                    "stability_margin, condition_estimate, forward_error_estimate, info and "
                    "info_detail are the filter's.")
      .def("report", &KalmanResult::report, "One line: the dual regulator's report.")
      .def("__repr__",
           [](const KalmanResult& r) { return "<beamlqr.KalmanResult " + r.report() + ">"; });

  py::class_<LqgResult>(module, "LqgResult",
                        "The LQG controller, its closed loop and its cost "
                        "(beamlqr::control::LqgResult). Arrays are read-only views.")
      .def_readonly("regulator", &LqgResult::regulator,
                    "solve_care(A, B, Q, R): K = regulator.gain, P_c = regulator.P.")
      .def_readonly("filter", &LqgResult::filter,
                    "kalman_filter(A, G, C, W, V): L = filter.L, P_f = filter.P.")
      .def_readonly("controller_A", &LqgResult::controller_A, "A - B K - L C (n x n).")
      .def_readonly("controller_B", &LqgResult::controller_B, "L (n x p): the input is y.")
      .def_readonly("controller_C", &LqgResult::controller_C, "-K (m x n): the output is u.")
      .def_readonly("closed_loop", &LqgResult::closed_loop,
                    "[A, -B K; L C, A - B K - L C] on (x, x^) (2n x 2n).")
      .def_readonly("closed_loop_poles", &LqgResult::closed_loop_poles,
                    "Eigenvalues of closed_loop (complex, length 2n).")
      .def_readonly("separation_defect", &LqgResult::separation_defect,
                    "Largest distance of a closed-loop pole from the nearest regulator or "
                    "estimator pole: zero in exact arithmetic.")
      .def_readonly("cost", &LqgResult::cost,
                    "J = lim E[x^T Q x + u^T R u] from the closed loop's Lyapunov equation.")
      .def_readonly("cost_from_riccati", &LqgResult::cost_from_riccati,
                    "tr(P_c G W G^T) + tr(P_f K^T R K).")
      .def_readonly("cost_lyapunov_residual", &LqgResult::cost_lyapunov_residual,
                    "Relative residual of the closed loop's Lyapunov equation.")
      .def_readonly("cost_error_estimate", &LqgResult::cost_error_estimate,
                    "First-order estimate of the cost's relative error from the Lyapunov "
                    "solve.");

  module.def(
      "lqg",
      [](py::object A, py::object B, py::object G, py::object C, py::object Q, py::object R,
         py::object W, py::object V, std::optional<CareOptions> options) {
        const Eigen::MatrixXd a = matrix_argument(A, "A");
        const Eigen::Index n = a.rows();
        const Eigen::MatrixXd b = matrix_argument(B, "B", n);
        const Eigen::MatrixXd g = matrix_argument(G, "G", n);
        const Eigen::MatrixXd c = matrix_argument(C, "C", -1, n);
        const Eigen::MatrixXd q = matrix_argument(Q, "Q", n, n);
        const Eigen::MatrixXd r = matrix_argument(R, "R", b.cols(), b.cols());
        const Eigen::MatrixXd w = matrix_argument(W, "W", g.cols(), g.cols());
        const Eigen::MatrixXd v = matrix_argument(V, "V", c.rows(), c.rows());
        const CareOptions solver_options = options.value_or(CareOptions{});
        const py::gil_scoped_release release;
        return control::lqg(a, b, g, c, q, r, w, v, solver_options);
      },
      kLqgDoc, "A"_a, "B"_a, "G"_a, "C"_a, "Q"_a, "R"_a, "W"_a, "V"_a, py::kw_only(),
      "options"_a = py::none());

  module.def(
      "kalman_filter",
      [](py::object A, py::object G, py::object C, py::object W, py::object V, py::object N,
         std::optional<CareOptions> options) {
        return filter(A, G, C, W, V, N, options.value_or(CareOptions{}));
      },
      kKalmanFilterDoc, "A"_a, "G"_a, "C"_a, "W"_a, "V"_a, "N"_a = py::none(), py::kw_only(),
      "options"_a = py::none());

  module.def(
      "lqe",
      [](py::object A, py::object G, py::object C, py::object W, py::object V, py::object N) {
        KalmanResult result = filter(A, G, C, W, V, N, CareOptions{});
        if (result.dual.info != ComputationInfo::Success) {
          throw NumericalError("lqe: kalman_filter returned info '" +
                               std::string(to_string(result.dual.info)) +
                               "': " + result.dual.info_detail);
        }
        return py::make_tuple(py::cast(std::move(result.L)), py::cast(std::move(result.P)),
                              py::cast(std::move(result.E)));
      },
      kLqeDoc, "A"_a, "G"_a, "C"_a, "W"_a, "V"_a, "N"_a = py::none());
}

}  // namespace beamlqr::python
