#pragma once
/// @file
/// Estimates of the time a command takes, in seconds on one core, computed from its options
/// before anything runs; require_time (cli_support.hpp) compares them with --max-time. Each is
/// a count of the run's dominant work times a rate fitted on the reference machine (one core,
/// x86-64 with AVX2, OpenBLAS): scripts/check-estimates prints every estimate beside the
/// measured time, and the CLI's documentation records that comparison.

#include <string>

namespace beamlqr::cli {

/// The dense LQR study of the finite element beam (Riccati equation, banded gains, responses),
/// per state cubed (4 (N_e - 1) states for clamped ends), at the distributed scenario's fitted
/// rate times `scenario_factor`; and its cross-check by GSL's rk8pd over the shorter of 0.02 s
/// and 400 periods of the highest mode (lqr_study.hpp): steps ~ periods (~N_e^2 up to 52
/// elements, then constant), a dense product each (~N_e^2).
[[nodiscard]] double dense_lqr_study_seconds(double elements, double scenario_factor = 1.0);

/// Propagating three responses (closed, open, cross-checked) to `samples` output times: a
/// dense product per state and sample.
[[nodiscard]] double response_samples_seconds(double elements, double samples);

/// One cost x layout run of the locality sweep on `elements` elements (its Riccati equation and
/// the three Lyapunov solves of each of `half_widths` bands).
[[nodiscard]] double locality_run_seconds(double elements, double half_widths);

/// The saturated closed loop integrated by GSL's rk8pd over `horizon` seconds: ~N_e^4 as the
/// cross-check above (steps ~N_e^2, each ~N_e^2), with an N_e^3 term fitted beside it.
[[nodiscard]] double saturated_simulation_seconds(double elements, double horizon);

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
