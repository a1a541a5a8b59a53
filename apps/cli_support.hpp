#pragma once
/// @file
/// Helpers shared by the subcommands: list parsing and JSON output.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "beamlqr/io/atomic_output_directory.hpp"

namespace beamlqr::cli {

/// Parses a number written as a decimal ("0.25") or an exact fraction ("1/3"); the
/// fraction is evaluated as one correctly rounded division.
/// @throws std::invalid_argument naming `what` on anything else.
[[nodiscard]] double parse_number(const std::string& text, const std::string& what);

/// Parses a comma-separated list of parse_number values ("0.1,1/3,0.5").
/// @throws std::invalid_argument on an empty list or a malformed entry.
[[nodiscard]] std::vector<double> parse_number_list(const std::string& text,
                                                    const std::string& what);

/// Parses a comma-separated list of positive integers ("5,10,20").
/// @throws std::invalid_argument on an empty list, a malformed entry or a value < 1.
[[nodiscard]] std::vector<int> parse_positive_int_list(const std::string& text,
                                                       const std::string& what);

/// Stages `summary` as summary.json (numbers in shortest round-trip form).
void write_summary(io::AtomicOutputDirectory& out, const nlohmann::json& summary);

}  // namespace beamlqr::cli
