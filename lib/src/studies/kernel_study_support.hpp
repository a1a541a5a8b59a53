#pragma once
// What the kernel convergence and width studies share: grids, timing, and the FEM LQR of a
// control field with a consistent cost.

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "beamlqr/control/structural_lqr.hpp"
#include "beamlqr/fem/beam_model.hpp"
#include "beamlqr/fem/consistent_cost.hpp"

namespace beamlqr::studies::detail {

/// Dense n x n matrices alive at the structural LQR's peak (M, K, B, costs, Phi, P, gains, the
/// kernels and their temporaries), for the memory estimates.
inline constexpr std::uint64_t kDenseMatricesAtPeak = 40;

/// Process CPU time, seconds.
double cpu_seconds();

/// `value` with 17 significant digits, for messages.
std::string exact_text(double value);

/// i / (count - 1), i = 0..count-1, with x0 inserted (ascending) when it is not one of them.
std::vector<double> grid_with_point(int count, double x0);

Eigen::VectorXd as_vector(const std::vector<double>& values);

/// M q'' + K q = M u for a control field u on `model`, with the stiffness factor K = B^T B.
control::StructuralSystem control_field_system(const fem::BeamModel& model);

/// The nodal matrices of the consistent `cost` (fem/consistent_cost.hpp) on `model`.
control::StructuralCost control_field_cost(const fem::BeamModel& model, fem::FieldCost cost,
                                           const fem::FieldCostWeights& weights);

/// The LQR of control_field_system with control_field_cost: decoupled in the FEM modes, so
/// control::structural_lqr takes its closed form.
control::StructuralLqrResult control_field_lqr(const fem::BeamModel& model, fem::FieldCost cost,
                                               const fem::FieldCostWeights& weights);

}  // namespace beamlqr::studies::detail
