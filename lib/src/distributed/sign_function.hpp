#pragma once
/// @file
/// Private: the scaled Newton iterations for the matrix sign function on distributed
/// matrices, for the Riccati equation (Byers 1987) and the Lyapunov equation (Roberts 1971).

#include "beamlqr/core/error.hpp"
#include "beamlqr/distributed/distributed_matrix.hpp"

namespace beamlqr::distributed::detail {

/// Steps taken and outcome: Success, NoConvergence (max_iterations reached) or
/// NumericalIssue (a singular iterate: eigenvalues on or near the imaginary axis).
struct SignIteration {
  int iterations = 0;
  ComputationInfo info = ComputationInfo::NumericalIssue;
};

/// Overwrites the symmetric W = J H (order 2n, H the Hamiltonian, J = [0, I; -I, 0]) by
/// J sign(H): W <- (W / g + g J W^-1 J) / 2 keeps W symmetric (Byers 1987). Determinantal
/// scaling g = |det W|^(1/2n) until the relative step ||W_{k+1} - W_k||_1 / ||W_{k+1}||_1
/// falls below 1e-2, then g = 1; stops once step^2 <= 2n eps (the error of the next
/// iterate, the rule of care_sign_function.hpp). Three copies of W in memory.
[[nodiscard]] SignIteration riccati_sign_function(DistributedMatrix& W, int max_iterations);

/// Solves F^T X + X F = C for a stable F (n x n) by the sign function of
/// [F, 0; C, -F^T] (Roberts 1971): F <- (F / c + c F^-1) / 2 and
/// C <- (C / c + c F^-T C F^-1) / 2 with determinantal scaling c = |det F|^(1/n) as above;
/// F tends to sign(F) (-I when F is stable) and C to -2 X. On return F holds the computed
/// sign(F) and C holds X. Stops once the larger of the relative steps of F and C satisfies
/// the rule above with n in place of 2n. Five n x n matrices in memory.
[[nodiscard]] SignIteration lyapunov_sign_function(DistributedMatrix& F, DistributedMatrix& C,
                                                   int max_iterations);

}  // namespace beamlqr::distributed::detail
