// The normalised clamped-clamped beam (unit length, EI = rho A = 1): roots, modes, feedback
// kernels and the Green's function (beamlqr/analytic/). The scalar functions of x act
// element-wise on NumPy arrays of any shape, with broadcasting.

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "analytic_options.hpp"
#include "array_arguments.hpp"
#include "beamlqr/analytic/feedback_kernel.hpp"
#include "beamlqr/analytic/green_function.hpp"
#include "beamlqr/analytic/infinite_beam_kernel.hpp"
#include "beamlqr/analytic/modal_riccati_gains.hpp"
#include "beamlqr/analytic/modes.hpp"
#include "beamlqr/analytic/spectrum.hpp"
#include "beamlqr/core/allocation_budget.hpp"
#include "bindings.hpp"
#include "option_names.hpp"
#include "study_options.hpp"

namespace py = pybind11;
using namespace pybind11::literals;

namespace beamlqr::python {
namespace {

using analytic::ClampedClampedMode;
using analytic::ModeNormalization;

using ForcedArray = py::array_t<double, py::array::forcecast>;

// f applied to every entry of the checked array `x` (a float for a scalar x).
template <class Function>
py::object elementwise(const Function& f, py::object x, const char* name) {
  return py::vectorize(f)(ForcedArray(real_array_argument(x, name)));
}

// Entries of the broadcast of shapes `a` and `b` (NumPy's rule: aligned from the last axis,
// an extent of 1 stretches); incompatible shapes count as `a` (vectorize refuses them).
std::int64_t broadcast_entries(const py::array& a, const py::array& b) {
  const py::ssize_t ndim = std::max(a.ndim(), b.ndim());
  std::int64_t entries = 1;
  for (py::ssize_t axis = 1; axis <= ndim; ++axis) {
    const py::ssize_t from_a = axis <= a.ndim() ? a.shape(a.ndim() - axis) : 1;
    const py::ssize_t from_b = axis <= b.ndim() ? b.shape(b.ndim() - axis) : 1;
    if (from_a != from_b && from_a != 1 && from_b != 1) return a.size();
    const std::int64_t extent = from_a == 1 ? from_b : from_a;
    if (extent != 0 && entries > std::numeric_limits<std::int64_t>::max() / extent)
      return std::numeric_limits<std::int64_t>::max();
    entries *= extent;
  }
  return entries;
}

// f(x, y) with NumPy broadcasting of the checked arrays; the broadcast result is checked too,
// since two small arguments can broadcast to a huge one.
template <class Function>
py::object elementwise(const Function& f, py::object x, const char* x_name, py::object y,
                       const char* y_name) {
  const ForcedArray xs(real_array_argument(x, x_name));
  const ForcedArray ys(real_array_argument(y, y_name));
  const std::int64_t entries = broadcast_entries(xs, ys);
  require_allocation(std::string(x_name) + " and " + y_name + ": a broadcast result of " +
                         std::to_string(entries) + " float64 entries",
                     ByteCount::doubles(entries));
  return py::vectorize(f)(xs, ys);
}

// A 0-d or 1-D array of points as a vector.
Eigen::VectorXd points_argument(const py::object& value, const char* name) {
  const py::array_t<double> points = real_array_argument(value, name);
  if (points.ndim() > 1) {
    throw py::value_error(std::string(name) + " must be a scalar or a 1-D array, got " +
                          std::to_string(points.ndim()) + " dimensions");
  }
  return Eigen::Map<const Eigen::VectorXd>(points.data(), points.size());
}

constexpr const char* kModeDoc =
    R"doc(The n-th clamped-clamped mode h_n(x) = cos kx - cosh kx - sigma (sin kx - sinh kx) (paper eq. 7), k = k_n.

Evaluated with decaying exponentials only, accurate to a few k eps for n = 1 and n = 10^6
alike (the textbook form is meaningless from n ~ 12). normalization: 'mass'
(||h_n||_2 = 1: the mass normalisation of the beam with rho A = 1 on unit length) or 'paper'
(||h_n||^2 = k_n^4 / (1 + k_n^4), paper Appendix A.2).
Raises ValueError if n < 1 or normalization is 'unit-max' (finite element beam only).)doc";

constexpr const char* kFeedbackKernelDoc =
    R"doc(The truncated feedback kernel K(x_i, xi_j) = sum_{n <= ntr} w_n h_n(x_i) h_n(xi_j) in the unit-norm modes (paper Section 2, eqs. 26-30).

kernel: 'paper' (beta_n = sqrt(1 + 1/gamma_n), eq. 26), 'velocity' (the exact velocity
kernel K_v), 'position' (the exact position kernel K_p) or 'green' (1/gamma_n: the truncated
Green's function). cost: 'state' or 'energy'; control_weight: c, the cost's c u^2 term
(velocity and position only). x and xi: points in [0, 1] (scalars or 1-D arrays); the result
has shape (len(x), len(xi)). One mode table per point set and one matrix product
(clamped_clamped_mode_table, feedback_kernel_weights, modal_kernel_matrix).
Raises ValueError if ntr < 1, c is not finite and positive or a point is outside [0, 1].)doc";

}  // namespace

void bind_analytic(py::module_& module) {
  module.def("clamped_clamped_root", &analytic::clamped_clamped_root,
             "The n-th positive root k_n of cos k cosh k = 1 (paper eq. 8), n >= 1, to full "
             "double precision (TOMS 748 on the offset from the asymptote (n + 1/2) pi). The "
             "natural frequency of the normalised beam is k_n^2.\n\nRaises ValueError if n < 1; "
             "beamlqr.NumericalError if the root finder exhausts its iterations.",
             "n"_a);
  module.def(
      "clamped_clamped_roots",
      [](int count) {
        // The roots, and the NumPy array they are copied into.
        require_allocation(
            "clamped_clamped_roots: " + std::to_string(count) + " roots and their NumPy copy",
            ByteCount::doubles(std::max(count, 0)) * 2);
        const std::vector<double> roots = analytic::clamped_clamped_roots(count);
        return Eigen::VectorXd(Eigen::Map<const Eigen::VectorXd>(
            roots.data(), static_cast<Eigen::Index>(roots.size())));
      },
      "The first `count` roots k_1 < ... < k_count as a float64 array.\n\nRaises ValueError "
      "if count < 1.",
      "count"_a);
  module.def(
      "clamped_clamped_sigma",
      [](py::object k) {
        return elementwise([](double value) { return analytic::clamped_clamped_sigma(value); }, k,
                           "k");
      },
      "sigma(k) = (cosh k - cos k) / (sinh k - sin k) (paper eq. 7), element-wise, evaluated "
      "without overflow.\n\nRaises ValueError if k is not finite or k < 1.",
      "k"_a);

  py::class_<ClampedClampedMode>(module, "ClampedClampedMode", kModeDoc)
      .def(py::init([](int n, const std::string& normalization) {
             return ClampedClampedMode(n, mode_normalization_argument(normalization));
           }),
           "n"_a, "normalization"_a = to_string(ModeNormalization::MassNormalized))
      .def_property_readonly("index", &ClampedClampedMode::index, "n.")
      .def_property_readonly("wavenumber", &ClampedClampedMode::wavenumber, "k_n.")
      .def_property_readonly("sigma", &ClampedClampedMode::sigma, "sigma(k_n).")
      .def_property_readonly(
          "normalization",
          [](const ClampedClampedMode& mode) {
            return std::string(to_string(mode.normalization()));
          },
          "'unit-l2' or 'paper'.")
      .def_property_readonly("norm_squared", &ClampedClampedMode::norm_squared,
                             "||h_n||^2 of this normalisation: 1, or k^4 / (1 + k^4).")
      .def(
          "value",
          [](const ClampedClampedMode& mode, py::object x) {
            return elementwise([&mode](double point) { return mode.value(point); }, x, "x");
          },
          "h_n(x), element-wise.\n\nRaises ValueError unless 0 <= x <= 1.", "x"_a)
      .def(
          "derivatives",
          [](const ClampedClampedMode& mode, py::object x) {
            const auto derivative = [&mode, x](double analytic::ModeDerivatives::*order) {
              return elementwise(
                  [&mode, order](double point) { return mode.derivatives(point).*order; }, x, "x");
            };
            return py::make_tuple(derivative(&analytic::ModeDerivatives::value),
                                  derivative(&analytic::ModeDerivatives::first),
                                  derivative(&analytic::ModeDerivatives::second),
                                  derivative(&analytic::ModeDerivatives::third));
          },
          "(h, h', h'', h''') at x, element-wise: a tuple of four arrays shaped like x.\n\n"
          "Raises ValueError unless 0 <= x <= 1.",
          "x"_a)
      .def("__repr__", [](const ClampedClampedMode& mode) {
        return "<beamlqr.ClampedClampedMode n=" + std::to_string(mode.index()) + " " +
               to_string(mode.normalization()) + ">";
      });

  module.def(
      "clamped_clamped_green_function",
      [](py::object x, py::object xi) {
        return elementwise(
            [](double a, double b) { return analytic::clamped_clamped_green_function(a, b); }, x,
            "x", xi, "xi");
      },
      "Green's function of d^4/dx^4 on [0, 1] with clamped ends, G(x, xi) = (1 - xi)^2 x^2 "
      "[3 xi - x (1 + 2 xi)] / 6 for x <= xi (symmetric), element-wise with broadcasting: the "
      "static deflection under a unit point load at xi; sum_n h_n(x) h_n(xi) / k_n^4 = G. "
      "Maximum G(1/2, 1/2) = 1/192.\n\nRaises ValueError unless 0 <= x, xi <= 1.",
      "x"_a, "xi"_a);

  module.def(
      "clamped_clamped_mode_table",
      [](py::object points, int ntr, const std::string& normalization) {
        return analytic::clamped_clamped_mode_table(points_argument(points, "points"), ntr,
                                                    mode_normalization_argument(normalization));
      },
      "Mode table T[i, n - 1] = h_n(points[i]), n = 1..ntr (shape len(points) x ntr), with "
      "the stable modes of ClampedClampedMode.\n\nRaises ValueError if ntr < 1 or a point "
      "lies outside [0, 1].",
      "points"_a, "ntr"_a, "normalization"_a = to_string(ModeNormalization::MassNormalized));

  py::class_<analytic::ModalKernelWeights>(
      module, "ModalKernelWeights",
      "The modal weights of a kernel split as w_n = w_inf + r_n: the delta part w_inf and the "
      "regular part r_n = O(1/gamma_n); the truncated kernel is w_inf D_N + K_reg,N.")
      .def_readonly("delta_weight", &analytic::ModalKernelWeights::delta_weight,
                    "w_inf: the kernel is w_inf delta(x - xi) + K_reg.")
      .def_readonly("weights", &analytic::ModalKernelWeights::weights, "w_1..w_N.")
      .def_readonly("regular_weights", &analytic::ModalKernelWeights::regular_weights,
                    "r_n = w_n - w_inf, evaluated without cancellation.")
      .def_readonly("green_coefficient", &analytic::ModalKernelWeights::green_coefficient,
                    "c = lim gamma_n r_n: K_reg,N -> c G.");

  module.def(
      "feedback_kernel_weights",
      [](const std::string& kernel, int ntr, const std::string& cost,
         const std::string& normalization, double control_weight) {
        return analytic::feedback_kernel_weights(
            parse_feedback_kernel(kernel), ntr, parse_cost_weighting(cost),
            mode_normalization_argument(normalization), control_weight);
      },
      "The weights w_n, n = 1..ntr, of `kernel` ('paper', 'velocity', 'position', 'green') "
      "for modes scaled as `normalization` ('mass': the weights of the unit-norm modes; "
      "'paper': w_n / ||h_n||^2, so that the paper's kernel gives alpha_n of eq. 27). cost "
      "('state' or 'energy') and control_weight c matter for velocity and position only.\n\n"
      "Raises ValueError if ntr < 1 or c is not finite and positive.",
      "kernel"_a, "ntr"_a, "cost"_a = to_string(analytic::CostWeighting::State),
      "normalization"_a = to_string(ModeNormalization::MassNormalized), "control_weight"_a = 1.0);

  module.def(
      "modal_kernel_matrix",
      [](py::object row_modes, py::object column_modes, py::object weights) {
        const Eigen::VectorXd w = vector_argument(weights, "weights");
        return analytic::modal_kernel_matrix(
            matrix_argument(row_modes, "row_modes", -1, w.size()),
            matrix_argument(column_modes, "column_modes", -1, w.size()), w);
      },
      "K[i, j] = sum_n w_n T_x[i, n] T_xi[j, n] = T_x diag(w) T_xi^T, one matrix product.\n\n"
      "Raises ValueError unless both tables have len(weights) columns.",
      "row_modes"_a, "column_modes"_a, "weights"_a);

  module.def(
      "feedback_kernel",
      [](const std::string& kernel, py::object x, py::object xi, int ntr, const std::string& cost,
         double control_weight) {
        const Eigen::VectorXd rows = points_argument(x, "x"), columns = points_argument(xi, "xi");
        // Alive together: both mode tables, the kernel and the product's temporary (row
        // table times the weights), checked before the first table exists.
        const std::int64_t modes = std::max(ntr, 0);
        require_allocation("feedback_kernel: a " + std::to_string(rows.size()) + " x " +
                               std::to_string(columns.size()) + " kernel from " +
                               std::to_string(modes) + " modes (two mode tables and the kernel)",
                           ByteCount::dense_matrix(rows.size(), modes) * 2 +
                               ByteCount::dense_matrix(columns.size(), modes) +
                               ByteCount::dense_matrix(rows.size(), columns.size()));
        const analytic::ModalKernelWeights weights = analytic::feedback_kernel_weights(
            parse_feedback_kernel(kernel), ntr, parse_cost_weighting(cost),
            ModeNormalization::MassNormalized, control_weight);
        return analytic::modal_kernel_matrix(analytic::clamped_clamped_mode_table(rows, ntr),
                                             analytic::clamped_clamped_mode_table(columns, ntr),
                                             weights.weights);
      },
      kFeedbackKernelDoc, "kernel"_a, "x"_a, "xi"_a, "ntr"_a, "cost"_a = "state",
      "control_weight"_a = 1.0);

  module.def(
      "infinite_beam_position_kernel",
      [](py::object s, double control_weight) {
        return elementwise(
            [control_weight](double offset) {
              return analytic::infinite_beam_position_kernel(offset, control_weight);
            },
            s, "s");
      },
      "K_p(s) = lambda^5 kappa(lambda s), lambda = c^(-1/8): the optimal position feedback of "
      "the infinite normalised beam with cost int int (w^2 + w_t^2 + c u^2) at offset s, "
      "element-wise (GSL QAWF quadrature, absolute error below 1e-14 in kappa).\n\nRaises "
      "ValueError unless c is finite and positive; beamlqr.NumericalError if the quadrature "
      "fails.",
      "s"_a, "control_weight"_a);
}

}  // namespace beamlqr::python
