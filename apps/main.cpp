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
#include "commands.hpp"

namespace {

// No option takes an empty value: "--q ''" or "--q=" is a mistake, not the default.
void reject_empty_values(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg.empty())
      throw std::invalid_argument(std::string("empty value") +
                                  (i > 1 ? std::string(" for ") + argv[i - 1] : std::string()));
    if (arg.rfind("--", 0) == 0 && arg.back() == '=')
      throw std::invalid_argument("empty value for " + arg.substr(0, arg.size() - 1));
  }
}

int run(int argc, char** argv) {
  CLI::App app{
      "beamlqr: LQR decentralization of a clamped-clamped Euler-Bernoulli beam.\n"
      "Each subcommand documents itself with --help; defaults are the seed paper's values."};
  app.require_subcommand(1, 1);
  app.set_version_flag("--version", std::string(BEAMLQR_VERSION));
  beamlqr::cli::add_roots_command(app);
  beamlqr::cli::add_kernel_command(app);
  beamlqr::cli::add_fem_command(app);
  beamlqr::cli::add_lqr_command(app);
  beamlqr::cli::add_locality_command(app);
  beamlqr::cli::add_convergence_command(app);

  try {
    reject_empty_values(argc, argv);
    app.parse(argc, argv);
    // Lost standard output (a full disk, a write error) is an output error too.
    std::cout.flush();
    if (!std::cout) throw beamlqr::OutputError("cannot write to standard output");
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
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
