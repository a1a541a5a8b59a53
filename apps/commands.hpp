#pragma once
/// @file
/// The subcommands of the beamlqr program; each adds itself to the parent app.

#include <CLI/CLI.hpp>

namespace beamlqr::cli {

/// `beamlqr roots --count N [--out DIR]`: roots of cos k cosh k = 1 (paper eq. 8).
void add_roots_command(CLI::App& app);

}  // namespace beamlqr::cli
