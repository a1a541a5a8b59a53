#pragma once
/// @file
/// Detail interface of the control module (not a stable API; shared with the distributed
/// module): the initial P of the balanced CARE from a method, one strategy per CareMethod
/// (lib/src/control/*_strategy.cpp), chosen in one place (initial_solution).

#include <Eigen/Dense>
#include <limits>
#include <memory>

#include "beamlqr/control/care.hpp"
#include "beamlqr/control/detail/care_equation.hpp"
#include "beamlqr/core/error.hpp"

namespace beamlqr::control::detail {

class ClosedLoopLyapunov;

/// A method's P0 of the balanced equation, before symmetrization and refinement.
struct InitialSolution {
  Eigen::MatrixXd P;
  int iterations = 0;  ///< sign-function or doubling steps (0 for Schur)
  /// Success, or NoConvergence at the iteration limit (P is the last iterate).
  ComputationInfo info = ComputationInfo::Success;
  bool reordered_schur_form = false;  ///< Schur: the reordered form gave the basis
  /// ||P0 - P0^T||_F / ||P0||_F of the method's own P0 (CareResult::symmetry_defect).
  double symmetry_defect = std::numeric_limits<double>::quiet_NaN();
  /// The Schur method's closed-loop Lyapunov operator at P0, which the dense refinement and
  /// stability proof reuse; null for the other methods.
  std::shared_ptr<const ClosedLoopLyapunov> closed_loop;
};

/// P0 by `method` on the balanced equation: Laub's Schur method (about 25 (2n)^3 flops for the
/// Hamiltonian's real Schur form), the sign function (about 2 (2n)^3 flops per step) or doubling
/// (about 20 n^3 flops per step), iterations at most max_iterations.
/// @throws beamlqr::NumericalError naming the test when the method finds no stabilizing
///         solution (a wrong stable eigenvalue count, a stable subspace that is not a graph, a
///         singular iterate).
[[nodiscard]] InitialSolution initial_solution(CareMethod method, const BalancedEquation& eq,
                                               int max_iterations);

}  // namespace beamlqr::control::detail
