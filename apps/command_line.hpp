#pragma once
/// @file
/// The beamlqr command line: every subcommand with its options, parsed without running
/// anything. main() parses, then runs what the parse chose, then checks the output; the
/// parser's fuzz target (tests/fuzz) parses only.

#include <CLI/CLI.hpp>

#include "commands.hpp"

namespace beamlqr::cli {

class CommandLine {
 public:
  CommandLine();
  CommandLine(const CommandLine&) = delete;
  CommandLine& operator=(const CommandLine&) = delete;

  /// Parses `argv` (argv[0] the program): the chosen subcommand's run, not yet executed.
  /// @throws CLI::ParseError on a bad command line, and for --help and --version (exit
  ///   code 0); std::invalid_argument on an empty value ("--q ''", "--r=").
  [[nodiscard]] CommandRun parse(int argc, const char* const* argv);

  /// Prints the help, the version or a parse error as CLI11 does; its exit status.
  int exit(const CLI::Error& error) { return app_.exit(error); }

 private:
  CLI::App app_;
  CommandRun chosen_;
};

}  // namespace beamlqr::cli
