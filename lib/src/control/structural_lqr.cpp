#include "beamlqr/control/structural_lqr.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <memory>
#include <string>

#include "beamlqr/control/detail/hamiltonian_balancing.hpp"
#include "beamlqr/control/detail/input_checks.hpp"
#include "beamlqr/control/detail/text.hpp"
#include "beamlqr/control/riccati_scaling.hpp"

namespace beamlqr::control {
namespace {

using detail::size_text;
using detail::to_text;
using Matrix = Eigen::MatrixXd;
using Vector = Eigen::VectorXd;
constexpr double kEpsilon = std::numeric_limits<double>::epsilon();
const std::string kFunction = "structural_lqr";

void require_size(const char* name, const Matrix& M, Eigen::Index rows, Eigen::Index cols) {
  require(M.rows() == rows && M.cols() == cols, kFunction + ": " + name + " must be " +
                                                    std::to_string(rows) + " x " +
                                                    std::to_string(cols) + ", got " + size_text(M));
  require(M.allFinite(), kFunction + ": " + name + " has non-finite entries");
}

Matrix symmetric_part(const Matrix& M) { return (M + M.transpose()) / 2.0; }

// Throws unless the symmetric n x n matrix X (modal: congruent to the caller's matrix, so of
// the same inertia) is positive semidefinite: eigenvalues above -4 n eps ||X||_2 are
// round-off of zero. A diagonal X has its diagonal for eigenvalues.
void require_semidefinite(const std::string& name, const Matrix& X, bool diagonal) {
  const Vector eigenvalues =
      diagonal
          ? Vector(X.diagonal())
          : Vector(Eigen::SelfAdjointEigenSolver<Matrix>(X, Eigen::EigenvaluesOnly).eigenvalues());
  const double smallest = eigenvalues.minCoeff();
  const double norm = std::max(-smallest, eigenvalues.maxCoeff());
  require(smallest >= -4.0 * static_cast<double>(X.rows()) * kEpsilon * norm,
          kFunction + ": " + name + " is not positive semidefinite (smallest eigenvalue " +
              to_text(smallest) + ", largest " + to_text(eigenvalues.maxCoeff()) + ")");
}

// K Phi = M Phi Omega^2 with Phi^T M Phi = I, frequencies ascending.
struct ModalBasis {
  Matrix shapes;                       // Phi
  Matrix mass_shapes;                  // M Phi = Phi^-T
  Vector frequencies;                  // omega_i >= 0
  Vector scale;                        // sigma_i: omega_i, or 1 for a zero frequency
  Vector modal_spring;                 // a_i = omega_i^2 / sigma_i: omega_i, or 0
  double orthonormality_defect = 0.0;  // max |Phi^T M Phi - I|
};

// Reduction by the Cholesky factor of M, M = L L^T: L^-1 K L^-T y = omega^2 y, Phi = L^-T Y
// (the LAPACK dsygv reduction). The symmetric eigensolver's backward error eps omega_max^2
// is then absolute in omega^2, but Phi is M-orthonormal to round-off; factoring K instead
// (fem::compute_modal_model) keeps the low omega_i relatively accurate but loses the
// M-orthogonality of the top modes by eps omega_max^2 / omega_1^2, which the decoupling and
// the nodal residual cannot afford. With a factor K = B^T B, L^-1 K L^-T = X^T X for
// X = B L^-T, so omega_i and Y are the singular values and right singular vectors of X:
// Y stays orthogonal and the backward error of the SVD, eps omega_max, is absolute in omega
// (Demmel 1997, Applied Numerical Linear Algebra, Sec. 5.4). By Sylvester's law of inertia
// the omega^2 have the signs of K's eigenvalues, so K >= 0 is checked here.
ModalBasis modal_basis(const Matrix& mass, const Matrix& stiffness, const Matrix& factor) {
  const Eigen::Index n = mass.rows();
  const Matrix symmetric_mass = symmetric_part(mass);
  const Eigen::LLT<Matrix> cholesky(symmetric_mass);
  require(detail::positive_definite(cholesky, symmetric_mass),
          kFunction + ": M is not positive definite (Cholesky factorization failed or a pivot " +
              "is below n eps max |M| = " +
              to_text(static_cast<double>(n) * kEpsilon * symmetric_mass.cwiseAbs().maxCoeff()) +
              ")");
  Vector omega_squared;  // ascending
  Matrix Y;
  double zero_level = 0.0;
  if (factor.size() > 0) {
    Matrix scaled = factor.transpose();       // B^T, n x r
    cholesky.matrixL().solveInPlace(scaled);  // L^-1 B^T = X^T
    const Eigen::BDCSVD<Matrix> svd(scaled.transpose(), Eigen::ComputeFullV);
    if (svd.info() != Eigen::Success)
      throw NumericalError(kFunction + ": the SVD of B L^-T did not converge");
    // Singular values descending, and zero beyond rank(X) when r < n.
    Vector sigma = Vector::Zero(n);
    sigma.head(svd.singularValues().size()) = svd.singularValues();
    omega_squared = sigma.reverse().cwiseAbs2();
    Y = svd.matrixV().rowwise().reverse();
    // omega carries an absolute error ~ n eps omega_max: below that it is zero.
    const double level = 4.0 * static_cast<double>(n + 4) * kEpsilon * sigma(0);
    zero_level = level * level;
  } else {
    Matrix reduced = symmetric_part(stiffness);
    cholesky.matrixL().solveInPlace(reduced);              // L^-1 K
    cholesky.matrixL().solveInPlace(reduced.transpose());  // L^-1 K L^-T
    reduced = symmetric_part(reduced);
    const Eigen::SelfAdjointEigenSolver<Matrix> eigen(reduced);
    if (eigen.info() != Eigen::Success) {
      throw NumericalError(kFunction + ": the symmetric eigensolver of (K, M) did not converge");
    }
    omega_squared = eigen.eigenvalues();
    Y = eigen.eigenvectors();
    // The computed omega^2 carry an absolute error of a few n eps omega_max^2 (backward
    // stable eigensolver on ||L^-1 K L^-T||_2 = omega_max^2): below that they are zero.
    const double largest = omega_squared.cwiseAbs().maxCoeff();
    zero_level = 4.0 * static_cast<double>(n + 4) * kEpsilon * largest;
    require(omega_squared(0) >= -zero_level,
            kFunction + ": K is not positive semidefinite (eigenvalue " +
                to_text(omega_squared(0)) + " of (K, M), below the rounding level -" +
                to_text(zero_level) + ")");
  }
  ModalBasis basis;
  basis.frequencies.resize(n);
  basis.scale.resize(n);
  basis.modal_spring.resize(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const bool zero = omega_squared(i) <= zero_level;
    basis.frequencies(i) = zero ? 0.0 : std::sqrt(omega_squared(i));
    basis.scale(i) = zero ? 1.0 : basis.frequencies(i);
    basis.modal_spring(i) = basis.frequencies(i);
  }
  basis.shapes = cholesky.matrixU().solve(Y);  // Phi = L^-T Y
  basis.mass_shapes = symmetric_mass * basis.shapes;
  const Matrix gram = basis.shapes.transpose() * basis.mass_shapes;
  basis.orthonormality_defect = (gram - Matrix::Identity(n, n)).cwiseAbs().maxCoeff();
  return basis;
}

// Whether the symmetric modal matrix X is diagonal to `tolerance` relative to its largest
// entry.
bool is_diagonal(const Matrix& X, double tolerance) {
  const double bound = tolerance * X.cwiseAbs().maxCoeff();
  for (Eigen::Index j = 0; j < X.cols(); ++j)
    for (Eigen::Index i = 0; i < X.rows(); ++i)
      if (i != j && std::abs(X(i, j)) > bound) return false;
  return true;
}

// The problem in modal energy coordinates z = (Sigma eta, eta').
struct ModalProblem {
  Matrix displacement_weight;  // Q_z11 = Sigma^-1 Phi^T Q_q Phi Sigma^-1
  Matrix velocity_weight;      // Q_z22 = Phi^T Q_v Phi
  Matrix damping;              // D = Phi^T C Phi
  Matrix input;                // B_m = Phi^T L
  Matrix scaled_input;         // Bt = L_R^-1 B_m^T (R = L_R L_R^T)
  Matrix control_coupling;     // G_m = B_m R^-1 B_m^T = Bt^T Bt
  Eigen::LLT<Matrix> control_cholesky;
  bool decoupled = false;

  [[nodiscard]] Eigen::Index modes() const { return input.rows(); }
  [[nodiscard]] Matrix state_matrix(const ModalBasis& basis) const {
    const Eigen::Index n = modes();
    Matrix A = Matrix::Zero(2 * n, 2 * n);
    A.topRightCorner(n, n) = basis.scale.asDiagonal();
    A.bottomLeftCorner(n, n) = -Matrix(basis.modal_spring.asDiagonal());
    A.bottomRightCorner(n, n) = -damping;
    return A;
  }
  [[nodiscard]] Matrix input_matrix() const {
    const Eigen::Index n = modes();
    Matrix B = Matrix::Zero(2 * n, input.cols());
    B.bottomRows(n) = input;
    return B;
  }
  [[nodiscard]] Matrix state_weight() const {
    const Eigen::Index n = modes();
    Matrix Q = Matrix::Zero(2 * n, 2 * n);
    Q.topLeftCorner(n, n) = displacement_weight;
    Q.bottomRightCorner(n, n) = velocity_weight;
    return Q;
  }
};

// The solution in modal energy coordinates.
struct ModalSolution {
  Matrix P;     // P_z, 2n x 2n
  Matrix gain;  // F_z = R^-1 B_z^T P_z, m x 2n
};

// One mode's 2x2 ARE with A = [[0, s], [-a, -d]] (s = a = omega, or s = 1, a = 0 for a
// rigid-body mode), G = diag(0, g), Q = diag(q1, q2); P = [[p1, p2], [p2, p3]].
// Entry (1,1) is g p2^2 + 2 a p2 - q1 = 0, (2,2) is g p3^2 + 2 d p3 - (q2 + 2 s p2) = 0 and
// (1,2) is s p1 = a p3 + p2 (d + g p3). The stabilizing roots are taken in the form
// q / (b + sqrt(b^2 + g q)) of the quadratic's smaller root (Higham 2002, Sec. 1.8; the
// analytic module's modal_riccati_gains): with every input >= 0 nothing cancels, and the
// square roots are hypot(b, sqrt(g) sqrt(q)), which cannot overflow. The closed loop
// A - G P = [[0, s], [-c, -e]] with c = a + g p2 = hypot(a, sqrt(g q1)) and
// e = d + g p3 = hypot(d, sqrt(g (q2 + 2 s p2))) is stable iff c > 0 and e > 0.
struct ModeRiccati {
  double p1 = 0.0, p2 = 0.0, p3 = 0.0;
  double spring = 0.0;   // c
  double damping = 0.0;  // e
};

ModeRiccati solve_mode_riccati(Eigen::Index mode, double frequency, double s, double a, double d,
                               double g, double q1, double q2) {
  const double c = std::hypot(a, std::sqrt(g) * std::sqrt(q1));
  if (!(c > 0.0)) {
    throw NumericalError(kFunction + ": no stabilizing solution: mode " + std::to_string(mode + 1) +
                         " has zero frequency and no control or no displacement weight "
                         "(modal control weight " +
                         to_text(g) + ", displacement weight " + to_text(q1) + ")");
  }
  ModeRiccati mode_solution;
  mode_solution.p2 = q1 / (a + c);
  const double t = q2 + 2.0 * s * mode_solution.p2;
  const double e = std::hypot(d, std::sqrt(g) * std::sqrt(t));
  if (!(e > 0.0)) {
    throw NumericalError(kFunction + ": no stabilizing solution: mode " + std::to_string(mode + 1) +
                         " (omega = " + to_text(frequency) +
                         " rad/s) is undamped and not both controlled and weighted (modal "
                         "control weight " +
                         to_text(g) + ", state weights " + to_text(q1) + ", " + to_text(q2) + ")");
  }
  mode_solution.p3 = t / (d + e);
  mode_solution.p1 = (a * mode_solution.p3 + mode_solution.p2 * e) / s;
  mode_solution.spring = c;
  mode_solution.damping = e;
  return mode_solution;
}

// Roots of lambda^2 + e lambda + s c = 0 (e, s, c > 0): the larger-magnitude real root
// first, the other from the product s c (no cancellation); the discriminant as
// (e - 2 r)(e + 2 r), r = sqrt(s) sqrt(c) (no overflow).
std::pair<std::complex<double>, std::complex<double>> mode_poles(double e, double s, double c) {
  const double r = std::sqrt(s) * std::sqrt(c);
  const double discriminant = (e - 2.0 * r) * (e + 2.0 * r);
  if (discriminant >= 0.0) {
    const double large = -(e + std::sqrt(discriminant)) / 2.0;
    return {large, (r / large) * r};
  }
  const double imaginary = std::sqrt(-discriminant) / 2.0;
  return {{-e / 2.0, imaginary}, {-e / 2.0, -imaginary}};
}

// ||Omega^-1||_F for Omega(X) = Ac^T X + X Ac on symmetric X, Ac block diagonal with the 2x2
// blocks [[0, s_i], [-c_i, -e_i]] (in the pair coordinates of each mode): Omega splits into
// the operators on the 2x2 blocks X_ij, X_ij -> Ac_i^T X_ij + X_ij Ac_j (4 x 4; on symmetric
// X_ii 3 x 3 in the Frobenius-orthonormal basis E11, (E12 + E21)/sqrt 2, E22), and its inverse
// norm is the largest of their inverse norms (exact, O(n^2)).
double decoupled_lyapunov_inverse_norm(const Vector& s, const Vector& c, const Vector& e) {
  const Eigen::Index n = s.size();
  const auto block = [&](Eigen::Index i) {
    Eigen::Matrix2d B;
    B << 0.0, s(i), -c(i), -e(i);
    return B;
  };
  double largest = 0.0;
  for (Eigen::Index j = 0; j < n; ++j) {
    const Eigen::Matrix2d Aj = block(j);
    for (Eigen::Index i = 0; i < j; ++i) {
      const Eigen::Matrix2d Ai = block(i);
      // vec(Ai^T X + X Aj) = (I kron Ai^T + Aj^T kron I) vec(X)
      Eigen::Matrix4d kron = Eigen::Matrix4d::Zero();
      kron.block<2, 2>(0, 0) += Ai.transpose();
      kron.block<2, 2>(2, 2) += Ai.transpose();
      for (int p = 0; p < 2; ++p)
        for (int q = 0; q < 2; ++q) kron.block<2, 2>(2 * p, 2 * q).diagonal().array() += Aj(q, p);
      const Eigen::JacobiSVD<Eigen::Matrix4d> svd(kron);
      largest = std::max(largest, 1.0 / svd.singularValues()(3));
    }
    // Symmetric X = x1 E11 + x2 (E12 + E21)/sqrt2 + x3 E22; Aj^T X + X Aj in the same basis.
    Eigen::Matrix3d symmetric_operator;
    const double root2 = std::sqrt(2.0);
    for (int column = 0; column < 3; ++column) {
      Eigen::Matrix2d X = Eigen::Matrix2d::Zero();
      if (column == 0) X(0, 0) = 1.0;
      if (column == 1) X(0, 1) = X(1, 0) = 1.0 / root2;
      if (column == 2) X(1, 1) = 1.0;
      const Eigen::Matrix2d Y = Aj.transpose() * X + X * Aj;
      symmetric_operator.col(column) << Y(0, 0), root2 * Y(0, 1), Y(1, 1);
    }
    const Eigen::Vector3d singular_values =
        Eigen::JacobiSVD<Eigen::Matrix3d>(symmetric_operator).singularValues();
    largest = std::max(largest, 1.0 / singular_values.minCoeff());
  }
  return largest;
}

// The decoupled problem mode by mode: P_z, F_z, poles, and the diagnostics of the modal
// CARE (residual with the full modal matrices, condition, forward error) in O(n^2).
ModalSolution solve_decoupled(const ModalBasis& basis, const ModalProblem& problem,
                              CareResult& result) {
  const Eigen::Index n = problem.modes();
  Vector p1(n), p2(n), p3(n), spring(n), damping(n);
  result.closed_loop_poles.resize(2 * n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const ModeRiccati mode =
        solve_mode_riccati(i, basis.frequencies(i), basis.scale(i), basis.modal_spring(i),
                           problem.damping(i, i), problem.control_coupling(i, i),
                           problem.displacement_weight(i, i), problem.velocity_weight(i, i));
    p1(i) = mode.p1;
    p2(i) = mode.p2;
    p3(i) = mode.p3;
    spring(i) = mode.spring;
    damping(i) = mode.damping;
    const auto poles = mode_poles(mode.damping, basis.scale(i), mode.spring);
    result.closed_loop_poles(2 * i) = poles.first;
    result.closed_loop_poles(2 * i + 1) = poles.second;
  }
  ModalSolution solution;
  solution.P = Matrix::Zero(2 * n, 2 * n);
  solution.P.topLeftCorner(n, n).diagonal() = p1;
  solution.P.topRightCorner(n, n).diagonal() = p2;
  solution.P.bottomLeftCorner(n, n).diagonal() = p2;
  solution.P.bottomRightCorner(n, n).diagonal() = p3;
  // F_z = R^-1 B_m^T [diag(p2), diag(p3)] = L_R^-T Bt [diag(p2), diag(p3)].
  const Matrix control_input = problem.control_cholesky.matrixU().solve(problem.scaled_input);
  solution.gain.resize(control_input.rows(), 2 * n);
  solution.gain.leftCols(n) = control_input * p2.asDiagonal();
  solution.gain.rightCols(n) = control_input * p3.asDiagonal();

  // Modal residual with the full modal matrices (the couplings below the decoupling
  // tolerance included): for P = [[P1, P2], [P2, P3]] with diagonal blocks,
  // A_z^T P = [[-a P2, -a P3], [s P1 - D P2, s P2 - D P3]],
  // P G_z P = [[P2 G P2, P2 G P3], [P3 G P2, P3 G P3]].
  const Vector& s = basis.scale;
  const Vector& a = basis.modal_spring;
  Matrix AtP(2 * n, 2 * n);
  AtP.topLeftCorner(n, n) = Matrix((-a.cwiseProduct(p2)).asDiagonal());
  AtP.topRightCorner(n, n) = Matrix((-a.cwiseProduct(p3)).asDiagonal());
  AtP.bottomLeftCorner(n, n) = -problem.damping * p2.asDiagonal();
  AtP.bottomLeftCorner(n, n).diagonal() += s.cwiseProduct(p1);
  AtP.bottomRightCorner(n, n) = -problem.damping * p3.asDiagonal();
  AtP.bottomRightCorner(n, n).diagonal() += s.cwiseProduct(p2);
  Matrix PGP(2 * n, 2 * n);
  PGP.topLeftCorner(n, n) = p2.asDiagonal() * problem.control_coupling * p2.asDiagonal();
  PGP.topRightCorner(n, n) = p2.asDiagonal() * problem.control_coupling * p3.asDiagonal();
  PGP.bottomLeftCorner(n, n) = PGP.topRightCorner(n, n).transpose();
  PGP.bottomRightCorner(n, n) = p3.asDiagonal() * problem.control_coupling * p3.asDiagonal();
  // In the coordinates solve_care balances the modal problem to (the coupled path's), so
  // that both paths report the same quantities: z = D z~ turns every term T of the residual
  // into D T D, A into D^-1 A D and G into D^-1 G D^-1 (exact: powers of two).
  const Matrix A = problem.state_matrix(basis);
  const Matrix Q = problem.state_weight();
  Matrix Bt = Matrix::Zero(problem.scaled_input.rows(), 2 * n);
  Bt.rightCols(n) = problem.scaled_input;
  const Vector d = detail::balance_hamiltonian(A, Bt, Q);
  const Vector d_inverse = d.cwiseInverse();
  const auto congruence = [&d](const Matrix& T) {
    return (d.asDiagonal() * T * d.asDiagonal()).norm();
  };
  const Matrix residual = AtP + AtP.transpose() - PGP + Q;
  const double q_norm = congruence(Q);
  const double scale = q_norm + 2.0 * congruence(AtP) + congruence(PGP);
  const double p_norm = std::max(congruence(solution.P), std::numeric_limits<double>::min());
  const double a_norm = (d_inverse.asDiagonal() * A * d.asDiagonal()).norm();
  const double g_norm =
      (d_inverse.tail(n).asDiagonal() * problem.control_coupling * d_inverse.tail(n).asDiagonal())
          .norm();
  // The balanced closed loop's mode blocks [[0, s d_2 / d_1], [-c d_1 / d_2, -e]].
  const Vector ratio = d.tail(n).cwiseQuotient(d.head(n));
  const double sep_inverse =
      decoupled_lyapunov_inverse_norm(s.cwiseProduct(ratio), spring.cwiseQuotient(ratio), damping);
  result.condition_estimate =
      sep_inverse * (q_norm + 2.0 * a_norm * p_norm + g_norm * p_norm * p_norm) / p_norm;
  const double rounding = static_cast<double>(2 * n + 4) * kEpsilon * scale;
  result.forward_error_estimate = sep_inverse * (congruence(residual) + rounding) / p_norm;
  result.symmetry_defect = 0.0;
  result.estimate_status = std::isfinite(sep_inverse) ? CareEstimateStatus::Estimated
                                                      : CareEstimateStatus::SingularOperator;
  // Each mode block [[0, s], [-c, -e]] is stable iff e > 0 and s c > 0, and mode_poles'
  // formulas (no cancellation) give its poles to a few roundings, 4 eps |lambda|: the margin
  // proved is the least -Re(lambda) - 4 eps |lambda|.
  result.stability_margin = std::numeric_limits<double>::infinity();
  for (const std::complex<double>& pole : result.closed_loop_poles)
    result.stability_margin =
        std::min(result.stability_margin, -pole.real() - 4.0 * kEpsilon * std::abs(pole));
  // Success needs the margin; the closed form is exact to rounding mode by mode (nothing to
  // refine), and its residual is tested once formed (structural_lqr). The forward-error
  // estimate is reported but not a criterion here: it is normwise over all modes (the
  // slowest mode's sep against the fastest mode's rounding), 0.37 at condition 3e18 on a
  // decoupled problem whose residual is 1.8e-15 and whose modes are each solved to a few eps.
  result.info = ComputationInfo::Success;
  if (!(result.stability_margin > 0.0)) {
    result.info = ComputationInfo::NumericalIssue;
    result.info_detail = "the closed loop is not provably stable: a mode's pole has -Re = " +
                         to_text(-result.closed_loop_poles.real().maxCoeff()) +
                         ", not above its rounding";
  }
  return solution;
}

// Relative residual of the nodal CARE, the definition of CareResult::relative_residual for
// A_x = [[0, I], [-M^-1 K, -M^-1 C]], B_x = [0; M^-1 L], Q_x = blockdiag(Q_q, Q_v),
// P_x = S^T P_z S, evaluated without M^-1: with W = S A_x = [[0, Sigma Phi^T M],
// [-Phi^T K, -Phi^T C]] and Y = P_z S, A_x^T P_x = W^T Y, and S B_x = B_z gives
// P_x G_x P_x = Z^T Z with Z = L_R^-1 B_m^T Y_2 (Y_2 the lower block row of Y). Every term is
// formed from the caller's matrices, so the residual includes the eigenbasis' own errors.
double nodal_relative_residual(const StructuralSystem& system, const StructuralCost& cost,
                               const Matrix& nodal_damping, const ModalBasis& basis,
                               const ModalProblem& problem, const Matrix& modal_P) {
  const Eigen::Index n = problem.modes();
  const Matrix S1 = basis.scale.asDiagonal() * basis.mass_shapes.transpose();
  const Matrix& M_Phi = basis.mass_shapes;
  Matrix Y(2 * n, 2 * n);  // P_z S
  Y.leftCols(n).noalias() = modal_P.leftCols(n) * S1;
  Y.rightCols(n).noalias() = modal_P.rightCols(n) * M_Phi.transpose();
  const Matrix stiffness_rows = basis.shapes.transpose() * system.stiffness;  // Phi^T K
  Matrix AtP(2 * n, 2 * n);                                                   // W^T Y
  AtP.topRows(n).noalias() = -stiffness_rows.transpose() * Y.bottomRows(n);
  AtP.bottomRows(n).noalias() = S1.transpose() * Y.topRows(n);
  if (nodal_damping.size() > 0) {
    const Matrix damping_rows = basis.shapes.transpose() * nodal_damping;  // Phi^T C
    AtP.bottomRows(n).noalias() -= damping_rows.transpose() * Y.bottomRows(n);
  }
  const Matrix Z =
      problem.control_cholesky.matrixL().solve(problem.input.transpose() * Y.bottomRows(n));
  const Matrix PGP = Z.transpose() * Z;
  Matrix residual = AtP + AtP.transpose() - PGP;
  residual.topLeftCorner(n, n) += cost.displacement;
  residual.bottomRightCorner(n, n) += cost.velocity;
  const double q_norm = std::hypot(cost.displacement.norm(), cost.velocity.norm());
  const double scale = q_norm + 2.0 * AtP.norm() + PGP.norm();
  return scale > 0.0 ? residual.norm() / scale : residual.norm();
}

// An optional factor F of X = F^T F: n columns, finite, and F^T F = X to the rounding of the
// product, 4 (r + 4) eps max (|F|^T |F|).
void require_factor(const char* name, const char* of, const Matrix& F, const Matrix& X) {
  if (F.size() == 0) return;
  require(F.cols() == X.rows() && F.rows() > 0, kFunction + ": " + name + " must have " +
                                                    std::to_string(X.rows()) + " columns, got " +
                                                    size_text(F));
  require(F.allFinite(), kFunction + ": " + name + " has non-finite entries");
  const double bound = 4.0 * static_cast<double>(F.rows() + 4) * kEpsilon *
                       (F.cwiseAbs().transpose() * F.cwiseAbs()).maxCoeff();
  const double defect = (F.transpose() * F - X).cwiseAbs().maxCoeff();
  require(defect <= bound, kFunction + ": " + name + " does not factor " + of + ": max |F^T F - " +
                               of + "| = " + to_text(defect) + " above the rounding level " +
                               to_text(bound));
}

void validate_system(const StructuralSystem& system) {
  const Eigen::Index n = system.mass.rows();
  const Eigen::Index m = system.input.cols();
  require(n > 0 && system.mass.cols() == n,
          kFunction + ": M must be square and non-empty, got " + size_text(system.mass));
  require(system.input.rows() == n && m > 0, kFunction + ": L must have " + std::to_string(n) +
                                                 " rows and at least one column, got " +
                                                 size_text(system.input));
  require_size("M", system.mass, n, n);
  require_size("K", system.stiffness, n, n);
  if (system.damping.size() > 0) require_size("C", system.damping, n, n);
  require_size("L", system.input, n, m);
  require(std::isfinite(system.modal_damping_ratio) && system.modal_damping_ratio >= 0.0,
          kFunction + ": modal_damping_ratio must be finite and >= 0, got " +
              to_text(system.modal_damping_ratio));
  require(system.damping.size() == 0 || system.modal_damping_ratio == 0.0,
          kFunction + ": damping given both as C (" + size_text(system.damping) +
              ") and as modal_damping_ratio = " + to_text(system.modal_damping_ratio));
  detail::require_symmetric(kFunction, "M", system.mass);
  detail::require_symmetric(kFunction, "K", system.stiffness);
  if (system.damping.size() > 0) detail::require_symmetric(kFunction, "C", system.damping);
  require_factor("the stiffness factor B", "K", system.stiffness_factor, system.stiffness);
}

void validate_cost(const StructuralSystem& system, const StructuralCost& cost) {
  const Eigen::Index n = system.mass.rows();
  const Eigen::Index m = system.input.cols();
  require_size("Q_q", cost.displacement, n, n);
  require_size("Q_v", cost.velocity, n, n);
  require_size("R", cost.control, m, m);
  detail::require_symmetric(kFunction, "Q_q", cost.displacement);
  detail::require_symmetric(kFunction, "Q_v", cost.velocity);
  detail::require_symmetric(kFunction, "R", cost.control);
  require_factor("the displacement weight factor W", "Q_q", cost.displacement_factor,
                 cost.displacement);
}

}  // namespace

/// The system and its modal basis, shared by every solve (step 1 of structural_lqr).
struct StructuralLqrFactorization::Basis {
  StructuralSystem system;
  ModalBasis modes;
};

StructuralLqrFactorization::StructuralLqrFactorization(StructuralSystem system) {
  validate_system(system);
  ModalBasis modes = modal_basis(system.mass, system.stiffness, system.stiffness_factor);
  basis_ = std::make_shared<const Basis>(Basis{std::move(system), std::move(modes)});
}

const Eigen::VectorXd& StructuralLqrFactorization::frequencies() const noexcept {
  return basis_->modes.frequencies;
}

StructuralLqrResult structural_lqr(const StructuralSystem& system, const StructuralCost& cost,
                                   const StructuralLqrOptions& options) {
  validate_system(system);
  validate_cost(system, cost);  // before the eigenproblem: bad costs fail fast
  return StructuralLqrFactorization(system).solve(cost, options);
}

namespace {

// The exponent w (a multiple of kRiccatiScalingQuantum, so that the factor's 2^(w/2) is exact)
// of the common power of two that brings the weights' geometric mean sqrt(max|Q| max|R|) near
// 1: (Q_q, Q_v, R) 2^-w scale P by 2^-w and leave the gain, the poles and every relative
// diagnostic unchanged, exactly.
int weight_exponent(const StructuralCost& cost) {
  const double q = std::max(cost.displacement.cwiseAbs().maxCoeff(),
                            cost.velocity.size() > 0 ? cost.velocity.cwiseAbs().maxCoeff() : 0.0);
  const double r = cost.control.cwiseAbs().maxCoeff();
  if (!(q > 0.0) || !(r > 0.0)) return 0;
  const int mean = (std::ilogb(q) + std::ilogb(r)) / 2;
  const int quantum = kRiccatiScalingQuantum;
  return quantum * static_cast<int>(std::floor((mean + quantum / 2.0) / quantum));
}

}  // namespace

StructuralLqrResult StructuralLqrFactorization::solve(const StructuralCost& cost,
                                                      const StructuralLqrOptions& options) const {
  const StructuralSystem& system = basis_->system;
  validate_cost(system, cost);
  if (const int w = weight_exponent(cost); w != 0) {
    StructuralCost scaled = cost;
    scaled.displacement = scaled_by_power_of_two(cost.displacement, -w);
    scaled.velocity = scaled_by_power_of_two(cost.velocity, -w);
    scaled.control = scaled_by_power_of_two(cost.control, -w);
    if (cost.displacement_factor.size() > 0)
      scaled.displacement_factor = scaled_by_power_of_two(cost.displacement_factor, -w / 2);
    StructuralLqrResult result = solve(scaled, options);  // weight_exponent(scaled) == 0
    result.care.P = scaled_by_power_of_two(result.care.P, w);
    if (!result.care.P.allFinite())
      throw NumericalError(kFunction +
                           ": the solution overflows the double range in the caller's units "
                           "(rescale the weights)");
    return result;
  }
  const Eigen::Index n = system.mass.rows();
  ModalProblem problem;
  const Matrix R = symmetric_part(cost.control);
  problem.control_cholesky.compute(R);
  require(detail::positive_definite(problem.control_cholesky, R),
          kFunction + ": R is not positive definite (Cholesky factorization failed or a pivot " +
              "is below m eps max |R|)");

  const ModalBasis& basis = basis_->modes;
  const Matrix& Phi = basis.shapes;

  // C, and D = Phi^T C Phi: modal damping C = M Phi diag(2 zeta omega) Phi^T M has
  // D = diag(2 zeta omega) by construction.
  Matrix nodal_damping = symmetric_part(system.damping);
  const bool modal_damping = system.damping.size() == 0;
  if (modal_damping) {
    const Vector modal = 2.0 * system.modal_damping_ratio * basis.frequencies;
    problem.damping = modal.asDiagonal();
    if (system.modal_damping_ratio > 0.0) {
      nodal_damping = basis.mass_shapes * modal.asDiagonal() * basis.mass_shapes.transpose();
    }
  } else {
    problem.damping = symmetric_part(Phi.transpose() * nodal_damping * Phi);
  }
  const Vector sigma_inverse = basis.scale.cwiseInverse();
  Matrix modal_displacement;
  if (cost.displacement_factor.size() > 0) {
    const Matrix weighted_shapes = cost.displacement_factor * Phi;  // W Phi
    modal_displacement = weighted_shapes.transpose() * weighted_shapes;
  } else {
    modal_displacement = symmetric_part(Phi.transpose() * cost.displacement * Phi);
  }
  problem.displacement_weight =
      sigma_inverse.asDiagonal() * modal_displacement * sigma_inverse.asDiagonal();
  problem.velocity_weight = symmetric_part(Phi.transpose() * cost.velocity * Phi);
  problem.input = Phi.transpose() * system.input;
  problem.scaled_input = problem.control_cholesky.matrixL().solve(problem.input.transpose());
  problem.control_coupling = problem.scaled_input.transpose() * problem.scaled_input;

  // Diagonal to round-off: off-diagonal entries no larger, relative to the matrix's largest,
  // than the eigenbasis' own defect max |Phi^T M Phi - I| plus the rounding of forming a
  // congruence of order n, 4 (n + 4) eps.
  const double tolerance =
      basis.orthonormality_defect + 4.0 * static_cast<double>(n + 4) * kEpsilon;
  const bool displacement_diagonal = is_diagonal(modal_displacement, tolerance);
  const bool velocity_diagonal = is_diagonal(problem.velocity_weight, tolerance);
  const bool damping_diagonal = modal_damping || is_diagonal(problem.damping, tolerance);
  require_semidefinite("Q_q", modal_displacement, displacement_diagonal);
  require_semidefinite("Q_v", problem.velocity_weight, velocity_diagonal);
  if (!modal_damping) require_semidefinite("C", problem.damping, damping_diagonal);
  problem.decoupled = displacement_diagonal && velocity_diagonal && damping_diagonal &&
                      is_diagonal(problem.control_coupling, tolerance);

  StructuralLqrResult result;
  result.frequencies = basis.frequencies;
  ModalSolution modal;
  if (problem.decoupled && options.use_closed_form) {
    modal = solve_decoupled(basis, problem, result.care);
    result.closed_form = true;
  } else {
    result.care = solve_care(problem.state_matrix(basis), problem.input_matrix(),
                             problem.state_weight(), R, options.care);
    modal.P = std::move(result.care.P);
    modal.gain = std::move(result.care.gain);
  }

  // Back to x = (q, q'): z = S x, S = blockdiag(Sigma Phi^T M, Phi^T M).
  const Matrix& M_Phi = basis.mass_shapes;
  const Matrix S1 = basis.scale.asDiagonal() * M_Phi.transpose();
  Matrix& P = result.care.P;
  P.resize(2 * n, 2 * n);
  P.topLeftCorner(n, n).noalias() = S1.transpose() * (modal.P.topLeftCorner(n, n) * S1);
  P.topRightCorner(n, n).noalias() =
      S1.transpose() * (modal.P.topRightCorner(n, n) * M_Phi.transpose());
  P.bottomLeftCorner(n, n) = P.topRightCorner(n, n).transpose();
  P.bottomRightCorner(n, n).noalias() =
      M_Phi * (modal.P.bottomRightCorner(n, n) * M_Phi.transpose());
  P.topLeftCorner(n, n) = symmetric_part(P.topLeftCorner(n, n));
  P.bottomRightCorner(n, n) = symmetric_part(P.bottomRightCorner(n, n));
  result.displacement_gain.noalias() = modal.gain.leftCols(n) * S1;
  result.velocity_gain.noalias() = modal.gain.rightCols(n) * M_Phi.transpose();
  result.care.gain.resize(system.input.cols(), 2 * n);
  result.care.gain << result.displacement_gain, result.velocity_gain;
  result.care.relative_residual =
      nodal_relative_residual(system, cost, nodal_damping, basis, problem, modal.P);
  // A residual above sqrt(eps) is no rounding of a closed form (solve_care's stall rule).
  if (result.closed_form && result.care.info == ComputationInfo::Success &&
      !(result.care.relative_residual <= std::sqrt(kEpsilon))) {
    result.care.info = ComputationInfo::NumericalIssue;
    result.care.info_detail = "the nodal relative residual " +
                              to_text(result.care.relative_residual) +
                              " of the closed form is not at round-off";
  }
  return result;
}

}  // namespace beamlqr::control
