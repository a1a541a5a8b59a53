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
      [](py::handle A, py::handle Q) {
        const Eigen::MatrixXd a = matrix_argument(A, "A");
        const Eigen::MatrixXd q = matrix_argument(Q, "Q", a.rows(), a.rows());
        const py::gil_scoped_release release;
        return Eigen::MatrixXd(control::solve_lyapunov(a, q));
      },
      kSolveLyapunovDoc, "A"_a, "Q"_a);

  module.def(
      "lyapunov_relative_residual",
      [](py::handle A, py::handle Q, py::handle X) {
        const Eigen::MatrixXd a = matrix_argument(A, "A");
        const Eigen::Index n = a.rows();
        if (a.cols() != n) throw py::value_error("A must be square");
        return control::lyapunov_relative_residual<double>(a, matrix_argument(Q, "Q", n, n),
                                                           matrix_argument(X, "X", n, n));
      },
      "||A^T X + X A + Q||_F / (||Q||_F + 2 ||A^T X||_F), the backward-error measure of a "
      "Lyapunov solution.",
      "A"_a, "Q"_a, "X"_a);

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
      [](py::handle A, py::handle B, py::handle Q, py::handle R, py::handle F, py::handle x0) {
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
