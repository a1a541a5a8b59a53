// The progress line (apps/progress.hpp): on a terminal a run names its steps on stderr, one
// line rewritten in place; under --quiet, or with stderr not a terminal, nothing is shown.
// The runs get a pseudo-terminal from forkpty, as an interactive shell would give them.
#include <fcntl.h>
#include <pty.h>
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cerrno>
#include <filesystem>
#include <string>
#include <vector>

#include "cli/run_command.hpp"

namespace fs = std::filesystem;
using namespace beamlqr::test;

namespace {

struct TerminalRun {
  int status = -1;
  std::string terminal;  // everything the run wrote to the terminal
};

// Runs `beamlqr <args>` with standard output and error on a fresh pseudo-terminal, or with
// standard error sent to `stderr_path` when one is given.
TerminalRun run_on_terminal(const std::vector<std::string>& args,
                            const std::string& stderr_path = "") {
  int master = -1;
  const pid_t pid = ::forkpty(&master, nullptr, nullptr, nullptr);
  REQUIRE(pid >= 0);
  if (pid == 0) {
    if (!stderr_path.empty()) {
      const int file = ::open(stderr_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      ::dup2(file, STDERR_FILENO);
    }
    std::vector<char*> argv{const_cast<char*>(BEAMLQR_CLI_PATH)};
    for (const std::string& arg : args) argv.push_back(const_cast<char*>(arg.c_str()));
    argv.push_back(nullptr);
    ::execv(BEAMLQR_CLI_PATH, argv.data());
    ::_exit(127);
  }
  TerminalRun run;
  char buffer[4096];
  for (;;) {  // until the child closes the terminal (EIO on Linux) or end of file
    const ssize_t n = ::read(master, buffer, sizeof buffer);
    if (n > 0)
      run.terminal.append(buffer, static_cast<std::size_t>(n));
    else if (n < 0 && errno == EINTR)
      continue;
    else
      break;
  }
  ::close(master);
  int raw = 0;
  ::waitpid(pid, &raw, 0);
  run.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  return run;
}

struct ProgressCase {
  std::vector<std::string> args;  // --out DIR is appended
  std::string step;               // a step the line must name, after a '\r', with its time estimate
};

const std::vector<ProgressCase> kProgressCases = {
    {{"roots", "--count", "3"}, "\rroots: finding 3 roots (about "},
    {{"kernel", "--ntr", "5", "--grid", "11", "--x0", "1/2"},
     "\rkernel: computing the kernels of 1 truncation orders at 1 points (about "},
    {{"fem", "--elements", "8", "--convergence", "4,8", "--convergence-modes", "2"},
     "\rfem: modal solves of 3 meshes (about "},
    {{"locality", "--elements", "4,6", "--cases", "paper/nodal", "--half-widths", "0"},
     "\rlocality: paper/nodal, 6 elements (2/2, about "},
};

// Carriage returns that do not end a line (the terminal writes "\r\n" for every "\n"): the
// rewrites of a progress line.
int bare_carriage_returns(const std::string& text) {
  int count = 0;
  for (std::size_t i = 0; i < text.size(); ++i)
    count += text[i] == '\r' && (i + 1 == text.size() || text[i + 1] != '\n');
  return count;
}

std::vector<std::string> with_out(std::vector<std::string> args, const fs::path& dir) {
  args.insert(args.end(), {"--out", dir.string()});
  return args;
}

}  // namespace

TEST_CASE("on a terminal a run names its steps on one line rewritten in place", "[cli][progress]") {
  for (const ProgressCase& c : kProgressCases) {
    CAPTURE(c.args);
    const fs::path dir = fresh_temp_dir("progress-" + c.args.front());
    const TerminalRun run = run_on_terminal(with_out(c.args, dir));
    CHECK(run.status == 0);
    CHECK_THAT(run.terminal, Catch::Contains(c.step));
    CHECK_THAT(run.terminal, Catch::Contains("\r" + c.args.front() + ": writing " + dir.string()));
    CHECK(bare_carriage_returns(run.terminal) >= 3);  // two steps and the clearing
    // In place: from this step to the next one's rewrite there is no line break.
    const std::size_t step = run.terminal.find(c.step);
    REQUIRE(step != std::string::npos);
    const std::size_t next = run.terminal.find("\r" + c.args.front() + ": ", step + 1);
    REQUIRE(next != std::string::npos);
    CHECK(run.terminal.substr(step, next - step).find('\n') == std::string::npos);
    CHECK(fs::exists(dir / "summary.json"));
    fs::remove_all(dir);
  }
}

TEST_CASE("with --quiet no progress line, also on a terminal", "[cli][progress]") {
  for (const ProgressCase& c : kProgressCases) {
    CAPTURE(c.args);
    const fs::path dir = fresh_temp_dir("progress-quiet-" + c.args.front());
    std::vector<std::string> args = with_out(c.args, dir);
    args.emplace_back("--quiet");
    const TerminalRun run = run_on_terminal(args);
    CHECK(run.status == 0);
    CHECK_THAT(run.terminal, !Catch::Contains("\r" + c.args.front() + ": "));
    CHECK(bare_carriage_returns(run.terminal) == 0);
    CHECK(fs::exists(dir / "summary.json"));
    fs::remove_all(dir);
  }
}

TEST_CASE("stderr not a terminal: no progress line", "[cli][progress]") {
  const fs::path capture = fresh_temp_dir("progress-pipe");
  fs::create_directories(capture);
  for (const ProgressCase& c : kProgressCases) {
    CAPTURE(c.args);
    const fs::path dir = capture / "out";
    // Standard output on the terminal, standard error to a file.
    const TerminalRun run = run_on_terminal(with_out(c.args, dir), (capture / "err").string());
    CHECK(run.status == 0);
    CHECK(slurp(capture / "err").empty());
    CHECK(bare_carriage_returns(run.terminal) == 0);
    // And with both captured to files, as every other test runs the binary.
    fs::remove_all(dir);
    std::string arguments;
    for (const std::string& arg : with_out(c.args, dir)) arguments += "'" + arg + "' ";
    const CommandResult piped = run_beamlqr(arguments);
    CHECK(piped.status == 0);
    CHECK(piped.err.empty());
    fs::remove_all(dir);
  }
  fs::remove_all(capture);
}
