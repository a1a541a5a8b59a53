#include <string>

#include "beamlqr/control/care_sign_function.hpp"
#include "initial_solution_strategies.hpp"
#include "lapack_inverse.hpp"

namespace beamlqr::control::detail {

InitialSolution sign_function_strategy(const BalancedEquation& eq, int max_iterations) {
  const SignFunctionCareSolution<double> sign =
      care_sign_function<double>(eq.A, eq.G, eq.Q, max_iterations, LapackInverse{});
  if (sign.info == ComputationInfo::NumericalIssue) {
    throw_no_stabilizing_solution("solve_care", "the sign-function iterate became singular after " +
                                                    std::to_string(sign.iterations) + " steps");
  }
  InitialSolution solution;
  solution.P = sign.P;
  solution.iterations = sign.iterations;
  solution.info = sign.info;
  solution.symmetry_defect = symmetry_defect(solution.P);
  return solution;
}

}  // namespace beamlqr::control::detail
