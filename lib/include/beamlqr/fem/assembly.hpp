#pragma once
/// @file
/// Assembly of the element matrices into the global (unconstrained) beam matrices.

#include <Eigen/SparseCore>

#include "beamlqr/core/allocation_budget.hpp"
#include "beamlqr/fem/beam_parameters.hpp"

namespace beamlqr::fem {

/// Global mass and stiffness of the free-free beam, 2 (N_e + 1) DOFs: DOF 2i is the
/// deflection w at node i, DOF 2i+1 the slope dw/dx there, nodes at x_i = i L / N_e.
/// Both are symmetric with bandwidth 3 and stored sparse (O(N_e) memory and time).
struct GlobalMatrices {
  Eigen::SparseMatrix<double> mass;       ///< SI: kg, kg m, kg m^2 (w-w, w-slope, slope-slope)
  Eigen::SparseMatrix<double> stiffness;  ///< SI: N/m, N, N m (w-w, w-slope, slope-slope)
};

/// Sums the consistent element matrices of hermite_element.hpp over the N_e equal elements
/// (the standard direct stiffness assembly, paper Section 3.1).
/// @throws std::invalid_argument if `parameters` fail validate().
/// @throws beamlqr::AllocationError if global_matrices_bytes(parameters.elements) exceeds
///         beamlqr::allocation_limit().
[[nodiscard]] GlobalMatrices assemble_global_matrices(const BeamParameters& parameters);

/// Peak memory of assemble_global_matrices for `elements` >= 1 elements: the 16 N_e element
/// entries of M and of K as triplets, the assembled M (12 N_e + 4 entries), and while K is
/// assembled Eigen's setFromTriplets temporary of all 16 N_e entries with its per-column
/// counts and the transposed copy it assigns from.
[[nodiscard]] ByteCount global_matrices_bytes(int elements);

}  // namespace beamlqr::fem
