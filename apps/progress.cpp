#include "progress.hpp"

#include <unistd.h>

#include <iostream>
#include <utility>

namespace beamlqr::cli {

void add_quiet_flag(CLI::App* sub, bool& quiet) {
  sub->add_flag("--quiet", quiet, "no progress line on stderr (shown only on a terminal)");
}

Progress::Progress(std::string command, bool quiet)
    : command_(std::move(command)), shown_(!quiet && ::isatty(STDERR_FILENO) == 1) {}

void Progress::clear() {
  if (!shown_ || width_ == 0) return;
  rewrite("");
  std::cerr << '\r' << std::flush;
}

void Progress::step(const std::string& name) {
  if (shown_) rewrite(command_ + ": " + name);
}

void Progress::rewrite(const std::string& text) {
  // Blank out what is left of a longer previous text.
  const std::size_t padding = width_ > text.size() ? width_ - text.size() : 0;
  std::cerr << '\r' << text << std::string(padding, ' ') << std::flush;
  width_ = text.size();
}

}  // namespace beamlqr::cli
