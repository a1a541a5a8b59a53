#pragma once
/// @file
/// Estimates of the time a command takes, in seconds on one core, computed from its options
/// before anything runs, for the studies whose estimate is not yet the library's
/// (studies/study_estimate.hpp: the LQR and locality studies); require_time (cli_support.hpp)
/// compares them with --max-time. Each is a count of the run's dominant work times a rate fitted on
/// the reference machine (one core, x86-64 with AVX2, OpenBLAS): scripts/check-estimates prints
/// every estimate beside the measured time, and the CLI's documentation records that comparison.

#include <string>

namespace beamlqr::cli {

/// The structural LQR of the finite element beam (its factored-stiffness SVD and modal gains).
[[nodiscard]] double structural_lqr_seconds(double elements);

/// The dense generalized eigenproblem of the finite element beam (all modes).
[[nodiscard]] double dense_modal_solve_seconds(double elements);

/// The dense generalized eigenproblem of the clamped-clamped finite element beam on `elements`
/// elements (2 (N_e - 1) DOFs, all modes and shapes): one per distinct mesh of the locality law
/// sweep.
[[nodiscard]] double law_mesh_seconds(double elements);

/// One cost x damping x initial states x Lambda point of the locality law sweep: J* and the
/// best u = -d w_t and u = -(k w + d w_t) (nested grid-then-Brent searches, O(modes) per
/// trial) on its FEM, refined, analytic and infinite modes, `modes` in all, with its share of
/// the threshold crossings.
[[nodiscard]] double law_point_seconds(double modes);

/// Evaluating `modes` analytic modes (or modal sums of that many terms) at `points` points.
[[nodiscard]] double modal_evaluation_seconds(double modes, double points);

/// Bracketing and polishing `count` roots of cos k cosh k = 1 and their sigma_n, and the table.
[[nodiscard]] double roots_seconds(double count);

/// "12 s", "3.5 min" or "2.1 h".
[[nodiscard]] std::string format_duration(double seconds);

}  // namespace beamlqr::cli
