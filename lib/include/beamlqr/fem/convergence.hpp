#pragma once
/// @file
/// Observed order of convergence of a discretisation error.

#include <vector>

namespace beamlqr::fem {

/// Least-squares slope p of log(error) against log(element length), error ~ C h^p: the
/// observed order of convergence (Roache 1998, ch. 5). Hermite beam elements give p = 4 for
/// the frequencies (Strang & Fix 1973, ch. 6).
/// @throws std::invalid_argument on fewer than two points, sizes that differ, a
///         non-positive or non-finite value, or all element lengths equal.
[[nodiscard]] double fitted_convergence_order(const std::vector<double>& element_lengths,
                                              const std::vector<double>& errors);

}  // namespace beamlqr::fem
