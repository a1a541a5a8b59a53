// libFuzzer target: the beamlqr command line parser. The input is split on NUL and space
// into argv (argv[0] "beamlqr"), parsed by the same CommandLine main() uses, and never run.
// A parse may only end in the documented refusals (CLI::ParseError, std::invalid_argument);
// any other exception, or a sanitizer report, is a finding.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <stdexcept>
#include <string>
#include <vector>

#include "command_line.hpp"

namespace {

constexpr std::size_t kMaxArguments = 64;

std::vector<std::string> split_arguments(const std::uint8_t* data, std::size_t size) {
  std::vector<std::string> args{"beamlqr"};
  std::string current;
  for (std::size_t i = 0; i < size && args.size() < kMaxArguments; ++i) {
    const char c = static_cast<char>(data[i]);
    if (c == '\0' || c == ' ') {
      args.push_back(current);
      current.clear();
    } else {
      current += c;
    }
  }
  if (!current.empty() && args.size() < kMaxArguments) args.push_back(current);
  return args;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::vector<std::string> args = split_arguments(data, size);
  std::vector<const char*> argv;
  for (const std::string& arg : args) argv.push_back(arg.c_str());
  try {
    beamlqr::cli::CommandLine command_line;
    const beamlqr::cli::CommandRun chosen =
        command_line.parse(static_cast<int>(argv.size()), argv.data());
    static_cast<void>(chosen);  // parsed only: running would compute and write files
  } catch (const CLI::ParseError&) {
  } catch (const std::invalid_argument&) {
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cli_parser_fuzzer: undocumented exception: %s\n", e.what());
    std::abort();
  }
  return 0;
}
