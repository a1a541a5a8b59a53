// beamlqr: the command line of the library (README, "Command line").
// Exit status: 0 success, 2 bad input or unwritable output, 1 numerical failure;
// every error is one line on stderr and leaves no partial output behind.
#include <CLI/CLI.hpp>
#include <filesystem>
#include <iostream>
#include <stdexcept>
#include <string>

#include "beamlqr/core/error.hpp"
#include "beamlqr/io/atomic_output_directory.hpp"
#include "command_line.hpp"

namespace {

// Parse, then run the chosen subcommand (which computes and writes its output), then check
// that standard output took everything.
int run(int argc, char** argv) {
  beamlqr::cli::CommandLine command_line;
  try {
    const beamlqr::cli::CommandRun chosen = command_line.parse(argc, argv);
    chosen();
    // Lost standard output (a full disk, a write error) is an output error too.
    std::cout.flush();
    if (!std::cout) throw beamlqr::OutputError("cannot write to standard output");
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return command_line.exit(e);  // --help, --version
    std::cerr << "beamlqr: error: " << e.what() << "\n";
    return 2;
  } catch (const std::invalid_argument& e) {
    std::cerr << "beamlqr: error: " << e.what() << "\n";
    return 2;
  } catch (const beamlqr::OutputError& e) {
    std::cerr << "beamlqr: error: " << e.what() << "\n";
    return 2;
  } catch (const std::filesystem::filesystem_error& e) {
    std::cerr << "beamlqr: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "beamlqr: numerical failure: " << e.what() << "\n";
    return 1;
  }
  return 0;
}

}  // namespace

// Setting up the parser can throw too (CLI::ConstructionError on a badly declared option,
// std::bad_alloc): still one line and a status, never std::terminate.
int main(int argc, char** argv) {
  beamlqr::io::remove_staging_on_signals();
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "beamlqr: internal error: " << e.what() << "\n";
  } catch (...) {
    std::cerr << "beamlqr: internal error: unknown exception\n";
  }
  return 1;
}
