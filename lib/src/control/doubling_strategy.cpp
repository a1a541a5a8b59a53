#include <string>

#include "beamlqr/control/care_doubling.hpp"
#include "beamlqr/control/detail/text.hpp"
#include "initial_solution_strategies.hpp"
#include "lapack_inverse.hpp"

namespace beamlqr::control::detail {

InitialSolution doubling_strategy(const BalancedEquation& eq, int max_iterations) {
  const DoublingCareSolution<double> doubling =
      care_doubling<double>(eq.A, eq.G, eq.Q, 0.0, max_iterations, LapackDoublingKernels{});
  if (doubling.info == ComputationInfo::NumericalIssue) {
    // A breakdown of the iteration is no verdict on the equation: a Hamiltonian eigenvalue at
    // or near the imaginary axis, or the method's own (the Cayley transform's) failure.
    throw NumericalError(
        "solve_care: the doubling iteration broke down: a singular or "
        "non-finite iterate after " +
        std::to_string(doubling.iterations) + " steps (Cayley parameter " +
        to_text(doubling.gamma) +
        "); it cannot tell whether a stabilizing solution exists: the "
        "balanced Schur method (the default, or options.fallback_to_schur) can");
  }
  InitialSolution solution;
  solution.P = doubling.P;
  solution.iterations = doubling.iterations;
  solution.info = doubling.info;
  // The last iterate's defect before the iteration symmetrized it.
  solution.symmetry_defect = doubling.symmetry_defect;
  return solution;
}

}  // namespace beamlqr::control::detail
