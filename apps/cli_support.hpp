#pragma once
/// @file
/// Helpers shared by the subcommands: list parsing and JSON output.

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "beamlqr/io/atomic_output_directory.hpp"
#include "beamlqr/studies/beam_study.hpp"

namespace beamlqr::cli {

/// Parses a number written as a decimal ("0.25") or an exact fraction ("1/3"); the
/// fraction is evaluated as one correctly rounded division. The value is finite, and not 0
/// unless the text says 0: a decimal or quotient beyond the double range is refused.
/// @throws std::invalid_argument naming `what` on anything else.
[[nodiscard]] double parse_number(const std::string& text, const std::string& what);

/// Parses a comma-separated list of parse_number values ("0.1,1/3,0.5").
/// @throws std::invalid_argument on an empty list or a malformed entry.
[[nodiscard]] std::vector<double> parse_number_list(const std::string& text,
                                                    const std::string& what);

/// Adds the real option `name` to `sub`, read by parse_number into `value`: a decimal or a
/// fraction p/q, correctly rounded. Hex floats ("0x1p3"), "inf", "nan" and spaces, which
/// CLI11's own conversion accepts, are errors, as in every list option.
CLI::Option* add_real_option(CLI::App* sub, const std::string& name, double& value,
                             const std::string& description);
/// As above, for an option whose absence means "the scenario's default".
CLI::Option* add_real_option(CLI::App* sub, const std::string& name, std::optional<double>& value,
                             const std::string& description);

/// Parses a decimal integer: an optional '-' and digits only (no '+', spaces, or the octal,
/// hex and binary prefixes CLI11's own conversion accepts: "010" is ten).
/// @throws std::invalid_argument naming `what` on anything else or a value outside int.
[[nodiscard]] int parse_decimal_int(const std::string& text, const std::string& what);

/// CLI11 transform for every integer option: rewrites the value through parse_decimal_int,
/// so "010" reaches the option as 10 and "0x10" is an error.
[[nodiscard]] CLI::Validator decimal_integer();

/// Parses a comma-separated list of parse_decimal_int values in [minimum, maximum] ("0,1,2");
/// the one parser of every integer list option ("1e1", "2.0" and "1/2" are errors).
/// @throws std::invalid_argument naming `what` on an empty list, a malformed entry or a
///         value outside the range.
[[nodiscard]] std::vector<int> parse_int_list(const std::string& text, const std::string& what,
                                              int minimum, int maximum);

/// parse_int_list of positive integers ("5,10,20").
[[nodiscard]] std::vector<int> parse_positive_int_list(const std::string& text,
                                                       const std::string& what);

/// The value `parse(text)` of a library name table (to_string's inverse beside each enum),
/// its std::invalid_argument prefixed with the option it came from ("lqr --method: unknown
/// CARE method ..."): the command line never spells an enum's names itself.
template <class Parse>
[[nodiscard]] auto parse_named_option(const std::string& option, const std::string& text,
                                      const Parse& parse) {
  try {
    return parse(text);
  } catch (const std::invalid_argument& error) {
    throw std::invalid_argument(option + ": " + error.what());
  }
}

/// "a | b | c": the names of a library name table, for an option's help.
[[nodiscard]] std::string names_text(const std::vector<std::string>& names);

/// Memory a run may use unless --max-memory says otherwise, GiB.
inline constexpr double kDefaultMaxMemoryGib = 4.0;

/// Adds `--max-memory GIB` (default kDefaultMaxMemoryGib, a positive real option) to `sub`,
/// bound to `limit_gib`.
void add_max_memory_option(CLI::App* sub, double& limit_gib);

/// Refuses a run whose estimated memory exceeds the limit, before anything is allocated.
/// @throws std::invalid_argument naming `what`, the estimate and the limit.
void require_memory(double estimate_bytes, double limit_gib, const std::string& what);

/// Time a run may take unless --max-time says otherwise, seconds (one hour).
inline constexpr double kDefaultMaxTimeSeconds = 3600.0;

/// Adds `--max-time SECONDS` (default kDefaultMaxTimeSeconds, a positive real option) to `sub`,
/// bound to `limit_seconds`.
void add_max_time_option(CLI::App* sub, double& limit_seconds);

/// Refuses a run whose estimated time (time_estimate.hpp) exceeds the limit, before it starts.
/// @throws std::invalid_argument naming `what`, the estimate and the limit.
void require_time(double estimate_seconds, double limit_seconds, const std::string& what);

/// What a run was estimated to need before it started (require_memory, require_time).
struct ResourceEstimate {
  double memory_bytes = 0.0;
  double seconds = 0.0;  ///< on one core
};

/// Stages `summary`, with the run's estimate as "estimate" {memory_bytes, seconds}, as
/// summary.json (numbers in shortest round-trip form), marked as a beamlqr result listing
/// every file of the run (io::AtomicOutputDirectory::write_summary): the last file staged.
void write_summary(io::AtomicOutputDirectory& out, nlohmann::json summary,
                   const ResourceEstimate& estimate);

/// Adds `--damping MODEL` to `sub`: a damping model in the text form of
/// beamlqr::parse_damping_model (none, modal:ZETA, external:ALPHA, kelvin-voigt:BETA,
/// rayleigh:ALPHA,BETA) in place of Table 1's constant modal ratio 5e-5.
CLI::Option* add_damping_option(CLI::App* sub, std::string& model);

/// Applies a --damping text (empty: not given, the parameters' ratio stays) to `setup`: its
/// damping model, with the parameters' constant ratio set to 0.
/// @throws std::invalid_argument naming the text (parse_damping_model).
void apply_damping_option(const std::string& model, studies::BeamStudyOptions& setup);

/// The damping of `setup` as text: its model, or "modal:ZETA" of the parameters' ratio.
[[nodiscard]] std::string damping_text(const studies::BeamStudyOptions& setup);

}  // namespace beamlqr::cli
