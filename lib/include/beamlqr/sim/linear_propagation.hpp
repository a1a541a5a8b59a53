#pragma once
/// @file
/// Exact propagation of a linear time-invariant system x' = A x (a closed loop A - B F): a
/// propagator that factors A once for any number of initial states and output grids, and the
/// one-shot propagate_linear.

#include <Eigen/Core>
#include <Eigen/LU>

#include "beamlqr/sim/trajectory.hpp"

namespace beamlqr::sim {

/// How propagate_linear evaluates e^{A t}.
enum class PropagationMethod {
  Automatic,           ///< eigendecomposition if well conditioned, else matrix exponential
  Eigendecomposition,  ///< x(t) = V e^{Lambda (t - t_0)} V^{-1} x_0, any output times
  MatrixExponential    ///< x_{k+1} = e^{A (t_{k+1} - t_k)} x_k, Pade scaling and squaring
};

struct PropagationOptions {
  PropagationMethod method = PropagationMethod::Automatic;
  /// Automatic uses the eigendecomposition only while cond_2(V) <= this bound. Its error is
  /// about cond_2(V) * n * eps relative to ||x||, so 1e4 keeps it below ~1e-10 for n ~ 200.
  double max_eigenvector_condition = 1e4;
};

/// e^{A t} x_0 for a fixed A: the balancing and the eigendecomposition (or, for an
/// ill-conditioned or defective A, the balanced matrix for the exponentials) are computed
/// once, so that several responses of one closed loop cost one factorization.
///
/// Both methods first balance A by an exact power-of-two diagonal similarity
/// A~ = D^{-1} A D (Parlett and Reinsch 1969): for structural systems x = [q; q'] this removes
/// the omega^2 : 1 disparity of the rows, which otherwise makes V look ill conditioned
/// (cond ~ omega_max) and inflates ||A t||. On A~:
///  - Eigendecomposition: V, Lambda from LAPACK dgeev in its real form (a conjugate pair as
///    the real and imaginary parts of one vector); the outputs are real products of V with
///    the modal weights, one BLAS dgemm per block of times; nothing accumulates from output to
///    output (Re lambda <= 0 keeps every factor e^{lambda t} bounded), the only growth being the
///    phase error eps |lambda| t that rounding lambda and t already implies. Needs a diagonalizable
///    A with cond_2(V) modest: the condition is measured and stored.
///  - MatrixExponential: e^{A~ h} by Higham's (2005) Pade-13 scaling and squaring
///    (Eigen's MatrixFunctions), accurate to its condition (~ ||A~ h|| eps) for any step h,
///    however stiff; one exponential per distinct step, and a grid whose steps agree within
///    8 eps max|t| is stepped with the one h = (t_last - t_0) / steps. Works for defective A
///    (e.g. a double integrator); over k steps the error grows like (k + ||A~|| t) eps.
class LinearPropagator {
 public:
  /// @throws std::invalid_argument if A is not square or not finite, or options.method is
  ///   not one of the enumerators.
  /// @throws beamlqr::NumericalError if Eigendecomposition was requested and A is not
  ///   diagonalizable to the stated condition bound.
  explicit LinearPropagator(const Eigen::Ref<const Eigen::MatrixXd>& A,
                            const PropagationOptions& options = {});

  /// x(t_k) = e^{A (t_k - t_0)} x_0 at every output time t_k = times(k), t_0 = times(0).
  /// A state that overflows (an unstable A over a long horizon) is reported as info =
  /// NumericalIssue with the first time it is not finite in `message`, never as a success.
  /// @throws std::invalid_argument if x0 does not conform or is not finite, or times is
  ///   empty, not finite or not strictly increasing.
  [[nodiscard]] Trajectory propagate(const Eigen::Ref<const Eigen::VectorXd>& x0,
                                     const Eigen::Ref<const Eigen::VectorXd>& times) const;

  /// cond_2 of the unit-column eigenvector matrix of the balanced A (+inf if defective).
  [[nodiscard]] double eigenvector_condition() const noexcept { return eigenvector_condition_; }
  [[nodiscard]] Eigen::Index size() const noexcept { return balanced_.rows(); }

 private:
  void propagate_by_eigendecomposition(const Eigen::Ref<const Eigen::VectorXd>& x0,
                                       Trajectory& result) const;
  void propagate_by_matrix_exponential(const Eigen::Ref<const Eigen::VectorXd>& x0,
                                       Trajectory& result) const;

  Eigen::MatrixXd balanced_;  // D^{-1} A D
  Eigen::VectorXd scale_;     // diag(D)
  bool eigendecomposition_ = false;
  Eigen::VectorXcd eigenvalues_;
  // LAPACK's real form: column j for a real lambda_j; columns j, j+1 the real and imaginary
  // parts of the unit eigenvector of lambda_j (Im lambda_j > 0) and of its conjugate.
  Eigen::MatrixXd eigenvectors_;
  Eigen::PartialPivLU<Eigen::MatrixXd> eigenvector_lu_;
  double eigenvector_condition_ = 0.0;
};

/// LinearPropagator(A, options).propagate(x0, times).
/// @throws as the constructor and propagate.
[[nodiscard]] Trajectory propagate_linear(const Eigen::Ref<const Eigen::MatrixXd>& A,
                                          const Eigen::Ref<const Eigen::VectorXd>& x0,
                                          const Eigen::Ref<const Eigen::VectorXd>& times,
                                          const PropagationOptions& options = {});

}  // namespace beamlqr::sim
