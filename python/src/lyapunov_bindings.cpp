// Lyapunov equations and the cost of a static gain (beamlqr/control/lyapunov.hpp, lqr.hpp).

#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>

#include "array_arguments.hpp"
#include "beamlqr/control/lqr.hpp"
#include "beamlqr/control/lyapunov.hpp"
#include "bindings.hpp"

namespace py = pybind11;
using namespace pybind11::literals;

namespace beamlqr::python {
namespace {

constexpr const char* kSolveLyapunovDoc =
    R"doc(X solving A^T X + X A + Q = 0 (Bartels & Stewart 1972), Q symmetric.

Solved in coordinates balanced by a diagonal similarity of powers of two (exact). For a
Hurwitz A and Q >= 0, X >= 0 is the observability Gramian int_0^inf e^{A^T t} Q e^{A t} dt.
Note the convention: scipy.linalg.solve_continuous_lyapunov(a, q) solves a X + X a^H = q, so
solve_lyapunov(A, Q) equals solve_continuous_lyapunov(A.T, -Q).

Raises ValueError on non-square or non-conforming sizes, non-finite entries or a
non-symmetric Q; beamlqr.NumericalError if lambda_i(A) + lambda_j(A) ~ 0.)doc";

constexpr const char* kStaticGainCostDoc =
    R"doc(Cost of the static state feedback u = -F x from x(0) = x0.

J = x0^T X x0 = int_0^inf (x^T Q x + u^T R u) dt, where
(A - B F)^T X + X (A - B F) + Q + F^T R F = 0 (Bartels-Stewart). Any gain F (m x n), e.g. a
decentralized one; for the LQR gain, X = P. A gain that does not stabilize A - B F has
infinite cost: stabilizing = False, J = inf.

Raises ValueError on non-conforming sizes, non-finite entries, Q or R not symmetric.)doc";

}  // namespace

void bind_lyapunov(py::module_& module) {
  module.def(
      "solve_lyapunov",
      [](py::object A, py::object Q) {
        const Eigen::MatrixXd a = matrix_argument(A, "A");
        const Eigen::MatrixXd q = matrix_argument(Q, "Q", a.rows(), a.rows());
        const py::gil_scoped_release release;
        return Eigen::MatrixXd(control::solve_lyapunov(a, q));
      },
      kSolveLyapunovDoc, "A"_a, "Q"_a);

  module.def(
      "lyapunov_relative_residual",
      [](py::object A, py::object Q, py::object X) {
        const Eigen::MatrixXd a = matrix_argument(A, "A");
        const Eigen::Index n = a.rows();
        if (a.cols() != n) throw py::value_error("A must be square");
        return control::lyapunov_relative_residual<double>(a, matrix_argument(Q, "Q", n, n),
                                                           matrix_argument(X, "X", n, n));
      },
      "||A^T X + X A + Q||_F / (||Q||_F + 2 ||A^T X||_F), the backward-error measure of a "
      "Lyapunov solution.",
      "A"_a, "Q"_a, "X"_a);

  py::class_<control::LyapunovSolver>(
      module, "LyapunovSolver",
      "Bartels-Stewart solver for A^T X + X A + Q = 0 that keeps the real Schur form "
      "A = U T U^T (LAPACK dgees), so that many right-hand sides cost O(n^3) each without "
      "refactorising A. A is taken as given, unbalanced: on stiff models balance it first (as "
      "solve_lyapunov does), or the singularity test, relative to max |T|, can reject a "
      "lambda_i + lambda_j that is small only against the largest eigenvalues.\n\nRaises "
      "ValueError if A is not square, empty or not finite; beamlqr.NumericalError if the Schur "
      "iteration does not converge.")
      .def(py::init([](py::object A) {
             const Eigen::MatrixXd a = matrix_argument(A, "A");
             const py::gil_scoped_release release;
             return control::make_lyapunov_solver(a);
           }),
           "A"_a)
      .def(
          "solve",
          [](const control::LyapunovSolver& solver, py::object Q) {
            const Eigen::MatrixXd q = matrix_argument(Q, "Q", solver.size(), solver.size());
            const py::gil_scoped_release release;
            return solver.solve(q);
          },
          "X with A^T X + X A + Q = 0 (Q symmetric, n x n).\n\nRaises ValueError on a size "
          "mismatch; beamlqr.NumericalError if the equation is singular.",
          "Q"_a)
      .def(
          "solve_adjoint",
          [](const control::LyapunovSolver& solver, py::object Q) {
            const Eigen::MatrixXd q = matrix_argument(Q, "Q", solver.size(), solver.size());
            const py::gil_scoped_release release;
            return solver.solve_adjoint(q);
          },
          "X with A X + X A^T + Q = 0, the adjoint equation.", "Q"_a)
      .def("eigenvalues", &control::LyapunovSolver::eigenvalues,
           "Eigenvalues of A, read from the diagonal blocks of T.")
      .def_property_readonly("size", &control::LyapunovSolver::size, "n.")
      .def_property_readonly("schur_form", &control::LyapunovSolver::schur_form,
                             "T, upper quasi-triangular.")
      .def_property_readonly("schur_vectors", &control::LyapunovSolver::schur_vectors,
                             "U, orthogonal.")
      .def("inverse_operator_norm_estimate",
           &control::LyapunovSolver::inverse_operator_norm_estimate,
           "Estimate (a lower bound) of ||Omega^-1|| = 1/sep(A^T, -A) for Omega(X) = A^T X + "
           "X A, by the power method on the Schur form.",
           "iterations"_a = 2);

  py::class_<control::StaticGainCost>(module, "StaticGainCost",
                                      "Cost of a static state feedback (static_gain_cost).")
      .def_readonly("stabilizing", &control::StaticGainCost::stabilizing,
                    "A - B F is Hurwitz; otherwise the cost is infinite.")
      .def_readonly("J", &control::StaticGainCost::J, "x0^T X x0.")
      .def_readonly("X", &control::StaticGainCost::X, "Cost matrix (empty when not stabilizing).")
      .def_readonly("closed_loop_poles", &control::StaticGainCost::closed_loop_poles,
                    "Eigenvalues of A - B F.")
      .def_readonly("relative_residual", &control::StaticGainCost::relative_residual,
                    "Of the Lyapunov equation.");

  module.def(
      "static_gain_cost",
      [](py::object A, py::object B, py::object Q, py::object R, py::object F, py::object x0) {
        const Eigen::MatrixXd a = matrix_argument(A, "A");
        const Eigen::Index n = a.rows();
        const Eigen::MatrixXd b = matrix_argument(B, "B", n);
        const Eigen::Index m = b.cols();
        const Eigen::MatrixXd q = matrix_argument(Q, "Q", n, n);
        const Eigen::MatrixXd r = matrix_argument(R, "R", m, m);
        const Eigen::MatrixXd f = matrix_argument(F, "F", m, n);
        const Eigen::VectorXd initial = vector_argument(x0, "x0", n);
        const py::gil_scoped_release release;
        return control::static_gain_cost(a, b, q, r, f, initial);
      },
      kStaticGainCostDoc, "A"_a, "B"_a, "Q"_a, "R"_a, "F"_a, "x0"_a);
}

}  // namespace beamlqr::python
