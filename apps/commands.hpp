#pragma once
/// @file
/// The subcommands of the beamlqr program; each adds itself to the parent app, and parsing
/// it sets `chosen` to its run with the parsed options (run by the caller, not by the parse).

#include <CLI/CLI.hpp>
#include <functional>

namespace beamlqr::cli {

/// What a parsed command line does: the chosen subcommand's computation and output.
using CommandRun = std::function<void()>;

/// `beamlqr roots --count N [--out DIR]`: roots of cos k cosh k = 1 (paper eq. 8).
void add_roots_command(CLI::App& app, CommandRun& chosen);

/// `beamlqr kernel [--ntr L] [--x0 L] [--grid N] [--cost state|energy] --out DIR`: feedback
/// kernels of the normalised beam and their localization (paper eq. 30, Figure 2).
void add_kernel_command(CLI::App& app, CommandRun& chosen);

/// `beamlqr fem [--elements 50] [--bc clamped-clamped] [--modes all] --out DIR`: the finite
/// element beam cross-validated against the analytic spectra and modes (paper eqs. 33-35).
void add_fem_command(CLI::App& app, CommandRun& chosen);

/// `beamlqr lqr --scenario distributed|point [--elements 50] [--method schur] --out DIR`:
/// optimal LQR of the FEM beam (paper Section 3.4): J = x0^T P x0 and the CARE diagnostics.
void add_lqr_command(CLI::App& app, CommandRun& chosen);

/// `beamlqr locality [--elements 50,100,200] [--cases ...] --out DIR`: banded LQR, gain
/// decay and decentralized damping for the paper's, the L2 and the energy cost.
void add_locality_command(CLI::App& app, CommandRun& chosen);

/// `beamlqr convergence [--elements 10,...,320] [--x0 1/2,1/3] [--control-weights ...] --out
/// DIR`: FEM feedback kernels against the PDE kernels, and the width of the optimal feedback
/// against the infinite beam's prediction.
void add_convergence_command(CLI::App& app, CommandRun& chosen);

/// `beamlqr law [--lambdas 1,...,100] [--costs l2,energy] [--damping MODEL ...]
/// [--initial-states equal-amplitude,equal-energy] --out DIR`: the locality law, J/J* - 1 of the
/// best decentralized laws u = -d w_t and u = -(k w + d w_t) over the locality number Lambda on
/// the FEM, analytic and infinite beam, and the thresholds Lambda*.
void add_law_command(CLI::App& app, CommandRun& chosen);

}  // namespace beamlqr::cli
