#pragma once
// Runs the real beamlqr binary (path compiled in as BEAMLQR_CLI_PATH) and captures its
// exit status, standard output and standard error.
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

namespace beamlqr::test {

struct CommandResult {
  int status = -1;
  std::string out;
  std::string err;
};

inline std::string slurp(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

/// A fresh, empty folder under the system temp directory, unique to this process.
inline std::filesystem::path fresh_temp_dir(const std::string& tag) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    ("beamlqr-cli-" + tag + "-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  return dir;
}

/// Runs `beamlqr <arguments>` (arguments are passed through the shell as written), with
/// standard output captured, or sent to `stdout_path` when one is given.
inline CommandResult run_beamlqr(const std::string& arguments,
                                 const std::string& stdout_path = "") {
  static std::atomic<int> calls{0};  // one capture folder per call: tests may run in threads
  const std::filesystem::path capture = fresh_temp_dir("capture-" + std::to_string(calls++));
  std::filesystem::create_directories(capture);
  const std::string out = stdout_path.empty() ? (capture / "out").string() : stdout_path;
  const std::string command = std::string("'") + BEAMLQR_CLI_PATH + "' " + arguments + " >'" + out +
                              "' 2>'" + (capture / "err").string() + "' </dev/null";
  const int raw = std::system(command.c_str());
  CommandResult result;
  result.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  result.out = slurp(capture / "out");
  result.err = slurp(capture / "err");
  std::filesystem::remove_all(capture);
  return result;
}

/// `beamlqr <arguments> --out DIR` into a fresh folder DIR, for tests of a run that must
/// succeed: construction REQUIREs exit status 0 and parses DIR/summary.json, and destruction
/// removes DIR, also when a later CHECK or REQUIRE of the test fails.
struct SuccessfulRun {
  SuccessfulRun(const std::string& tag, const std::string& arguments)
      : dir(fresh_temp_dir(tag)), result(run_beamlqr(arguments + " --out '" + dir.string() + "'")) {
    CAPTURE(arguments, result.err);  // a failure points here, so say which command it was
    REQUIRE(result.status == 0);
    summary = nlohmann::json::parse(slurp(dir / "summary.json"));
  }
  ~SuccessfulRun() { std::filesystem::remove_all(dir); }
  // One owner per folder: a copy would remove it a second time.
  SuccessfulRun(const SuccessfulRun&) = delete;
  SuccessfulRun& operator=(const SuccessfulRun&) = delete;

  std::filesystem::path dir;
  CommandResult result;
  nlohmann::json summary;
};

/// Number of lines of `text` (a trailing newline does not open a new line).
inline int line_count(const std::string& text) {
  int lines = 0;
  for (char c : text) lines += c == '\n';
  return lines + (!text.empty() && text.back() != '\n');
}

/// Bad input: `beamlqr <arguments> --out DIR` must exit with status 2, print exactly one
/// line on stderr and nothing on stdout, and leave no output folder behind.
inline void check_rejected(const std::string& arguments, const std::filesystem::path& out_dir) {
  CAPTURE(arguments);
  const CommandResult result = run_beamlqr(arguments + " --out '" + out_dir.string() + "'");
  CHECK(result.status == 2);
  CHECK(line_count(result.err) == 1);
  CHECK(result.out.empty());
  CHECK_FALSE(std::filesystem::exists(out_dir));
}

/// An --out folder below a regular file cannot be created: status 2, one stderr line naming
/// the problem, and nothing written next to the file.
inline void check_unwritable_out_rejected(const std::string& arguments, const std::string& tag) {
  const std::filesystem::path dir = fresh_temp_dir(tag);
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "file") << "x";
  const CommandResult result =
      run_beamlqr(arguments + " --out '" + (dir / "file" / "sub").string() + "'");
  CHECK(result.status == 2);
  CHECK(line_count(result.err) == 1);
  CHECK(result.err.find("cannot create output directory") != std::string::npos);
  int entries = 0;
  for ([[maybe_unused]] const auto& entry : std::filesystem::directory_iterator(dir)) ++entries;
  CHECK(entries == 1);
  std::filesystem::remove_all(dir);
}

/// A missing required --out: status 2 and one stderr line.
inline void check_missing_out_rejected(const std::string& arguments) {
  CAPTURE(arguments);
  const CommandResult result = run_beamlqr(arguments);
  CHECK(result.status == 2);
  CHECK(line_count(result.err) == 1);
}

/// `beamlqr <subcommand> --help` exits 0 and names every option listed.
inline void check_help_lists(const std::string& subcommand,
                             std::initializer_list<const char*> options) {
  const CommandResult result = run_beamlqr(subcommand + " --help");
  CHECK(result.status == 0);
  for (const char* option : options) {
    CAPTURE(option);
    CHECK(result.out.find(option) != std::string::npos);
  }
}

}  // namespace beamlqr::test
