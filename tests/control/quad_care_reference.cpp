#include "quad_care_reference.hpp"

#include <boost/multiprecision/eigen.hpp>
#include <boost/multiprecision/float128.hpp>

#include "beamlqr/control/care_residual.hpp"
#include "beamlqr/control/care_sign_function.hpp"
#include "beamlqr/control/lyapunov.hpp"
#include "beamlqr/core/error.hpp"

namespace beamlqr::testing {

std::optional<QuadCareReference> quad_care_reference(const Eigen::MatrixXd& A,
                                                     const Eigen::MatrixXd& B,
                                                     const Eigen::MatrixXd& Q,
                                                     const Eigen::MatrixXd& R,
                                                     double residual_target, int max_newton_steps) {
  using Quad = boost::multiprecision::float128;
  using QuadMatrix = Eigen::Matrix<Quad, Eigen::Dynamic, Eigen::Dynamic>;
  const QuadMatrix Aq = A.cast<Quad>();
  const QuadMatrix Bq = B.cast<Quad>();
  const QuadMatrix Qq = Q.cast<Quad>();
  const QuadMatrix Gq = Bq * R.cast<Quad>().inverse() * Bq.transpose();
  try {
    auto solution = control::care_sign_function<Quad>(Aq, Gq, Qq, 200);
    if (solution.info != ComputationInfo::Success) return std::nullopt;
    QuadMatrix P = (solution.P + solution.P.transpose()) / Quad(2);
    Quad residual = control::care_relative_residual_generic<Quad>(Aq, Gq, Qq, P);
    // Newton-Kleinman (Kleinman 1968): (A - G P)^T X + X (A - G P) = -Res(P), P <- P + X.
    for (int step = 0; step < max_newton_steps && residual > Quad(residual_target); ++step) {
      const QuadMatrix closed_loop = Aq - Gq * P;
      const QuadMatrix residual_matrix = Aq.transpose() * P + P * Aq - P * Gq * P + Qq;
      const auto solver = control::LyapunovSolverT<Quad>::from_matrix(closed_loop);
      P += solver.solve(residual_matrix);
      P = (P + P.transpose()) / Quad(2);
      residual = control::care_relative_residual_generic<Quad>(Aq, Gq, Qq, P);
    }
    if (!(residual <= Quad(residual_target))) return std::nullopt;
    return QuadCareReference{P.cast<double>(), static_cast<double>(residual)};
  } catch (const NumericalError&) {
    return std::nullopt;
  }
}

}  // namespace beamlqr::testing
