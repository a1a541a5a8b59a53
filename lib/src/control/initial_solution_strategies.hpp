#pragma once
/// @file
/// Private: the initial-P strategies of initial_solution, one file each.

#include "beamlqr/control/detail/initial_solution.hpp"

namespace beamlqr::control::detail {

/// Laub (1979): the stable invariant subspace of the Hamiltonian from its real Schur form.
[[nodiscard]] InitialSolution schur_strategy(const BalancedEquation& eq);
/// Byers (1987): the scaled matrix sign function of the Hamiltonian.
[[nodiscard]] InitialSolution sign_function_strategy(const BalancedEquation& eq,
                                                     int max_iterations);
/// Chu, Fan & Lin (2005): the structure-preserving doubling algorithm.
[[nodiscard]] InitialSolution doubling_strategy(const BalancedEquation& eq, int max_iterations);

/// ||P - P^T||_F / ||P||_F (0 for P = 0).
[[nodiscard]] double symmetry_defect(const Eigen::MatrixXd& P);

}  // namespace beamlqr::control::detail
