#include "beamlqr/fem/assembly.hpp"

#include <string>
#include <vector>

#include "beamlqr/fem/hermite_element.hpp"

namespace beamlqr::fem {

ByteCount global_matrices_bytes(int elements) {
  const std::int64_t n = elements;
  const std::int64_t dofs = 2 * (n + 1);
  const std::int64_t triplets = 16 * n;  // a 4 x 4 element matrix per element
  // Distinct entries: 16 per element, less the 2 x 2 block each interior node shares.
  const ByteCount assembled = ByteCount::sparse_matrix(12 * n + 4, dofs);
  return ByteCount::array(2 * triplets, sizeof(Eigen::Triplet<double>)) + assembled +
         ByteCount::sparse_matrix(triplets, dofs) + ByteCount::array(dofs, sizeof(int)) + assembled;
}

GlobalMatrices assemble_global_matrices(const BeamParameters& parameters) {
  parameters.validate();
  const int elements = parameters.elements;
  require_allocation("assemble_global_matrices: " + std::to_string(elements) +
                         " elements (sparse M and K of " + std::to_string(2 * (elements + 1)) +
                         " DOFs, from their element triplets)",
                     global_matrices_bytes(elements));
  const int dofs = 2 * (elements + 1);
  const Eigen::Matrix4d element_m =
      element_mass(parameters.mass_per_length(), parameters.element_length());
  const Eigen::Matrix4d element_k =
      element_stiffness(parameters.bending_stiffness(), parameters.element_length());

  std::vector<Eigen::Triplet<double>> mass_entries;
  std::vector<Eigen::Triplet<double>> stiffness_entries;
  mass_entries.reserve(16 * static_cast<std::size_t>(elements));
  stiffness_entries.reserve(16 * static_cast<std::size_t>(elements));
  for (int e = 0; e < elements; ++e) {
    const int first = 2 * e;  // element DOFs (w_e, theta_e, w_{e+1}, theta_{e+1})
    for (int i = 0; i < 4; ++i) {
      for (int j = 0; j < 4; ++j) {
        mass_entries.emplace_back(first + i, first + j, element_m(i, j));
        stiffness_entries.emplace_back(first + i, first + j, element_k(i, j));
      }
    }
  }
  GlobalMatrices global;
  global.mass.resize(dofs, dofs);
  global.stiffness.resize(dofs, dofs);
  global.mass.setFromTriplets(mass_entries.begin(), mass_entries.end());  // sums duplicates
  global.stiffness.setFromTriplets(stiffness_entries.begin(), stiffness_entries.end());
  return global;
}

}  // namespace beamlqr::fem
