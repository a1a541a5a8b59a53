#pragma once
/// @file
/// The progress line of a long run: one line on stderr, rewritten in place ('\r') as the run
/// moves from step to step, and cleared when the run ends or fails (so an error message
/// starts on a clean line). Shown only when stderr is a terminal and --quiet is not given:
/// pipes, logs and scripts see nothing.

#include <CLI/CLI.hpp>
#include <cstddef>
#include <string>

namespace beamlqr::cli {

/// Adds `--quiet` (no progress line) to `sub`, bound to `quiet`.
void add_quiet_flag(CLI::App* sub, bool& quiet);

class Progress {
 public:
  /// A progress line headed by `command`; silent if `quiet` or stderr is not a terminal.
  Progress(std::string command, bool quiet);
  ~Progress() { clear(); }
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  /// Replaces the line by "<command>: <name>".
  void step(const std::string& name);

  /// Blanks the line and returns the cursor to its start, before anything else is printed.
  void clear();

  /// Whether the line is shown at all.
  [[nodiscard]] bool shown() const noexcept { return shown_; }

 private:
  void rewrite(const std::string& text);

  std::string command_;
  bool shown_ = false;
  std::size_t width_ = 0;  // of the text on the line now, to blank it out
};

}  // namespace beamlqr::cli
