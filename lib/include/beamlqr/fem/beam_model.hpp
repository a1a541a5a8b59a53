#pragma once
/// @file
/// The finite element beam: assembled matrices with the boundary conditions applied.

#include <Eigen/SparseCore>
#include <vector>

#include "beamlqr/core/allocation_budget.hpp"
#include "beamlqr/fem/beam_parameters.hpp"
#include "beamlqr/fem/boundary_condition.hpp"

namespace beamlqr::fem {

/// Mass M and stiffness K of the beam on its free DOFs (paper eq. 33 before the modal
/// transformation). Global DOF 2i is the deflection w at node i, 2i+1 the slope dw/dx at
/// node i (nodes 0..N_e at x_i = i L / N_e); the DOFs the end supports hold at zero are
/// removed, the rest keep their global order.
/// @code
///   const BeamModel beam;                                 // paper Table 1, clamped-clamped
///   const Eigen::SparseMatrix<double>& M = beam.mass();   // 98 x 98 for 50 elements
/// @endcode
class BeamModel {
 public:
  /// @throws std::invalid_argument if `parameters` fail validate().
  /// @throws beamlqr::AllocationError, before anything is allocated, if
  ///         beam_model_bytes(parameters.elements) exceeds beamlqr::allocation_limit().
  explicit BeamModel(const BeamParameters& parameters = {},
                     BoundaryCondition boundary_condition = BoundaryCondition::ClampedClamped);

  /// M on the free DOFs (units as GlobalMatrices); symmetric positive definite.
  [[nodiscard]] const Eigen::SparseMatrix<double>& mass() const noexcept { return mass_; }
  /// K on the free DOFs; symmetric positive definite for every supported boundary condition.
  [[nodiscard]] const Eigen::SparseMatrix<double>& stiffness() const noexcept { return stiffness_; }
  [[nodiscard]] Eigen::Index free_dofs() const noexcept {
    return static_cast<Eigen::Index>(free_dof_indices_.size());
  }
  /// Global index of each free DOF, ascending.
  [[nodiscard]] const std::vector<int>& free_dof_indices() const noexcept {
    return free_dof_indices_;
  }
  /// Position in the free DOFs of global DOF `global_dof`, or -1 if a support removed it.
  /// @throws std::invalid_argument unless 0 <= global_dof < 2 (N_e + 1).
  [[nodiscard]] int free_index(int global_dof) const;
  /// x_i = i L / N_e, m (node N_e is exactly L).
  /// @throws std::invalid_argument unless 0 <= node <= N_e.
  [[nodiscard]] double node_position(int node) const;

  [[nodiscard]] const BeamParameters& parameters() const noexcept { return parameters_; }
  [[nodiscard]] BoundaryCondition boundary_condition() const noexcept {
    return boundary_condition_;
  }

 private:
  BeamParameters parameters_;
  BoundaryCondition boundary_condition_;
  std::vector<int> free_dof_indices_;
  std::vector<int> free_index_of_global_;  // -1 for removed DOFs
  Eigen::SparseMatrix<double> mass_;
  Eigen::SparseMatrix<double> stiffness_;
};

/// Peak memory of the BeamModel constructor for `elements` >= 1 elements: the larger of the
/// assembly (global_matrices_bytes, assembly.hpp) and the restriction to the free DOFs, during
/// which the global M and K, the DOF index arrays, the selection S (an entry per free DOF) and
/// its triplets, the free M and, while S K S^T is formed, five sparse temporaries of
/// nnz(S) + nnz(K) entries are alive: Eigen's conservative sparse product reserves
/// nnz(lhs) + nnz(rhs) entries for its result and sorts it by a transposed copy, for S K and
/// for (S K) S^T, whose S^T it evaluates as well. The free DOFs are counted as all 2 (N_e + 1)
/// (a support removes at most 2 per end): an upper estimate.
[[nodiscard]] ByteCount beam_model_bytes(int elements);

}  // namespace beamlqr::fem
