#include "beamlqr/sim/linear_propagation.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/SVD>
#include <cmath>
#include <complex>
#include <limits>
#include <string>
#include <unsupported/Eigen/MatrixFunctions>

#include "input_checks.hpp"

namespace beamlqr::sim {
namespace {

constexpr const char* kFunction = "propagate_linear";

// Parlett-Reinsch balancing with radix 2 (as LAPACK dgebal without permutations): a diagonal
// D of powers of two with the off-diagonal row and column 1-norms of D^{-1} A D within a
// factor of 2. Powers of two make the similarity exact in floating point.
struct Balanced {
  Eigen::MatrixXd matrix;  // D^{-1} A D
  Eigen::VectorXd scale;   // diag(D)
};

Balanced balance(const Eigen::Ref<const Eigen::MatrixXd>& A) {
  Balanced b{A, Eigen::VectorXd::Ones(A.rows())};
  Eigen::MatrixXd& m = b.matrix;
  const Eigen::Index n = m.rows();
  bool converged = false;
  while (!converged) {
    converged = true;
    for (Eigen::Index i = 0; i < n; ++i) {
      const double column = m.col(i).cwiseAbs().sum() - std::abs(m(i, i));
      const double row = m.row(i).cwiseAbs().sum() - std::abs(m(i, i));
      if (column == 0.0 || row == 0.0) continue;
      double c = column;
      double f = 1.0;
      while (c < row / 2.0) {
        c *= 4.0;
        f *= 2.0;
      }
      while (c > row * 2.0) {
        c /= 4.0;
        f /= 2.0;
      }
      // Accept only a real reduction of the norm sum (the 0.95 of dgebal), so it terminates.
      if ((c + row) / f < 0.95 * (column + row)) {
        converged = false;
        b.scale(i) *= f;
        m.col(i) *= f;
        m.row(i) /= f;
      }
    }
  }
  return b;
}

// Steps t_{k+1} - t_k that agree to the rounding of the times themselves count as one step.
bool is_uniform(const Eigen::Ref<const Eigen::VectorXd>& times, double* step) {
  const Eigen::Index intervals = times.size() - 1;
  *step = (times(intervals) - times(0)) / static_cast<double>(intervals);
  const double slack = 8.0 * std::numeric_limits<double>::epsilon() *
                       std::max(std::abs(times(0)), std::abs(times(intervals)));
  for (Eigen::Index k = 0; k < intervals; ++k) {
    if (std::abs(times(k + 1) - times(k) - *step) > slack) return false;
  }
  return true;
}

struct EigenFactors {
  bool ok = false;
  Eigen::VectorXcd eigenvalues;
  Eigen::MatrixXcd eigenvectors;  // unit columns (Eigen's convention)
  double condition = std::numeric_limits<double>::infinity();
};

EigenFactors factor(const Eigen::MatrixXd& balanced) {
  EigenFactors f;
  const Eigen::EigenSolver<Eigen::MatrixXd> solver(balanced, true);
  if (solver.info() != Eigen::Success) return f;
  f.eigenvalues = solver.eigenvalues();
  f.eigenvectors = solver.eigenvectors();
  const Eigen::BDCSVD<Eigen::MatrixXcd> svd(f.eigenvectors);
  const Eigen::VectorXd& sigma = svd.singularValues();
  const double smallest = sigma(sigma.size() - 1);
  f.condition = smallest > 0.0 ? sigma(0) / smallest : std::numeric_limits<double>::infinity();
  f.ok = std::isfinite(f.condition);
  return f;
}

void propagate_by_eigendecomposition(const EigenFactors& f, const Balanced& b,
                                     const Eigen::Ref<const Eigen::VectorXd>& x0,
                                     Trajectory& result) {
  const Eigen::VectorXd scaled_x0 = x0.cwiseQuotient(b.scale);
  const Eigen::VectorXcd coefficients =
      f.eigenvectors.partialPivLu().solve(scaled_x0.cast<std::complex<double>>());
  const Eigen::Index n = x0.size();
  Eigen::VectorXcd weighted(n);
  result.states.col(0) = x0;
  for (Eigen::Index k = 1; k < result.times.size(); ++k) {
    const double elapsed = result.times(k) - result.times(0);
    for (Eigen::Index i = 0; i < n; ++i) {
      weighted(i) = std::exp(f.eigenvalues(i) * elapsed) * coefficients(i);
    }
    result.states.col(k) = (f.eigenvectors * weighted).real().cwiseProduct(b.scale);
  }
  result.method = "eigendecomposition";
  result.steps = 0;
}

void propagate_by_matrix_exponential(const Balanced& b, const Eigen::Ref<const Eigen::VectorXd>& x0,
                                     Trajectory& result) {
  const Eigen::Index count = result.times.size();
  Eigen::VectorXd scaled = x0.cwiseQuotient(b.scale);
  result.states.col(0) = x0;
  result.method = "matrix-exponential";
  result.steps = 0;
  if (count == 1) return;
  double uniform_step = 0.0;
  const bool uniform = is_uniform(result.times, &uniform_step);
  Eigen::MatrixXd transition;
  double transition_step = std::numeric_limits<double>::quiet_NaN();
  Eigen::VectorXd next(scaled.size());
  for (Eigen::Index k = 1; k < count; ++k) {
    const double step = uniform ? uniform_step : result.times(k) - result.times(k - 1);
    if (!(step == transition_step)) {
      const Eigen::MatrixXd scaled_generator = b.matrix * step;
      transition = scaled_generator.exp();
      transition_step = step;
      ++result.steps;
    }
    next.noalias() = transition * scaled;
    scaled.swap(next);
    result.states.col(k) = scaled.cwiseProduct(b.scale);
  }
}

// Success unless a state overflowed (an unstable A over a long horizon): then the status
// says where, and the states stay as computed.
Trajectory with_finite_check(Trajectory result) {
  for (Eigen::Index k = 0; k < result.states.cols(); ++k) {
    if (!result.states.col(k).allFinite()) {
      result.message = std::string(kFunction) + ": the state is not finite (overflow) from t = " +
                       std::to_string(result.times(k)) + " s on";
      return result;
    }
  }
  result.info = ComputationInfo::Success;
  return result;
}

}  // namespace

Trajectory propagate_linear(const Eigen::Ref<const Eigen::MatrixXd>& A,
                            const Eigen::Ref<const Eigen::VectorXd>& x0,
                            const Eigen::Ref<const Eigen::VectorXd>& times,
                            const PropagationOptions& options) {
  detail::require_system(A, x0, kFunction);
  detail::require_output_times(times, kFunction);
  require(options.method == PropagationMethod::Automatic ||
              options.method == PropagationMethod::Eigendecomposition ||
              options.method == PropagationMethod::MatrixExponential,
          std::string(kFunction) + ": options.method = " +
              std::to_string(static_cast<int>(options.method)) + " is not a PropagationMethod");
  require(options.max_eigenvector_condition >= 1.0,
          std::string(kFunction) + ": max_eigenvector_condition must be >= 1, got " +
              std::to_string(options.max_eigenvector_condition));

  Trajectory result;
  result.times = times;
  result.states.resize(A.rows(), times.size());
  const Balanced balanced = balance(A);

  if (options.method != PropagationMethod::MatrixExponential) {
    const EigenFactors factors = factor(balanced.matrix);
    result.eigenvector_condition = factors.condition;
    const bool usable = factors.ok && factors.condition <= options.max_eigenvector_condition;
    if (usable) {
      propagate_by_eigendecomposition(factors, balanced, x0, result);
      return with_finite_check(std::move(result));
    }
    if (options.method == PropagationMethod::Eigendecomposition) {
      throw NumericalError(std::string(kFunction) +
                           ": A is not diagonalizable within the condition bound: cond_2(V) = " +
                           std::to_string(factors.condition) + " > " +
                           std::to_string(options.max_eigenvector_condition));
    }
  }
  propagate_by_matrix_exponential(balanced, x0, result);
  return with_finite_check(std::move(result));
}

}  // namespace beamlqr::sim
