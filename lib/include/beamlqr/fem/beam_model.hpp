#pragma once
/// @file
/// The finite element beam: assembled matrices with the boundary conditions applied.

#include <Eigen/SparseCore>
#include <vector>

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

}  // namespace beamlqr::fem
