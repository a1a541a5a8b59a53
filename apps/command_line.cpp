#include "command_line.hpp"

#include <stdexcept>
#include <string>

namespace beamlqr::cli {
namespace {

// No option takes an empty value: "--q ''" or "--q=" is a mistake, not the default.
void reject_empty_values(int argc, const char* const* argv) {
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg.empty())
      throw std::invalid_argument(std::string("empty value") +
                                  (i > 1 ? std::string(" for ") + argv[i - 1] : std::string()));
    if (arg.rfind("--", 0) == 0 && arg.back() == '=')
      throw std::invalid_argument("empty value for " + arg.substr(0, arg.size() - 1));
  }
}

}  // namespace

CommandLine::CommandLine()
    : app_(
          "beamlqr: LQR decentralization of a clamped-clamped Euler-Bernoulli beam.\n"
          "Each subcommand documents itself with --help; defaults are the seed paper's values.") {
  app_.require_subcommand(1, 1);
  app_.set_version_flag("--version", std::string(BEAMLQR_VERSION));
  add_roots_command(app_, chosen_);
  add_kernel_command(app_, chosen_);
  add_fem_command(app_, chosen_);
  add_lqr_command(app_, chosen_);
  add_locality_command(app_, chosen_);
  add_convergence_command(app_, chosen_);
  add_law_command(app_, chosen_);
}

CommandRun CommandLine::parse(int argc, const char* const* argv) {
  reject_empty_values(argc, argv);
  chosen_ = nullptr;
  app_.parse(argc, argv);
  if (!chosen_) throw std::invalid_argument("no subcommand chosen");
  return chosen_;
}

}  // namespace beamlqr::cli
