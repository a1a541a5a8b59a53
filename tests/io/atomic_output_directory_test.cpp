#include "beamlqr/io/atomic_output_directory.hpp"

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <catch2/catch.hpp>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "beamlqr/core/error.hpp"

namespace fs = std::filesystem;
using beamlqr::io::AtomicOutputDirectory;

namespace {
fs::path fresh_temp_dir(const std::string& tag) {
  const fs::path dir =
      fs::temp_directory_path() / ("beamlqr-io-test-" + tag + "-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  return dir;
}

std::string read_file(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

std::size_t entries(const fs::path& dir) {
  return static_cast<std::size_t>(std::distance(fs::directory_iterator(dir), {}));
}

// The names in `dir`, sorted.
std::vector<std::string> names(const fs::path& dir) {
  std::vector<std::string> result;
  for (const fs::directory_entry& entry : fs::directory_iterator(dir))
    result.push_back(entry.path().filename().string());
  std::sort(result.begin(), result.end());
  return result;
}

// A previous result: summary.json and one more file.
void make_result(const fs::path& dir, const std::string& tag) {
  fs::create_directories(dir);
  std::ofstream(dir / "summary.json") << tag;
  std::ofstream(dir / (tag + ".csv")) << tag;
}

// Runs `body` in a child process and returns its wait status.
template <typename Body>
int in_child(Body body) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    body();
    ::_exit(0);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  return status;
}
}  // namespace

TEST_CASE("committed files appear, staging disappears", "[io]") {
  const fs::path dir = fresh_temp_dir("commit");
  {
    AtomicOutputDirectory out(dir / "nested");
    out.write("a.csv", "x\n1\n");
    out.write("summary.json", "{}\n");
    CHECK_FALSE(fs::exists(dir / "nested" / "a.csv"));  // not before commit
    out.commit();
  }
  CHECK(read_file(dir / "nested" / "a.csv") == "x\n1\n");
  CHECK(names(dir / "nested") == std::vector<std::string>{"a.csv", "summary.json"});
  CHECK(names(dir) == std::vector<std::string>{"nested"});  // no staging left beside it
  fs::remove_all(dir);
}

TEST_CASE("staging happens beside the target, which appears only on commit", "[io]") {
  const fs::path dir = fresh_temp_dir("beside");
  {
    AtomicOutputDirectory out(dir / "result");
    out.write("a.csv", "1\n");
    CHECK_FALSE(fs::exists(dir / "result"));
    REQUIRE(entries(dir) == 1);
    CHECK(names(dir).front().rfind(beamlqr::io::kStagingPrefix, 0) == 0);
    out.commit();
  }
  CHECK(names(dir) == std::vector<std::string>{"result"});
  fs::remove_all(dir);
}

TEST_CASE("an abandoned output leaves nothing behind", "[io]") {
  const fs::path dir = fresh_temp_dir("abandon");
  try {
    AtomicOutputDirectory out(dir / "deeper" / "still");
    out.write("a.csv", "partial");
    throw std::runtime_error("study failed");
  } catch (const std::runtime_error&) {
  }
  CHECK_FALSE(fs::exists(dir));  // every folder it created is gone again

  make_result(dir / "old", "old");
  {
    AtomicOutputDirectory out(dir / "old");
    out.write("summary.json", "partial");
  }
  CHECK(names(dir / "old") == std::vector<std::string>{"old.csv", "summary.json"});
  CHECK(read_file(dir / "old" / "summary.json") == "old");
  CHECK(entries(dir) == 1);
  fs::remove_all(dir);
}

TEST_CASE("a commit replaces a previous result as a whole", "[io]") {
  const fs::path dir = fresh_temp_dir("replace");
  make_result(dir / "out", "old");
  {
    AtomicOutputDirectory out(dir / "out");
    out.write("summary.json", "new");
    out.commit();
  }
  CHECK(names(dir / "out") == std::vector<std::string>{"summary.json"});
  CHECK(read_file(dir / "out" / "summary.json") == "new");
  CHECK(names(dir) == std::vector<std::string>{"out"});

  fs::create_directories(dir / "empty");
  {
    AtomicOutputDirectory out(dir / "empty");
    out.write("summary.json", "new");
    out.commit();
  }
  CHECK(names(dir / "empty") == std::vector<std::string>{"summary.json"});
  fs::remove_all(dir);
}

TEST_CASE("a folder that is not a result is refused before anything is written", "[io]") {
  const fs::path dir = fresh_temp_dir("refuse");
  fs::create_directories(dir / "user");
  std::ofstream(dir / "user" / "keep.txt") << "user file";
  fs::create_directories(dir / "odd" / "summary.json");  // a folder of that name
  std::ofstream(dir / "odd" / "keep.txt") << "user file";
  CHECK_THROWS_AS(AtomicOutputDirectory(dir / "user"), beamlqr::OutputError);
  CHECK_THROWS_AS(AtomicOutputDirectory(dir / "odd"), beamlqr::OutputError);
  CHECK(names(dir) == std::vector<std::string>{"odd", "user"});
  CHECK(names(dir / "user") == std::vector<std::string>{"keep.txt"});
  fs::remove_all(dir);
}

TEST_CASE("unwritable directories and bad names are errors", "[io]") {
  const fs::path dir = fresh_temp_dir("bad");
  fs::create_directories(dir);
  std::ofstream(dir / "file") << "not a directory";
  CHECK_THROWS_AS(AtomicOutputDirectory(dir / "file"), beamlqr::OutputError);
  CHECK_THROWS_AS(AtomicOutputDirectory(dir / "file" / "sub"), beamlqr::OutputError);
  CHECK_THROWS_AS(AtomicOutputDirectory(""), beamlqr::OutputError);
  fs::create_symlink("loop", dir / "loop");
  CHECK_THROWS_AS(AtomicOutputDirectory(dir / "loop" / "sub"), beamlqr::OutputError);
  {
    AtomicOutputDirectory out(dir / "ok");
    CHECK_THROWS_AS(out.write("sub/a.csv", ""), std::invalid_argument);
    CHECK_THROWS_AS(out.write("..", ""), std::invalid_argument);
    CHECK_THROWS_AS(out.write(std::string("a\0b.csv", 7), ""), std::invalid_argument);
    CHECK_THROWS_AS(out.write(std::string(256, 'a'), ""), std::invalid_argument);
    out.write("a.csv", "1");
    CHECK_THROWS_AS(out.write("a.csv", "2"), std::invalid_argument);
  }
  CHECK(names(dir) == std::vector<std::string>{"file", "loop"});
  fs::remove_all(dir);
}

TEST_CASE("staging folders of dead processes are removed, live ones kept", "[io]") {
  const fs::path dir = fresh_temp_dir("stale");
  fs::create_directories(dir);
  // A child that has exited and been reaped: its pid names a process that no longer runs.
  const pid_t dead = ::fork();
  if (dead == 0) ::_exit(0);
  ::waitpid(dead, nullptr, 0);
  const std::string prefix = beamlqr::io::kStagingPrefix;
  const fs::path stale = dir / (prefix + std::to_string(dead) + "-0");
  const fs::path live = dir / (prefix + std::to_string(::getppid()) + "-0");
  fs::create_directories(stale);
  std::ofstream(stale / "summary.json") << "cut off";
  fs::create_directories(live);
  {
    AtomicOutputDirectory out(dir / "out");
    out.write("summary.json", "{}");
    out.commit();
  }
  CHECK_FALSE(fs::exists(stale));
  CHECK(fs::exists(live));
  CHECK(names(dir / "out") == std::vector<std::string>{"summary.json"});
  fs::remove_all(dir);
}

TEST_CASE("a signal removes the staging folder and still ends the process", "[io]") {
  const fs::path dir = fresh_temp_dir("signal");
  for (const int signal_number : {SIGINT, SIGTERM, SIGHUP, SIGQUIT}) {
    CAPTURE(signal_number);
    const int status = in_child([&] {
      const rlimit no_core{0, 0};  // SIGQUIT's default action would dump core
      ::setrlimit(RLIMIT_CORE, &no_core);
      beamlqr::io::remove_staging_on_signals();
      AtomicOutputDirectory out(dir / "new" / "out");
      out.write("summary.json", "{}");
      out.write("a.csv", std::string(1 << 20, 'x'));
      ::raise(signal_number);
      out.commit();  // not reached
    });
    CHECK(WIFSIGNALED(status));
    CHECK(WTERMSIG(status) == signal_number);
    CHECK_FALSE(fs::exists(dir));  // the parent it created is gone too
  }
  fs::remove_all(dir);
}

TEST_CASE("a signal that lands in another thread waits for this thread's commit", "[io]") {
  const fs::path dir = fresh_temp_dir("signal-thread");
  for (const int signal_number : {SIGINT, SIGTERM, SIGHUP, SIGQUIT}) {
    CAPTURE(signal_number);
    const int status = in_child([&] {
      const rlimit no_core{0, 0};
      ::setrlimit(RLIMIT_CORE, &no_core);
      beamlqr::io::remove_staging_on_signals();
      AtomicOutputDirectory out(dir / "out");
      out.write("summary.json", "{}");
      // A worker that does not hold the signals back (as a BLAS thread) receives one while
      // this thread is in a critical section, simulated by holding the signals back here.
      std::atomic<bool> go{false}, delivered{false};
      std::thread worker([&] {
        while (!go.load()) std::this_thread::yield();
        ::pthread_kill(::pthread_self(), signal_number);
        delivered.store(true);
      });
      worker.detach();
      sigset_t set;
      sigemptyset(&set);
      for (const int held : {SIGINT, SIGTERM, SIGHUP, SIGQUIT}) sigaddset(&set, held);
      ::pthread_sigmask(SIG_BLOCK, &set, nullptr);
      go.store(true);
      while (!delivered.load()) std::this_thread::yield();
      out.commit();
      ::pthread_sigmask(SIG_UNBLOCK, &set, nullptr);  // the handed-on signal ends us here
      ::_exit(3);
    });
    CHECK(WIFSIGNALED(status));
    CHECK(WTERMSIG(status) == signal_number);
    CHECK(names(dir) == std::vector<std::string>{"out"});  // committed whole, no staging
    CHECK(names(dir / "out") == std::vector<std::string>{"summary.json"});
    fs::remove_all(dir);
  }
}

TEST_CASE("concurrent commits into one target leave one complete result", "[io]") {
  const fs::path dir = fresh_temp_dir("concurrent");
  fs::create_directories(dir);
  constexpr int kRuns = 4;
  constexpr int kFiles = 20;
  std::vector<pid_t> children;
  for (int run = 0; run < kRuns; ++run) {
    const pid_t pid = ::fork();
    if (pid == 0) {
      try {
        AtomicOutputDirectory out(dir / "out");
        for (int file = 0; file < kFiles; ++file)
          out.write("f" + std::to_string(file) + ".csv", std::to_string(run));
        out.write("summary.json", std::to_string(run));
        out.commit();
      } catch (...) {
        ::_exit(1);
      }
      ::_exit(0);
    }
    children.push_back(pid);
  }
  for (const pid_t pid : children) {
    int status = 0;
    ::waitpid(pid, &status, 0);
    CHECK((WIFEXITED(status) && WEXITSTATUS(status) == 0));
  }
  CHECK(names(dir) == std::vector<std::string>{"out"});
  REQUIRE(entries(dir / "out") == kFiles + 1);
  const std::string winner = read_file(dir / "out" / "summary.json");
  for (int file = 0; file < kFiles; ++file)
    CHECK(read_file(dir / "out" / ("f" + std::to_string(file) + ".csv")) == winner);
  fs::remove_all(dir);
}
