#include "beamlqr/control/detail/initial_solution.hpp"

#include "initial_solution_strategies.hpp"

namespace beamlqr::control::detail {

double symmetry_defect(const Eigen::MatrixXd& P) {
  const double norm = P.blueNorm();
  return (P - P.transpose()).blueNorm() / (norm > 0.0 ? norm : 1.0);
}

InitialSolution initial_solution(CareMethod method, const BalancedEquation& eq,
                                 int max_iterations) {
  // The one place that maps a method to its strategy: -Wswitch names a CareMethod without one.
  switch (method) {
    case CareMethod::Schur:
      return schur_strategy(eq);
    case CareMethod::SignFunction:
      return sign_function_strategy(eq, max_iterations);
    case CareMethod::Doubling:
      return doubling_strategy(eq, max_iterations);
  }
  throw std::invalid_argument("initial_solution: method = " +
                              std::to_string(static_cast<int>(method)) + " is not a CareMethod");
}

}  // namespace beamlqr::control::detail
