// The output contract of every subcommand (README, "Command line"): bad input is status 2
// with one line on stderr and the output folder exactly as before; results appear whole
// (one rename), replace a previous result whole (and nothing else: user files, a foreign or
// linked summary.json), survive signals and concurrent runs.
#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "cli/run_command.hpp"

namespace fs = std::filesystem;
using namespace beamlqr::test;

namespace {

constexpr const char* kStagingPrefix = ".beamlqr-staging-";

// The names in `dir` with their contents, sorted: the "exact folder contents" compared.
std::vector<std::string> listing(const fs::path& dir) {
  std::vector<std::string> entries;
  std::error_code ec;
  if (!fs::is_directory(fs::symlink_status(dir, ec))) return entries;
  for (const fs::directory_entry& entry : fs::directory_iterator(dir)) {
    std::string line = entry.path().filename().string();
    const fs::file_status status = entry.symlink_status();
    if (fs::is_regular_file(status)) line += " = " + slurp(entry.path());
    if (fs::is_directory(status)) line += "/";
    if (fs::is_symlink(status)) line += " -> " + fs::read_symlink(entry.path()).string();
    entries.push_back(line);
  }
  std::sort(entries.begin(), entries.end());
  return entries;
}

// A previous result folder, as beamlqr writes one: roots.csv and summary.json.
void make_result(const fs::path& dir) {
  const CommandResult result = run_beamlqr("roots --count 3 --out '" + dir.string() + "'");
  REQUIRE(result.status == 0);
}

nlohmann::json read_json(const fs::path& path) { return nlohmann::json::parse(slurp(path)); }

void write_text(const fs::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary | std::ios::trunc) << text;
}

struct BadInput {
  const char* arguments;
  const char* message;  // a part of the one stderr line
};

// Every case: exit status 2, one line containing the message, nothing on stdout, and the
// target's parent holding exactly what it held before (no new target, no staging folder).
void check_refused(const BadInput& c, const fs::path& parent, const fs::path& target) {
  CAPTURE(c.arguments);
  const std::vector<std::string> before = listing(parent);
  const std::vector<std::string> target_before = listing(target);
  const CommandResult result =
      run_beamlqr(std::string(c.arguments) + " --out '" + target.string() + "'");
  CHECK(result.status == 2);
  CHECK(line_count(result.err) == 1);
  CHECK_THAT(result.err, Catch::Contains(c.message));
  CHECK(result.out.empty());
  CHECK(listing(parent) == before);
  CHECK(listing(target) == target_before);
}

const std::vector<BadInput> kBadInputs = {
    // Decimal integers only: CLI11's own conversion reads 0x, 0b and leading-zero octal.
    {"roots --count 0x10", "not a decimal integer"},
    {"roots --count 0b11", "not a decimal integer"},
    {"roots --count ' 7'", "not a decimal integer"},
    {"roots --count +7", "not a decimal integer"},
    {"roots --count 99999999999", "out of range"},
    {"kernel --grid 0x20", "not a decimal integer"},
    {"fem --elements 1e2", "not a decimal integer"},
    {"lqr --samples 0x10", "not a decimal integer"},
    {"lqr --damping modal:-1", "damping model 'modal:-1'"},
    {"lqr --damping viscous", "unknown damping model 'viscous'"},
    {"locality --damping rayleigh:1", "takes 2 coefficient"},
    {"kernel --ntr 0x5", "not a decimal integer"},
    // Real options are decimal (or p/q) too: no hex floats, inf, nan or spaces.
    {"lqr --horizon 0x1p3", "lqr --horizon: '0x1p3' is not a number"},
    {"lqr --q 0x1p-3", "lqr --q: '0x1p-3' is not a number"},
    {"lqr --r nan", "lqr --r: 'nan' is not a number"},
    {"lqr --saturation inf", "lqr --saturation: 'inf' is not a number"},
    // A limit that overflows to infinity, or is not positive, is refused, never read as
    // "no saturated run".
    {"lqr --saturation 1e999", "lqr --saturation: '1e999' is not a number"},
    {"lqr --saturation 1e300/1e-300", "lqr --saturation: '1e300/1e-300' overflows"},
    {"lqr --saturation 1e-300/1e300", "lqr --saturation: '1e-300/1e300' underflows"},
    {"lqr --saturation nan", "lqr --saturation: 'nan' is not a number"},
    {"lqr --saturation 0", "lqr: --saturation must be a positive actuator limit"},
    {"lqr --saturation -1/2", "lqr: --saturation must be a positive actuator limit"},
    {"lqr --horizon 1e300/1e-300", "lqr --horizon: '1e300/1e-300' overflows"},
    {"lqr --horizon ' 2'", "is not a number"},
    {"lqr --horizon 1e400", "is not a number"},
    {"kernel --max-memory 0x1p3", "kernel --max-memory: '0x1p3' is not a number"},
    // No empty values.
    {"lqr --q ''", "empty value for --q"},
    {"lqr --r=", "empty value for --r"},
    {"kernel --x0 ''", "empty value for --x0"},
    // Options that do not apply to the chosen layout, controller or cost.
    {"lqr --layout nodal --actuators 1.5", "--actuators"},
    {"lqr --layout nodal --actuators 1/2", "--actuators"},
    {"lqr --cost l2 --q 0.1", "--q"},
    {"lqr --controller collocated", "it needs --layout point, not --layout nodal"},
    // --normalization sets the modes of the paper's cost: given with a field cost, even as
    // its default value, it is a mistake.
    {"lqr --cost l2 --normalization mass", "--normalization does not apply to --cost l2"},
    {"lqr --cost energy --normalization mass", "--normalization does not apply to --cost energy"},
    {"lqr --cost l2 --normalization unit-max", "--normalization does not apply to --cost l2"},
    // Integer lists are decimal integers too, read by the one list parser.
    {"locality --half-widths 1e1", "locality --half-widths: '1e1' is not a decimal integer"},
    {"locality --half-widths 0,2.0", "locality --half-widths: '2.0' is not a decimal integer"},
    {"locality --half-widths 1/2", "locality --half-widths: '1/2' is not a decimal integer"},
    {"locality --half-widths 0x2", "locality --half-widths: '0x2' is not a decimal integer"},
    {"locality --half-widths -1", "locality --half-widths: '-1' is not an integer in [0, "},
    {"locality --half-widths 0,,1", "locality --half-widths: '' is not a decimal integer"},
    {"locality --elements 1e2", "locality --elements: '1e2' is not a decimal integer"},
    {"kernel --ntr 5,1e1", "kernel --ntr: '1e1' is not a decimal integer"},
    {"fem --convergence 4,8.0", "fem --convergence: '8.0' is not a decimal integer"},
    {"convergence --elements 10,2e1", "convergence --elements: '2e1' is not a decimal integer"},
    // File names derived from values: two x0 that name one profile file.
    {"kernel --ntr 5 --grid 11 --x0 0.1,1/10", "given twice"},
    {"kernel --ntr 5 --grid 11 --x0 0.1,0.1", "given twice"},
    // Resource limits, refused before allocating.
    {"kernel --grid 50000 --ntr $(seq -s, 1000)", "GiB of memory"},
    {"lqr --elements 400 --samples 100000", "GiB of memory"},
    {"kernel --grid 2001 --max-memory 0", "--max-memory"},
    // Every command estimates its memory from its options and names the estimate.
    {"fem --elements 16777216", "fem: needs an estimated"},
    {"fem --elements 100000", "fem: needs an estimated"},
    {"fem --elements 2000 --max-memory 0.1", "fem: needs an estimated"},
    {"fem --convergence 5,2000 --max-memory 0.1", "fem: needs an estimated"},
    {"fem --elements 3000", "outside 1..2000"},  // within memory, beyond the dense solver
    {"fem --max-memory -1", "--max-memory"},
    {"roots --count 10000000 --max-memory 0.5", "roots: needs an estimated"},
    {"roots --count 3 --max-memory 0", "--max-memory"},
    {"locality --elements 400 --max-memory 0.1", "locality: needs an estimated"},
    {"locality --elements 50,400 --cases paper/nodal --max-memory 0.1",
     "locality: needs an estimated"},
    {"locality --max-memory abc", "--max-memory"},
    {"lqr --elements 400 --max-memory 0.1", "lqr: needs an estimated"},
    {"kernel --grid 100001 --ntr 100 --max-memory 0.1", "kernel: needs an estimated"},
    {"convergence --width-grid 100000001", "on 100000001 grid points of a 320-element mesh"},
    // Every command estimates its time too and refuses a run above --max-time (one hour by
    // default) with the estimate, before computing.
    {"lqr --elements 1000 --max-memory 8 --max-time 600", "lqr: estimated to take about"},
    {"lqr --layout point --saturation 0.01 --elements 400", "lqr: estimated to take about"},
    {"locality --elements 400,500", "locality: estimated to take about"},
    {"kernel --ntr $(seq -s, 5 5 5000) --grid 2001 --max-time 60",
     "kernel: estimated to take about"},
    {"fem --convergence 1000,2000 --max-time 60", "fem: estimated to take about"},
    {"roots --count 1000000 --max-time 1", "above the limit of 1 s (--max-time SECONDS raises it)"},
    {"convergence --max-time 10", "convergence: estimated to take about"},
    {"lqr --max-time 0", "--max-time"},
    {"locality --max-time -1", "--max-time"},
    {"kernel --max-time 1h", "--max-time"},
};

}  // namespace

TEST_CASE("bad input: status 2, one line, the folder as before", "[cli][contract]") {
  const fs::path parent = fresh_temp_dir("contract-bad");
  fs::create_directories(parent);
  for (const BadInput& c : kBadInputs) check_refused(c, parent, parent / "new");
  // The same into an existing result, which must stay exactly as it was.
  make_result(parent / "old");
  for (const BadInput& c : kBadInputs) check_refused(c, parent, parent / "old");
  fs::remove_all(parent);
}

TEST_CASE("every summary records the run's estimates and lists the run's files",
          "[cli][contract]") {
  for (const std::string args :
       {"roots --count 3", "kernel --ntr 5 --grid 11 --x0 1/2",
        "fem --elements 8 --convergence 4,8 --convergence-modes 2",
        "lqr --elements 4 --horizon 0.01 --samples 11",
        "locality --elements 4 --cases paper/nodal --half-widths 0",
        "convergence --elements 4,8 --x0 1/3 --costs l2 --ntr 20 --control-weights 1 "
        "--width-elements 8 --width-grid 101"}) {
    CAPTURE(args);
    const SuccessfulRun run("estimate", args);
    const nlohmann::json& estimate = run.summary.at("estimate");
    CHECK(estimate.at("seconds").get<double>() > 0.0);
    CHECK(estimate.at("memory_bytes").get<double>() > 0.0);
    // The marker lists exactly the files of the folder.
    CHECK(run.summary.at("beamlqr").at("format").is_number_integer());
    std::vector<std::string> listed = run.summary.at("beamlqr").at("files");
    std::vector<std::string> present;
    for (const fs::directory_entry& entry : fs::directory_iterator(run.dir))
      present.push_back(entry.path().filename().string());
    std::sort(listed.begin(), listed.end());
    std::sort(present.begin(), present.end());
    CHECK(listed == present);
  }
}

TEST_CASE("a target that is not a result folder is refused before computing", "[cli][contract]") {
  const fs::path parent = fresh_temp_dir("contract-target");
  fs::create_directories(parent / "user");
  std::ofstream(parent / "user" / "notes.txt") << "mine";
  fs::create_directories(parent / "odd" / "summary.json");
  std::ofstream(parent / "file") << "not a folder";
  fs::create_symlink("loop", parent / "loop");
  check_refused({"roots --count 3", "it has no summary.json"}, parent, parent / "user");
  check_refused({"roots --count 3", "its summary.json is a folder"}, parent, parent / "odd");
  check_refused({"roots --count 3", "not a folder"}, parent, parent / "file");
  check_refused({"roots --count 3", "output directory"}, parent, parent / "loop" / "x");
  check_refused({"roots --count 3", "output directory"}, parent, parent / (std::string(300, 'n')));
  fs::remove_all(parent);
}

namespace {

// A previous result (make_result) changed into a folder that --out must not replace.
struct ChangedResult {
  const char* what;
  void (*change)(const fs::path& dir);
  const char* message;  // a part of the one stderr line
};

const std::vector<ChangedResult> kChangedResults = {
    {"the user's notes beside a result",
     [](const fs::path& dir) { write_text(dir / "notes.txt", "mine"); },
     "it holds 'notes.txt', which its summary.json does not list"},
    {"summary.json a link to a result's summary, the user's notes beside it",
     [](const fs::path& dir) {
       fs::rename(dir / "summary.json", dir.parent_path() / "kept.json");
       fs::create_symlink("../kept.json", dir / "summary.json");
       write_text(dir / "notes.txt", "mine");
     },
     "its summary.json is a symbolic link"},
    {"a summary of another program",
     [](const fs::path& dir) { write_text(dir / "summary.json", "{\"study\": \"old\"}\n"); },
     "its summary.json has no \"beamlqr\" marker"},
    {"a summary without the marker",
     [](const fs::path& dir) {
       nlohmann::json summary = read_json(dir / "summary.json");
       summary.erase("beamlqr");
       write_text(dir / "summary.json", summary.dump(2));
     },
     "its summary.json has no \"beamlqr\" marker"},
    {"a marker of a later format",
     [](const fs::path& dir) {
       nlohmann::json summary = read_json(dir / "summary.json");
       summary["beamlqr"]["format"] = summary["beamlqr"]["format"].get<int>() + 1;
       write_text(dir / "summary.json", summary.dump(2));
     },
     "its summary.json is of beamlqr result format"},
    {"a summary that is not JSON",
     [](const fs::path& dir) {
       const std::string text = slurp(dir / "summary.json");
       write_text(dir / "summary.json", text.substr(0, text.size() / 2));
     },
     "its summary.json is not valid JSON"},
    {"a file the marker does not list",
     [](const fs::path& dir) {
       nlohmann::json summary = read_json(dir / "summary.json");
       summary["beamlqr"]["files"] = {"summary.json"};
       write_text(dir / "summary.json", summary.dump(2));
     },
     "it holds 'roots.csv', which its summary.json does not list"},
    {"a subfolder",
     [](const fs::path& dir) {
       fs::create_directories(dir / "data");
       write_text(dir / "data" / "mine.csv", "mine");
     },
     "it holds a folder 'data'"},
    {"a summary above the read bound",
     [](const fs::path& dir) {
       fs::resize_file(dir / "summary.json", std::uintmax_t{64} * 1024 * 1024 + 1);
     },
     "its summary.json is larger than 64 MiB"},
};

}  // namespace

TEST_CASE("a changed result is refused, naming the reason, and left as it is", "[cli][contract]") {
  const fs::path parent = fresh_temp_dir("contract-changed");
  for (const ChangedResult& c : kChangedResults) {
    CAPTURE(c.what);
    fs::remove_all(parent);
    make_result(parent / "out");
    c.change(parent / "out");
    check_refused({"roots --count 5", c.message}, parent, parent / "out");
  }
  // One check serves every subcommand, before it computes.
  fs::remove_all(parent);
  make_result(parent / "out");
  kChangedResults.front().change(parent / "out");
  for (const char* run :
       {"kernel --ntr 5 --grid 11 --x0 1/2", "fem --elements 8 --convergence 4,8",
        "lqr --elements 4 --horizon 0.01 --samples 11",
        "locality --elements 4 --cases paper/nodal --half-widths 0",
        "convergence --elements 4,8 --x0 1/3 --costs l2 --ntr 20 --control-weights 1 "
        "--width-elements 8 --width-grid 101",
        "law --lambdas 1,3 --costs l2 --damping none --initial-states equal-amplitude"})
    check_refused({run, kChangedResults.front().message}, parent, parent / "out");
  fs::remove_all(parent);
}

TEST_CASE("an empty folder, a result, part of one or a link to one is replaced",
          "[cli][contract]") {
  const fs::path parent = fresh_temp_dir("contract-replaceable");
  const auto files = [](const fs::path& dir) {
    std::vector<std::string> names;
    for (const fs::directory_entry& entry : fs::directory_iterator(dir))
      names.push_back(entry.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
  };
  const std::vector<std::string> roots_files{"roots.csv", "summary.json"};
  fs::create_directories(parent / "empty");
  REQUIRE(run_beamlqr("roots --count 4 --out '" + (parent / "empty").string() + "'").status == 0);
  CHECK(files(parent / "empty") == roots_files);
  // A result whose user removed a file: what is left is the run's own.
  make_result(parent / "partial");
  fs::remove(parent / "partial" / "roots.csv");
  REQUIRE(run_beamlqr("roots --count 4 --out '" + (parent / "partial").string() + "'").status == 0);
  CHECK(files(parent / "partial") == roots_files);
  // Another subcommand's result is replaced whole.
  REQUIRE(
      run_beamlqr("kernel --ntr 5 --grid 11 --x0 1/2 --out '" + (parent / "other").string() + "'")
          .status == 0);
  REQUIRE(run_beamlqr("roots --count 4 --out '" + (parent / "other").string() + "'").status == 0);
  CHECK(files(parent / "other") == roots_files);
  // A link to a result: the folder it names is replaced, the link stays.
  make_result(parent / "real");
  fs::create_symlink("real", parent / "link");
  REQUIRE(run_beamlqr("roots --count 4 --out '" + (parent / "link").string() + "'").status == 0);
  CHECK(fs::is_symlink(fs::symlink_status(parent / "link")));
  CHECK(read_json(parent / "real" / "summary.json")["count"] == 4);
  fs::remove_all(parent);
}

TEST_CASE("integers are decimal: a leading zero is not octal", "[cli][contract]") {
  for (const char* count : {"010", "08"}) {
    CAPTURE(count);
    const CommandResult result = run_beamlqr(std::string("roots --count ") + count);
    CHECK(result.status == 0);
    CHECK(line_count(result.out) == 1 + std::stoi(count));
  }
}

TEST_CASE("real options are read as decimals or fractions p/q", "[cli][contract]") {
  const fs::path dir = fresh_temp_dir("contract-real");
  const CommandResult result =
      run_beamlqr("lqr --elements 3 --samples 2 --horizon 1/8 --q 1e-2 --max-memory 1/2 --out '" +
                  dir.string() + "'");
  REQUIRE(result.status == 0);
  const nlohmann::json summary = nlohmann::json::parse(slurp(dir / "summary.json"));
  CHECK(summary["horizon_s"].get<double>() == 0.125);
  CHECK(summary["q"].get<double>() == 0.01);
  fs::remove_all(dir);
}

TEST_CASE("lost standard output is an error", "[cli][contract]") {
  const CommandResult result = run_beamlqr("roots --count 3", "/dev/full");
  CHECK(result.status == 2);
  CHECK(line_count(result.err) == 1);
  CHECK_THAT(result.err, Catch::Contains("standard output"));
}

TEST_CASE("a new result replaces the previous one as a whole", "[cli][contract]") {
  const fs::path parent = fresh_temp_dir("contract-replace");
  fs::create_directories(parent);
  const fs::path target = parent / "fem";
  const std::string common =
      "fem --elements 8 --convergence 4,8 --convergence-modes 2 --out '" + target.string() + "'";
  REQUIRE(run_beamlqr(common).status == 0);
  CHECK(fs::exists(target / "mac.csv"));
  REQUIRE(run_beamlqr(common + " --bc clamped-free").status == 0);
  CHECK_FALSE(fs::exists(target / "mac.csv"));  // the first run's file is gone
  CHECK_THAT(slurp(target / "summary.json"), Catch::Contains("clamped-free"));
  CHECK(listing(parent) == std::vector<std::string>{"fem/"});
  fs::remove_all(parent);
}

TEST_CASE("concurrent runs into one folder leave one complete result", "[cli][contract]") {
  const fs::path parent = fresh_temp_dir("contract-concurrent");
  fs::create_directories(parent);
  const fs::path target = parent / "kernel";
  // Each run writes its own profile file names: a mixture would show as extra files.
  std::vector<std::thread> runs;
  std::vector<int> statuses(6, -1);
  for (std::size_t i = 0; i < statuses.size(); ++i)
    runs.emplace_back([&, i] {
      statuses[i] = run_beamlqr("kernel --ntr 5 --grid 11 --x0 0." + std::to_string(i + 1) +
                                " --out '" + target.string() + "'")
                        .status;
    });
  for (std::thread& run : runs) run.join();
  for (const int status : statuses) CHECK(status == 0);
  CHECK(listing(parent).size() == 1);
  const nlohmann::json summary = nlohmann::json::parse(slurp(target / "summary.json"));
  REQUIRE(summary["profile_files"].size() == 1);
  std::vector<std::string> expected{"metrics.csv", summary["profile_files"][0], "summary.json"};
  std::sort(expected.begin(), expected.end());
  std::vector<std::string> files;
  for (const fs::directory_entry& entry : fs::directory_iterator(target))
    files.push_back(entry.path().filename().string());
  std::sort(files.begin(), files.end());
  CHECK(files == expected);
  fs::remove_all(parent);
}

namespace {

// Starts `beamlqr <args>` with its output discarded; returns its pid.
pid_t start_beamlqr(const std::vector<std::string>& args) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    std::vector<char*> argv{const_cast<char*>(BEAMLQR_CLI_PATH)};
    for (const std::string& arg : args) argv.push_back(const_cast<char*>(arg.c_str()));
    argv.push_back(nullptr);
    const rlimit no_core{0, 0};  // SIGQUIT's default action would dump core
    ::setrlimit(RLIMIT_CORE, &no_core);
    // Default dispositions, whatever the test runner ignores (SIGHUP under nohup).
    for (const int signal_number : {SIGINT, SIGTERM, SIGHUP, SIGQUIT})
      ::signal(signal_number, SIG_DFL);
    const int null = ::open("/dev/null", O_RDWR);
    ::dup2(null, 1);
    ::dup2(null, 2);
    ::execv(BEAMLQR_CLI_PATH, argv.data());
    ::_exit(127);
  }
  return pid;
}

// Waits (at most a minute) until `parent` holds a staging folder; whether it appeared.
bool wait_for_staging(const fs::path& parent) {
  for (int i = 0; i < 6000; ++i) {
    for (const fs::directory_entry& entry : fs::directory_iterator(parent))
      if (entry.path().filename().string().rfind(kStagingPrefix, 0) == 0) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return false;
}

}  // namespace

TEST_CASE("a signal during a run leaves nothing behind", "[cli][contract][signal]") {
  const fs::path parent = fresh_temp_dir("contract-signal");
  for (const int signal_number : {SIGINT, SIGTERM, SIGHUP, SIGQUIT}) {
    CAPTURE(signal_number);
    fs::create_directories(parent);
    make_result(parent / "out");
    const std::vector<std::string> before = listing(parent / "out");
    // The saturated GSL run is slow: the signal arrives while it computes.
    const pid_t pid = start_beamlqr(
        {"lqr", "--layout", "point", "--saturation", "0.01", "--out", (parent / "out").string()});
    REQUIRE(wait_for_staging(parent));
    ::kill(pid, signal_number);
    int status = 0;
    ::waitpid(pid, &status, 0);
    CHECK(WIFSIGNALED(status));
    CHECK(WTERMSIG(status) == signal_number);
    CHECK(listing(parent) == std::vector<std::string>{"out/"});
    CHECK(listing(parent / "out") == before);
    fs::remove_all(parent);
  }
}

TEST_CASE("the leftovers of a SIGKILL are recognisable and cleaned by the next run",
          "[cli][contract][signal]") {
  const fs::path parent = fresh_temp_dir("contract-kill");
  fs::create_directories(parent);
  const pid_t pid = start_beamlqr(
      {"lqr", "--layout", "point", "--saturation", "0.01", "--out", (parent / "out").string()});
  REQUIRE(wait_for_staging(parent));
  ::kill(pid, SIGKILL);
  ::waitpid(pid, nullptr, 0);
  const std::vector<std::string> left = listing(parent);
  REQUIRE(left.size() == 1);
  CHECK(left.front().rfind(kStagingPrefix + std::to_string(pid) + "-", 0) == 0);
  REQUIRE(run_beamlqr("roots --count 3 --out '" + (parent / "out").string() + "'").status == 0);
  CHECK(listing(parent) == std::vector<std::string>{"out/"});
  fs::remove_all(parent);
}
