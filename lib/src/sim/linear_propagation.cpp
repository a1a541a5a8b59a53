#include "beamlqr/sim/linear_propagation.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <complex>
#include <cstddef>
#include <limits>
#include <string>
#include <unsupported/Eigen/MatrixFunctions>
#include <utility>
#include <vector>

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

// LAPACK (Fortran): the real nonsymmetric eigenproblem and the singular values.
extern "C" {
void dgeev_(const char* jobvl, const char* jobvr, const int* n, double* a, const int* lda,
            double* wr, double* wi, double* vl, const int* ldvl, double* vr, const int* ldvr,
            double* work, const int* lwork, int* info, std::size_t jobvl_length,
            std::size_t jobvr_length);
void dgesdd_(const char* jobz, const int* m, const int* n, double* a, const int* lda, double* s,
             double* u, const int* ldu, double* vt, const int* ldvt, double* work, const int* lwork,
             int* iwork, int* info, std::size_t jobz_length);
}

struct RealEigenvectors {
  bool ok = false;
  Eigen::VectorXcd eigenvalues;
  Eigen::MatrixXd vectors;  // dgeev's real form (LinearPropagator::eigenvectors_)
};

RealEigenvectors real_eigenvectors(Eigen::MatrixXd a) {
  const int n = static_cast<int>(a.rows());
  RealEigenvectors result;
  Eigen::VectorXd wr(n), wi(n);
  result.vectors.resize(n, n);
  const char no = 'N', yes = 'V';
  const int one = 1;
  double unused = 0.0, query = 0.0;
  int lwork = -1, info = 0;
  dgeev_(&no, &yes, &n, a.data(), &n, wr.data(), wi.data(), &unused, &one, result.vectors.data(),
         &n, &query, &lwork, &info, 1, 1);
  lwork = static_cast<int>(query);
  std::vector<double> work(static_cast<std::size_t>(std::max(lwork, 1)));
  dgeev_(&no, &yes, &n, a.data(), &n, wr.data(), wi.data(), &unused, &one, result.vectors.data(),
         &n, work.data(), &lwork, &info, 1, 1);
  if (info != 0) return result;
  result.eigenvalues.resize(n);
  for (int i = 0; i < n; ++i) result.eigenvalues(i) = {wr(i), wi(i)};
  result.ok = true;
  return result;
}

// The pair columns of the real form scaled by sqrt(2): the complex pair [v, conj(v)] is
// [Re v, Im v] [[1, 1], [i, -i]] and that 2 x 2 factor is sqrt(2) times a unitary matrix,
// so the complex V = (V_real S) U with U unitary and cond_2(V) = cond_2(V_real S).
double unit_eigenvector_condition(const Eigen::MatrixXd& vectors,
                                  const Eigen::VectorXcd& eigenvalues) {
  const int n = static_cast<int>(vectors.rows());
  Eigen::MatrixXd scaled = vectors;
  for (int j = 0; j < n; ++j) {
    if (eigenvalues(j).imag() != 0.0) scaled.col(j) *= std::sqrt(2.0);
  }
  Eigen::VectorXd sigma(n);
  const char values_only = 'N';
  const int one = 1;
  double unused = 0.0, query = 0.0;
  int lwork = -1, info = 0;
  std::vector<int> iwork(8 * static_cast<std::size_t>(n));
  dgesdd_(&values_only, &n, &n, scaled.data(), &n, sigma.data(), &unused, &one, &unused, &one,
          &query, &lwork, iwork.data(), &info, 1);
  lwork = static_cast<int>(query);
  std::vector<double> work(static_cast<std::size_t>(std::max(lwork, 1)));
  dgesdd_(&values_only, &n, &n, scaled.data(), &n, sigma.data(), &unused, &one, &unused, &one,
          work.data(), &lwork, iwork.data(), &info, 1);
  if (info != 0) return std::numeric_limits<double>::infinity();
  const double smallest = sigma(n - 1);
  return smallest > 0.0 ? sigma(0) / smallest : std::numeric_limits<double>::infinity();
}

// Output times per dgemm: a block of n x 256 weights.
constexpr Eigen::Index kTimesPerBlock = 256;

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

LinearPropagator::LinearPropagator(const Eigen::Ref<const Eigen::MatrixXd>& A,
                                   const PropagationOptions& options)
    : eigenvector_condition_(std::numeric_limits<double>::quiet_NaN()) {
  require(A.rows() == A.cols() && A.rows() > 0,
          std::string(kFunction) + ": A must be square and non-empty, got " + detail::shape(A));
  detail::require_finite(A, std::string(kFunction) + ": A");
  require(options.method == PropagationMethod::Automatic ||
              options.method == PropagationMethod::Eigendecomposition ||
              options.method == PropagationMethod::MatrixExponential,
          std::string(kFunction) + ": options.method = " +
              std::to_string(static_cast<int>(options.method)) + " is not a PropagationMethod");
  require(options.max_eigenvector_condition >= 1.0,
          std::string(kFunction) + ": max_eigenvector_condition must be >= 1, got " +
              std::to_string(options.max_eigenvector_condition));
  Balanced balanced = balance(A);
  balanced_ = std::move(balanced.matrix);
  scale_ = std::move(balanced.scale);
  if (options.method == PropagationMethod::MatrixExponential) return;

  RealEigenvectors eigen = real_eigenvectors(balanced_);
  eigenvector_condition_ = eigen.ok ? unit_eigenvector_condition(eigen.vectors, eigen.eigenvalues)
                                    : std::numeric_limits<double>::infinity();
  eigendecomposition_ = std::isfinite(eigenvector_condition_) &&
                        eigenvector_condition_ <= options.max_eigenvector_condition;
  if (eigendecomposition_) {
    eigenvalues_ = std::move(eigen.eigenvalues);
    eigenvectors_ = std::move(eigen.vectors);
    eigenvector_lu_.compute(eigenvectors_);
  } else if (options.method == PropagationMethod::Eigendecomposition) {
    throw NumericalError(std::string(kFunction) +
                         ": A is not diagonalizable within the condition bound: cond_2(V) = " +
                         std::to_string(eigenvector_condition_) + " > " +
                         std::to_string(options.max_eigenvector_condition));
  }
}

Trajectory LinearPropagator::propagate(const Eigen::Ref<const Eigen::VectorXd>& x0,
                                       const Eigen::Ref<const Eigen::VectorXd>& times) const {
  require(x0.size() == size(), std::string(kFunction) + ": x0 has " + std::to_string(x0.size()) +
                                   " entries, A is " + std::to_string(size()) + "x" +
                                   std::to_string(size()));
  detail::require_finite(x0, std::string(kFunction) + ": x0");
  detail::require_output_times(times, kFunction);
  Trajectory result;
  result.times = times;
  result.states.resize(size(), times.size());
  result.eigenvector_condition = eigenvector_condition_;
  if (eigendecomposition_) {
    propagate_by_eigendecomposition(x0, result);
  } else {
    propagate_by_matrix_exponential(x0, result);
  }
  return with_finite_check(std::move(result));
}

// x(t) = D V e^{Lambda t} V^{-1} D^{-1} x0 in real arithmetic: with y = V_real^{-1} D^{-1} x0,
// a conjugate pair (columns j, j+1 = Re v, Im v) contributes 2 Re(v c e^{lambda t}) with
// c = (y_j - i y_{j+1}) / 2, i.e. weights 2 Re(c e^{lambda t}) and -2 Im(c e^{lambda t}).
void LinearPropagator::propagate_by_eigendecomposition(const Eigen::Ref<const Eigen::VectorXd>& x0,
                                                       Trajectory& result) const {
  const Eigen::VectorXd y = eigenvector_lu_.solve(x0.cwiseQuotient(scale_));
  const Eigen::Index n = size();
  const Eigen::Index count = result.times.size();
  Eigen::MatrixXd weights(n, std::min(count, kTimesPerBlock));
  for (Eigen::Index first = 0; first < count; first += kTimesPerBlock) {
    const Eigen::Index block = std::min(kTimesPerBlock, count - first);
    for (Eigen::Index k = 0; k < block; ++k) {
      const double elapsed = result.times(first + k) - result.times(0);
      for (Eigen::Index i = 0; i < n; ++i) {
        const std::complex<double> lambda = eigenvalues_(i);
        if (lambda.imag() == 0.0) {
          weights(i, k) = std::exp(lambda.real() * elapsed) * y(i);
        } else {
          const std::complex<double> c(y(i) / 2.0, -y(i + 1) / 2.0);
          const std::complex<double> z = std::exp(lambda * elapsed) * c;
          weights(i, k) = 2.0 * z.real();
          weights(i + 1, k) = -2.0 * z.imag();
          ++i;
        }
      }
    }
    result.states.middleCols(first, block).noalias() = eigenvectors_ * weights.leftCols(block);
    result.states.middleCols(first, block) =
        scale_.asDiagonal() * result.states.middleCols(first, block);
  }
  result.states.col(0) = x0;
  result.method = "eigendecomposition";
  result.steps = 0;
}

void LinearPropagator::propagate_by_matrix_exponential(const Eigen::Ref<const Eigen::VectorXd>& x0,
                                                       Trajectory& result) const {
  const Eigen::Index count = result.times.size();
  Eigen::VectorXd scaled = x0.cwiseQuotient(scale_);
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
      const Eigen::MatrixXd scaled_generator = balanced_ * step;
      transition = scaled_generator.exp();
      transition_step = step;
      ++result.steps;
    }
    next.noalias() = transition * scaled;
    scaled.swap(next);
    result.states.col(k) = scaled.cwiseProduct(scale_);
  }
}

Trajectory propagate_linear(const Eigen::Ref<const Eigen::MatrixXd>& A,
                            const Eigen::Ref<const Eigen::VectorXd>& x0,
                            const Eigen::Ref<const Eigen::VectorXd>& times,
                            const PropagationOptions& options) {
  detail::require_system(A, x0, kFunction);
  detail::require_output_times(times, kFunction);
  return LinearPropagator(A, options).propagate(x0, times);
}

}  // namespace beamlqr::sim
