#include "beamlqr/fem/stiffness_factor.hpp"

#include <cmath>
#include <vector>

namespace beamlqr::fem {

Eigen::SparseMatrix<double> stiffness_factor(const BeamModel& model) {
  const BeamParameters& p = model.parameters();
  const double h = p.element_length();
  const double weight = std::sqrt(p.bending_stiffness() * h / 2.0);
  const double offset = 1.0 / (2.0 * std::sqrt(3.0));
  std::vector<Eigen::Triplet<double>> entries;
  for (int e = 0; e < p.elements; ++e) {
    for (int g = 0; g < 2; ++g) {
      const double xi = g == 0 ? 0.5 - offset : 0.5 + offset;
      const double curvature[4] = {(-6.0 + 12.0 * xi) / (h * h), (6.0 * xi - 4.0) / h,
                                   (6.0 - 12.0 * xi) / (h * h), (6.0 * xi - 2.0) / h};
      for (int local = 0; local < 4; ++local) {
        const int free = model.free_index(2 * e + local);
        if (free >= 0) entries.emplace_back(2 * e + g, free, weight * curvature[local]);
      }
    }
  }
  Eigen::SparseMatrix<double> factor(2 * p.elements, model.free_dofs());
  factor.setFromTriplets(entries.begin(), entries.end());
  return factor;
}

}  // namespace beamlqr::fem
