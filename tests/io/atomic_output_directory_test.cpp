#include "beamlqr/io/atomic_output_directory.hpp"

#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <catch2/catch.hpp>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <functional>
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

// A previous result, written as a run writes one: a.csv, b.csv and the marked summary.json.
void make_result(const fs::path& dir, const std::string& tag) {
  AtomicOutputDirectory out(dir);
  out.write("a.csv", tag + " a");
  out.write("b.csv", tag + " b");
  out.write_summary("{\n  \"study\": \"" + tag + "\"\n}\n");
  out.commit();
}

// The entries of `dir` with what they hold, sorted: regular files with their contents,
// links with their targets, folders with their entries (FIFOs are not opened).
std::vector<std::string> snapshot(const fs::path& dir) {
  std::vector<std::string> result;
  for (const fs::directory_entry& entry : fs::directory_iterator(dir)) {
    const fs::file_status status = entry.symlink_status();
    std::string line = entry.path().filename().string();
    if (fs::is_regular_file(status)) line += " = " + read_file(entry.path());
    if (fs::is_symlink(status)) line += " -> " + fs::read_symlink(entry.path()).string();
    if (fs::is_directory(status))
      for (const std::string& inner : snapshot(entry.path())) line += " / " + inner;
    result.push_back(line);
  }
  std::sort(result.begin(), result.end());
  return result;
}

void write_text(const fs::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary | std::ios::trunc) << text;
}

// `text` with its one occurrence of `from` replaced by `to`.
std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  REQUIRE(at != std::string::npos);
  REQUIRE(text.find(from, at + 1) == std::string::npos);
  return text.replace(at, from.size(), to);
}

// The summary.json of `dir` with `from` replaced by `to`.
void edit_summary(const fs::path& dir, const std::string& from, const std::string& to) {
  write_text(dir / "summary.json", replaced(read_file(dir / "summary.json"), from, to));
}

const std::string kFormatMember = "\"format\": " + std::to_string(beamlqr::io::kResultFormat);

// The parser's bound on nesting, the top-level object included (atomic_output_directory.cpp).
constexpr int kMaxDepth = 512;

// `depth` arrays nested in one another.
std::string nested_arrays(int depth) {
  return std::string(static_cast<std::size_t>(depth), '[') +
         std::string(static_cast<std::size_t>(depth), ']');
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
    out.write_summary("{}\n");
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
  const std::vector<std::string> before = snapshot(dir / "old");
  {
    AtomicOutputDirectory out(dir / "old");
    out.write("a.csv", "partial");
    out.write_summary("{}");
  }
  CHECK(snapshot(dir / "old") == before);
  CHECK(entries(dir) == 1);
  fs::remove_all(dir);
}

TEST_CASE("a commit replaces a previous result as a whole", "[io]") {
  const fs::path dir = fresh_temp_dir("replace");
  make_result(dir / "out", "old");
  {
    AtomicOutputDirectory out(dir / "out");
    out.write_summary("{\"run\": \"new\"}");
    out.commit();
  }
  CHECK(names(dir / "out") == std::vector<std::string>{"summary.json"});
  CHECK_THAT(read_file(dir / "out" / "summary.json"), Catch::Contains("\"run\": \"new\""));
  CHECK(names(dir) == std::vector<std::string>{"out"});

  fs::create_directories(dir / "empty");
  {
    AtomicOutputDirectory out(dir / "empty");
    out.write_summary("{}");
    out.commit();
  }
  CHECK(names(dir / "empty") == std::vector<std::string>{"summary.json"});
  fs::remove_all(dir);
}

TEST_CASE("write_summary marks the result with every file of the run", "[io]") {
  const fs::path dir = fresh_temp_dir("marker");
  {
    AtomicOutputDirectory out(dir / "out");
    out.write("b.csv", "1");
    out.write("a \"quoted\" name.csv", "2");
    out.write_summary("{\n  \"study\": \"x\",\n  \"values\": [1, 2]\n}\n");
    out.commit();
  }
  const std::string text = read_file(dir / "out" / "summary.json");
  // The marker first, as the member "beamlqr": {"format": N, "files": [...]}, the files in
  // the order written and summary.json last; the caller's members follow unchanged.
  const std::size_t marker = text.find(std::string("\"") + beamlqr::io::kResultMarkerKey + "\": {");
  const std::size_t format = text.find(kFormatMember);
  const std::size_t first = text.find("\"b.csv\"");
  const std::size_t second = text.find("\"a \\\"quoted\\\" name.csv\"");
  const std::size_t summary = text.find("\"summary.json\"");
  const std::size_t body = text.find("\"study\": \"x\",\n  \"values\": [1, 2]\n}\n");
  CHECK(text.find('{') == 0);
  CHECK(marker < format);
  CHECK(format < first);
  CHECK(first < second);
  CHECK(second < summary);
  CHECK(summary < body);
  CHECK(body != std::string::npos);
  // What it marks may be replaced; the same folder with one more file may not.
  CHECK_NOTHROW(AtomicOutputDirectory(dir / "out"));
  write_text(dir / "out" / "notes.txt", "mine");
  CHECK_THROWS_AS(AtomicOutputDirectory(dir / "out"), beamlqr::OutputError);
  fs::remove_all(dir);
}

TEST_CASE("write_summary refuses a summary that would not mark the folder", "[io]") {
  const fs::path dir = fresh_temp_dir("marker-bad");
  {
    AtomicOutputDirectory out(dir / "out");
    for (const std::string& bad :
         {std::string("[1, 2]"), std::string("3"), std::string("\"text\""), std::string("{"),
          std::string("{\"a\": }"), std::string("{} {}"), std::string("{\"a\": NaN}"),
          std::string("{\"a\": 1,}"), std::string("{'a': 1}"), std::string(""),
          std::string("{\"beamlqr\": {}}"), std::string("{\"a\": 1, \"beamlqr\": 2}"),
          std::string("{\"a\": 1, \"a\": 2}"), std::string("{\"a\": [{\"b\": 1, \"b\": 2}]}"),
          "{\"a\": " + nested_arrays(kMaxDepth) + "}"}) {
      CAPTURE(bad);
      CHECK_THROWS_AS(out.write_summary(bad), std::invalid_argument);
    }
    CHECK_THROWS_WITH(out.write_summary("{\"a\": 1, \"a\": 2}"),
                      Catch::Contains("the name \"a\" twice in one object"));
    CHECK_THROWS_WITH(out.write_summary("{\"a\": NaN}"),
                      Catch::Contains("not valid JSON") && Catch::Contains("line 1, column 7"));
    // The parser quotes what it read last: not when that is not UTF-8, as a message must be.
    CHECK_THROWS_WITH(out.write_summary("{\"a\": \"\xff\"}"),
                      Catch::Contains("ill-formed UTF-8 byte") && !Catch::Contains("\xff"));
    CHECK_THROWS_WITH(out.write("summary.json", "{}"), Catch::Contains("write_summary"));
    CHECK_THROWS_AS(out.write("\xff.csv", "1"), std::invalid_argument);  // not UTF-8
    out.write("a.csv", "1");
    out.write_summary("{}");
    CHECK_THROWS_WITH(out.write("b.csv", "2"), Catch::Contains("after summary.json"));
    CHECK_THROWS_WITH(out.write_summary("{}"), Catch::Contains("twice"));
    out.commit();
  }
  CHECK(names(dir / "out") == std::vector<std::string>{"a.csv", "summary.json"});
  fs::remove_all(dir);
}

namespace {

// A previous result (make_result) changed into a folder that must not be replaced.
struct RefusedFolder {
  const char* what;
  std::function<void(const fs::path&)> change;
  const char* reason;  // a part of the OutputError's message
};

std::vector<RefusedFolder> refused_folders() {
  using beamlqr::io::kMaxSummaryBytes;
  const std::string marker = std::string("\"") + beamlqr::io::kResultMarkerKey + "\": {";
  const auto summary_of = [](const std::string& text) {
    return [text](const fs::path& dir) { write_text(dir / "summary.json", text); };
  };
  const auto edited = [](std::string from, std::string to) {
    return [from, to](const fs::path& dir) { edit_summary(dir, from, to); };
  };
  return {
      {"a user file beside a result",
       [](const fs::path& dir) { write_text(dir / "notes.txt", "mine"); },
       "it holds 'notes.txt', which its summary.json does not list"},
      {"summary.json a link to a result's summary, and a user file",
       [](const fs::path& dir) {
         fs::create_directories(dir.parent_path() / "kept");
         fs::rename(dir / "summary.json", dir.parent_path() / "kept" / "summary.json");
         fs::create_symlink("../kept/summary.json", dir / "summary.json");
         write_text(dir / "notes.txt", "mine");
       },
       "its summary.json is a symbolic link"},
      {"summary.json a link to a result's summary",
       [](const fs::path& dir) {
         fs::create_directories(dir.parent_path() / "kept");
         fs::rename(dir / "summary.json", dir.parent_path() / "kept" / "summary.json");
         fs::create_symlink("../kept/summary.json", dir / "summary.json");
       },
       "its summary.json is a symbolic link"},
      {"summary.json a folder",
       [](const fs::path& dir) {
         fs::remove(dir / "summary.json");
         fs::create_directories(dir / "summary.json");
         write_text(dir / "summary.json" / "keep.txt", "mine");
       },
       "its summary.json is a folder"},
      {"summary.json a FIFO",
       [](const fs::path& dir) {
         fs::remove(dir / "summary.json");
         REQUIRE(::mkfifo((dir / "summary.json").c_str(), 0600) == 0);
       },
       "its summary.json is not a regular file"},
      {"no summary.json", [](const fs::path& dir) { fs::remove(dir / "summary.json"); },
       "it has no summary.json"},
      {"a subfolder", [](const fs::path& dir) { fs::create_directories(dir / "sub"); },
       "it holds a folder 'sub'"},
      {"a listed file replaced by a folder",
       [](const fs::path& dir) {
         fs::remove(dir / "a.csv");
         fs::create_directories(dir / "a.csv");
         write_text(dir / "a.csv" / "keep.txt", "mine");
       },
       "it holds a folder 'a.csv'"},
      {"a listed file replaced by a link",
       [](const fs::path& dir) {
         fs::remove(dir / "a.csv");
         fs::create_symlink("b.csv", dir / "a.csv");
       },
       "its 'a.csv' is a symbolic link"},
      {"a summary of another program", summary_of("{\"study\": \"old\"}\n"),
       "its summary.json has no \"beamlqr\" marker"},
      {"a summary that is an array", summary_of("[1, 2]"),
       "its summary.json has no \"beamlqr\" marker"},
      {"an empty summary", summary_of(""), "its summary.json is not valid JSON"},
      {"a truncated summary",
       [](const fs::path& dir) {
         const std::string text = read_file(dir / "summary.json");
         write_text(dir / "summary.json", text.substr(0, text.size() / 2));
       },
       "its summary.json is not valid JSON"},
      {"text after the summary", edited("\n}\n", "\n}\n{}"), "expected end of input"},
      {"a trailing comma", edited("\n}\n", ",\n}\n"), "its summary.json is not valid JSON"},
      {"a NaN", edited("\"old\"", "NaN"), "its summary.json is not valid JSON"},
      {"a comment", edited("\n}\n", "\n} // done\n"), "its summary.json is not valid JSON"},
      {"a control character in a string", edited("\"old\"", "\"o\tld\""),
       "control character U+0009 (HT) must be escaped"},
      {"a byte that is not UTF-8", edited("\"old\"", "\"o\xffld\""), "ill-formed UTF-8 byte"},
      {"an overlong UTF-8 form", edited("\"old\"", "\"o\xc0\xafld\""), "ill-formed UTF-8 byte"},
      {"a surrogate in UTF-8", edited("\"old\"", "\"o\xed\xa0\x80ld\""), "ill-formed UTF-8 byte"},
      {"an unpaired surrogate", edited("\"old\"", "\"o\\ud800ld\""),
       "surrogate U+D800..U+DBFF must be followed by U+DC00..U+DFFF"},
      {"a bad escape", edited("\"old\"", "\"o\\qld\""), "forbidden character after backslash"},
      {"a bad number", edited("\"old\"", "01"), "its summary.json is not valid JSON"},
      {"a number beyond double", edited("\"old\"", "1e400"), "number overflow"},
      {"nesting without bound", edited("\"old\"", std::string(100000, '[')), "nested deeper"},
      {"nesting one level too deep", edited("\"old\"", nested_arrays(kMaxDepth)),
       "nested deeper than 512 levels"},
      {"a name twice in one object", edited("\"study\"", "\"study\": 1, \"study\""),
       "has the name \"study\" twice in one object"},
      {"a name twice in a nested object",
       edited("\"old\"", "[{\"a\": 1, \"b\": {\"a\": 2, \"a\": 3}}]"),
       "has the name \"a\" twice in one object"},
      {"a marker member twice", edited(kFormatMember, kFormatMember + ", " + kFormatMember),
       "has the name \"format\" twice in one object"},
      {"a marker of another format",
       edited(kFormatMember, "\"format\": " + std::to_string(beamlqr::io::kResultFormat + 1)),
       "result format"},
      {"a format that is a string",
       edited(kFormatMember, "\"format\": \"" + std::to_string(beamlqr::io::kResultFormat) + "\""),
       "member is not {\"format\""},
      {"a format that is not an integer", edited(kFormatMember, kFormatMember + ".0"),
       "member is not {\"format\""},
      {"files that are not a list", edited("\"files\": [", "\"files\": {\"x\": ["),
       "its summary.json is not valid JSON"},
      {"files that are not names", edited("\"a.csv\",", "\"a.csv\", 3,"),
       "member is not {\"format\""},
      {"a marker without summary.json", edited("\"summary.json\"", "\"other.json\""),
       "member is not {\"format\""},
      {"a marker with another member", edited(kFormatMember, kFormatMember + ", \"x\": 1"),
       "member is not {\"format\""},
      {"a marker that is not an object",
       [marker](const fs::path& dir) {
         edit_summary(dir, marker, marker.substr(0, marker.size() - 1) + "1, \"old_marker\": {");
       },
       "member is not {\"format\""},
      {"two markers",
       [](const fs::path& dir) {
         edit_summary(dir, "\"study\"",
                      std::string("\"") + beamlqr::io::kResultMarkerKey + "\": 1, \"study\"");
       },
       "has 2 \"beamlqr\" members"},
      {"a summary larger than the bound, not read",
       [](const fs::path& dir) { fs::resize_file(dir / "summary.json", kMaxSummaryBytes + 1); },
       "its summary.json is larger than 64 MiB"},
  };
}

}  // namespace

TEST_CASE("a changed result is refused, by name, and left as it is", "[io]") {
  const fs::path dir = fresh_temp_dir("refused");
  for (const RefusedFolder& c : refused_folders()) {
    CAPTURE(c.what);
    fs::remove_all(dir);
    make_result(dir / "out", "old");
    c.change(dir / "out");
    const std::vector<std::string> before = snapshot(dir);
    CHECK_THROWS_WITH(AtomicOutputDirectory(dir / "out"),
                      Catch::Contains(c.reason) &&
                          Catch::Contains("is neither empty nor a beamlqr result folder"));
    CHECK(snapshot(dir) == before);  // nothing written, no staging folder left
  }
  fs::remove_all(dir);
}

TEST_CASE("commit checks the target again, as it may have changed during the run", "[io]") {
  const fs::path dir = fresh_temp_dir("refused-commit");
  for (const RefusedFolder& c : refused_folders()) {
    CAPTURE(c.what);
    fs::remove_all(dir);
    make_result(dir / "out", "old");
    std::vector<std::string> before;
    {
      AtomicOutputDirectory out(dir / "out");
      out.write("a.csv", "new");
      out.write_summary("{}");
      c.change(dir / "out");  // while the study computes
      before = snapshot(dir / "out");
      CHECK_THROWS_WITH(out.commit(),
                        Catch::Contains(c.reason) && Catch::Contains("changed during the run"));
    }
    CHECK(snapshot(dir / "out") == before);
    for (const std::string& name : names(dir))  // the staging folder is gone
      CHECK(name.rfind(beamlqr::io::kStagingPrefix, 0) == std::string::npos);
  }
  fs::remove_all(dir);
}

TEST_CASE("nothing, an empty folder, a result or a link to one may be replaced", "[io]") {
  const fs::path dir = fresh_temp_dir("replaceable");
  const auto replace = [](const fs::path& target) {
    AtomicOutputDirectory out(target);
    out.write("new.csv", "new");
    out.write_summary("{}");
    out.commit();
  };
  // A result some of whose files the user removed: what is left is the run's own.
  make_result(dir / "partial", "old");
  fs::remove(dir / "partial" / "a.csv");
  replace(dir / "partial");
  CHECK(names(dir / "partial") == std::vector<std::string>{"new.csv", "summary.json"});
  // Names in the marker are read as JSON strings: escapes are decoded.
  make_result(dir / "escaped", "old");
  edit_summary(dir / "escaped", "\"a.csv\"", "\"\\u0061.csv\"");
  replace(dir / "escaped");
  CHECK(names(dir / "escaped") == std::vector<std::string>{"new.csv", "summary.json"});
  // Equal names in different objects are no repetition; nesting up to the bound is read.
  make_result(dir / "nested", "old");
  edit_summary(dir / "nested", "\"old\"",
               "[{\"a\": 1}, {\"a\": 2}], \"a\": {\"a\": {\"a\": 1}}, \"deep\": " +
                   nested_arrays(kMaxDepth - 1));
  replace(dir / "nested");
  CHECK(names(dir / "nested") == std::vector<std::string>{"new.csv", "summary.json"});
  // The bound is inclusive: a summary of exactly kMaxSummaryBytes is read (trailing spaces).
  make_result(dir / "large", "old");
  const std::string text = read_file(dir / "large" / "summary.json");
  write_text(dir / "large" / "summary.json",
             text + std::string(beamlqr::io::kMaxSummaryBytes - text.size(), ' '));
  replace(dir / "large");
  CHECK(names(dir / "large") == std::vector<std::string>{"new.csv", "summary.json"});
  // A link to a result: the folder it names is checked and replaced, the link stays.
  make_result(dir / "real", "old");
  fs::create_symlink("real", dir / "link");
  replace(dir / "link");
  CHECK(fs::is_symlink(fs::symlink_status(dir / "link")));
  CHECK(names(dir / "real") == std::vector<std::string>{"new.csv", "summary.json"});
  // A link to a folder that is not a result is refused like the folder.
  write_text(dir / "real" / "notes.txt", "mine");
  CHECK_THROWS_WITH(AtomicOutputDirectory(dir / "link"), Catch::Contains("notes.txt"));
  fs::remove_all(dir);
}

TEST_CASE("a folder that is not a result is refused before anything is written", "[io]") {
  const fs::path dir = fresh_temp_dir("refuse");
  fs::create_directories(dir / "user");
  std::ofstream(dir / "user" / "keep.txt") << "user file";
  fs::create_directories(dir / "odd" / "summary.json");  // a folder of that name
  std::ofstream(dir / "odd" / "keep.txt") << "user file";
  CHECK_THROWS_WITH(AtomicOutputDirectory(dir / "user"), Catch::Contains("has no summary.json"));
  CHECK_THROWS_WITH(AtomicOutputDirectory(dir / "odd"), Catch::Contains("is a folder"));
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
    out.write_summary("{}");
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
      out.write("a.csv", std::string(1 << 20, 'x'));
      out.write_summary("{}");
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
      out.write_summary("{}");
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
        out.write_summary("{\"run\": " + std::to_string(run) + "}");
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
  const std::string summary = read_file(dir / "out" / "summary.json");
  const std::size_t at = summary.find("\"run\": ");
  REQUIRE(at != std::string::npos);
  const std::string winner = summary.substr(at + 7, 1);  // kRuns < 10: one digit
  for (int file = 0; file < kFiles; ++file)
    CHECK(read_file(dir / "out" / ("f" + std::to_string(file) + ".csv")) == winner);
  fs::remove_all(dir);
}
