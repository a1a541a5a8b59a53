#include "beamlqr/fem/beam_model.hpp"

#include <string>

#include "beamlqr/core/error.hpp"
#include "beamlqr/fem/assembly.hpp"

namespace beamlqr::fem {

ByteCount beam_model_bytes(int elements) {
  const std::int64_t n = elements;
  const std::int64_t dofs = 2 * (n + 1);
  const std::int64_t entries = 12 * n + 4;  // of the assembled M or K (assembly.cpp)
  const ByteCount matrix = ByteCount::sparse_matrix(entries, dofs);
  constexpr std::uint64_t kProductTemporaries = 5;
  // removed (bits), free_index_of_global_, free_dof_indices_ at up to twice its size.
  const ByteCount indices =
      ByteCount(static_cast<std::uint64_t>(dofs) / 8 + 1) + ByteCount::array(3 * dofs, sizeof(int));
  const ByteCount restriction =
      2 * matrix + indices + ByteCount::array(dofs, sizeof(Eigen::Triplet<double>)) +
      ByteCount::sparse_matrix(dofs, dofs) + matrix +
      kProductTemporaries * ByteCount::sparse_matrix(entries + dofs, dofs);
  return larger(global_matrices_bytes(elements), restriction);
}

BeamModel::BeamModel(const BeamParameters& parameters, BoundaryCondition boundary_condition)
    : parameters_(parameters), boundary_condition_(boundary_condition) {
  parameters_.validate();
  require_allocation("BeamModel: " + std::to_string(parameters_.elements) +
                         " elements (sparse M and K of " +
                         std::to_string(2 * (parameters_.elements + 1)) +
                         " DOFs, assembled and restricted to the free DOFs)",
                     beam_model_bytes(parameters_.elements));
  const GlobalMatrices global = assemble_global_matrices(parameters_);
  const int global_dofs = static_cast<int>(global.mass.rows());
  const int last_node = parameters_.elements;

  // The supports remove DOFs at node 0 and node N_e; every other DOF stays.
  std::vector<bool> removed(static_cast<std::size_t>(global_dofs), false);
  const EndSupports supports = end_supports(boundary_condition_);
  const EndConstraints left = end_constraints(supports.left);
  const EndConstraints right = end_constraints(supports.right);
  removed[0] = left.deflection;
  removed[1] = left.slope;
  removed[static_cast<std::size_t>(2 * last_node)] = right.deflection;
  removed[static_cast<std::size_t>(2 * last_node + 1)] = right.slope;

  free_index_of_global_.assign(static_cast<std::size_t>(global_dofs), -1);
  for (int dof = 0; dof < global_dofs; ++dof) {
    if (removed[static_cast<std::size_t>(dof)]) continue;
    free_index_of_global_[static_cast<std::size_t>(dof)] =
        static_cast<int>(free_dof_indices_.size());
    free_dof_indices_.push_back(dof);
  }

  require(!free_dof_indices_.empty(), std::string("BeamModel: ") + to_string(boundary_condition_) +
                                          " with " + std::to_string(last_node) +
                                          " element(s) leaves no free DOF");

  // S selects the free DOFs: M_free = S M S^T, K_free = S K S^T (sparse products).
  std::vector<Eigen::Triplet<double>> selection_entries;
  for (std::size_t i = 0; i < free_dof_indices_.size(); ++i)
    selection_entries.emplace_back(static_cast<int>(i), free_dof_indices_[i], 1.0);
  Eigen::SparseMatrix<double> selection(free_dofs(), global_dofs);
  selection.setFromTriplets(selection_entries.begin(), selection_entries.end());
  mass_ = selection * global.mass * selection.transpose();
  stiffness_ = selection * global.stiffness * selection.transpose();
}

int BeamModel::free_index(int global_dof) const {
  const int global_dofs = static_cast<int>(free_index_of_global_.size());
  require(global_dof >= 0 && global_dof < global_dofs,
          "BeamModel::free_index: global DOF must be in [0, " + std::to_string(global_dofs) +
              "), got " + std::to_string(global_dof));
  return free_index_of_global_[static_cast<std::size_t>(global_dof)];
}

double BeamModel::node_position(int node) const {
  require(node >= 0 && node <= parameters_.elements,
          "BeamModel::node_position: node must be in [0, " + std::to_string(parameters_.elements) +
              "], got " + std::to_string(node));
  if (node == parameters_.elements) return parameters_.length;
  return parameters_.length * node / parameters_.elements;
}

}  // namespace beamlqr::fem
