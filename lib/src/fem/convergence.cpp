#include "beamlqr/fem/convergence.hpp"

#include <cmath>
#include <string>

#include "beamlqr/core/error.hpp"

namespace beamlqr::fem {

double fitted_convergence_order(const std::vector<double>& element_lengths,
                                const std::vector<double>& errors) {
  const std::size_t n = element_lengths.size();
  require(n >= 2 && errors.size() == n,
          "fitted_convergence_order: need >= 2 (length, error) pairs of one size, got " +
              std::to_string(n) + " lengths and " + std::to_string(errors.size()) + " errors");
  const double count = static_cast<double>(n);
  double mean_x = 0.0;
  double mean_y = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    require(std::isfinite(element_lengths[i]) && element_lengths[i] > 0.0 &&
                std::isfinite(errors[i]) && errors[i] > 0.0,
            "fitted_convergence_order: lengths and errors must be finite and > 0 (pair " +
                std::to_string(i) + ")");
    mean_x += std::log(element_lengths[i]) / count;
    mean_y += std::log(errors[i]) / count;
  }
  double sxx = 0.0;
  double sxy = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double dx = std::log(element_lengths[i]) - mean_x;
    sxx += dx * dx;
    sxy += dx * (std::log(errors[i]) - mean_y);
  }
  require(sxx > 0.0, "fitted_convergence_order: all element lengths are equal");
  return sxy / sxx;
}

}  // namespace beamlqr::fem
