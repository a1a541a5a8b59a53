#pragma once
/// @file
/// The one way a study subcommand runs, after it has parsed its options into a spec and
/// estimated it: refuse a run above the memory and time limits, open the output folder
/// (refusing an unusable one before anything is computed), show the progress line, run, stage
/// the files and summary.json (with the estimate), commit the folder in one rename.

#include <nlohmann/json.hpp>
#include <string>
#include <utility>

#include "beamlqr/io/atomic_output_directory.hpp"
#include "cli_support.hpp"
#include "progress.hpp"

namespace beamlqr::cli {

/// The options every study subcommand shares: its limits, progress line and output folder.
struct RunLimits {
  double max_memory_gib = kDefaultMaxMemoryGib;
  double max_time_seconds = kDefaultMaxTimeSeconds;
  bool quiet = false;
  std::string out;
};

/// The RunLimits of a subcommand's options (their --max-memory, --max-time, --quiet, --out).
template <class Options>
[[nodiscard]] RunLimits limits_of(const Options& options) {
  return {options.max_memory_gib, options.max_time_seconds, options.quiet, options.out};
}

/// Runs the study `command` estimated at `estimate`: `run(progress)` computes the result
/// (naming its steps on `progress`), `write(out, result)` stages its files and returns the
/// summary, which is staged last with the estimate; the folder is committed and the result
/// returned for the command's stdout line.
/// @throws std::invalid_argument (require_memory, require_time, an unusable --out) before
///         anything is computed; whatever `run` and `write` throw, leaving nothing behind.
template <class Run, class Write>
auto run_study(const std::string& command, const RunLimits& limits,
               const ResourceEstimate& estimate, const Run& run, const Write& write) {
  require_memory(estimate.memory_bytes, limits.max_memory_gib, command);
  require_time(estimate.seconds, limits.max_time_seconds, command);
  io::AtomicOutputDirectory out(limits.out);
  Progress progress(command, limits.quiet);
  auto result = run(progress);
  progress.step("writing " + limits.out);
  nlohmann::json summary = write(out, result);
  write_summary(out, std::move(summary), estimate);
  out.commit();
  progress.clear();
  return result;
}

}  // namespace beamlqr::cli
