#include "time_estimate.hpp"

#include <cstdio>

namespace beamlqr::cli {
namespace {

// Rates fitted on the reference machine, one core, rounded up: seconds per unit of work.
constexpr double kStructuralLqrPerDofCubed = 1.2e-8;
constexpr double kModalSolvePerDofCubed = 1.2e-9;
// The locality law's meshes: fem::compute_modal_model timed alone (dev build, one OpenBLAS
// thread) took 1.29e-9 (1000 elements), 1.43e-9 (500) and 1.71e-9 (250) s per DOF cubed.
constexpr double kLawMeshPerDofCubed = 1.5e-9;
// The locality law's points, per mode summed over the point's four mode sets (FEM, refined,
// analytic, infinite): the default sweep (660 points, 1.1e6 modes in all, its crossings refined)
// took 22 s of CPU beside ~6 s of eigenproblems, 1.5e-5 s per mode; rounded up.
constexpr double kLawPointPerMode = 2.0e-5;
constexpr double kModalEvaluationPerTerm = 3.0e-8;
constexpr double kRootSeconds = 5.0e-6;

double cube(double value) { return value * value * value; }
double dofs(double elements) { return 2.0 * elements; }

}  // namespace

double structural_lqr_seconds(double elements) {
  return kStructuralLqrPerDofCubed * cube(dofs(elements));
}

double dense_modal_solve_seconds(double elements) {
  return kModalSolvePerDofCubed * cube(dofs(elements));
}

double law_mesh_seconds(double elements) {
  return kLawMeshPerDofCubed * cube(2.0 * (elements - 1.0));
}

double law_point_seconds(double modes) { return kLawPointPerMode * modes; }

double modal_evaluation_seconds(double modes, double points) {
  return kModalEvaluationPerTerm * modes * points;
}

double roots_seconds(double count) { return kRootSeconds * count; }

std::string format_duration(double seconds) {
  char text[32];
  if (seconds < 10.0) {
    std::snprintf(text, sizeof text, "%.1f s", seconds);
  } else if (seconds < 120.0) {
    std::snprintf(text, sizeof text, "%.0f s", seconds);
  } else if (seconds < 7200.0) {
    std::snprintf(text, sizeof text, "%.1f min", seconds / 60.0);
  } else {
    std::snprintf(text, sizeof text, "%.3g h", seconds / 3600.0);
  }
  return text;
}

}  // namespace beamlqr::cli
