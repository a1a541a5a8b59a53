#include "beamlqr/io/atomic_output_directory.hpp"

#include <fcntl.h>
#include <pthread.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <nlohmann/json.hpp>
#include <set>
#include <stdexcept>
#include <string_view>
#include <system_error>
#include <utility>

#include "beamlqr/core/error.hpp"

namespace beamlqr::io {
namespace fs = std::filesystem;

// What the signal handler removes for one live object: the staged files (a list that only
// grows, published node by node), then the staging folder and the parents the object made.
struct AtomicOutputDirectory::SignalRegistration {
  struct File {
    std::string path;
    File* next = nullptr;
  };
  std::string staging;
  std::vector<std::string> created;
  std::atomic<File*> files{nullptr};

  ~SignalRegistration() {
    for (File* file = files.load(); file != nullptr;) {
      File* next = file->next;
      delete file;
      file = next;
    }
  }
};

namespace {

using Registration = AtomicOutputDirectory::SignalRegistration;

constexpr std::size_t kMaxNameBytes = 255;  // NAME_MAX of Linux file systems
constexpr int kMaxJsonDepth = 512;          // far deeper than any summary; bounds the parse
constexpr int kCleanupSignals[] = {SIGINT, SIGTERM, SIGHUP, SIGQUIT};

// Live objects the handler sees; more than a handful at once would be a misuse.
std::array<std::atomic<Registration*>, 16> g_registrations{};

// The thread that installed the handlers. A process-directed signal may land in any thread
// (a BLAS worker, say) that does not hold it back; it is handed on to this one, where the
// critical sections below are atomic with respect to the handler.
pthread_t g_signal_thread;

extern "C" void remove_staging_and_reraise(int signal_number) {
  if (!::pthread_equal(::pthread_self(), g_signal_thread)) {
    ::pthread_kill(g_signal_thread, signal_number);  // pending there until it unblocks
    return;
  }
  for (std::atomic<Registration*>& slot : g_registrations) {
    const Registration* registration = slot.load();
    if (registration == nullptr) continue;
    for (const Registration::File* file = registration->files.load(); file != nullptr;
         file = file->next)
      ::unlink(file->path.c_str());
    ::rmdir(registration->staging.c_str());
    for (const std::string& dir : registration->created) ::rmdir(dir.c_str());
  }
  struct sigaction default_action {};
  default_action.sa_handler = SIG_DFL;
  sigemptyset(&default_action.sa_mask);
  ::sigaction(signal_number, &default_action, nullptr);
  ::raise(signal_number);  // delivered, with its default action, when the handler returns
}

void publish(Registration* registration) {
  for (std::atomic<Registration*>& slot : g_registrations) {
    Registration* expected = nullptr;
    if (slot.compare_exchange_strong(expected, registration)) return;
  }
  throw OutputError("AtomicOutputDirectory: more than " + std::to_string(g_registrations.size()) +
                    " output folders open at once");
}

void withdraw(const Registration* registration) noexcept {
  for (std::atomic<Registration*>& slot : g_registrations)
    if (slot.load() == registration) slot.store(nullptr);
}

// Holds the cleanup signals back in this thread for its lifetime (a commit is not undone).
// With the handler of remove_staging_on_signals(), that holds them back in the process.
class SignalBlock {
 public:
  SignalBlock() noexcept {
    sigset_t set;
    sigemptyset(&set);
    for (const int signal_number : kCleanupSignals) sigaddset(&set, signal_number);
    ::pthread_sigmask(SIG_BLOCK, &set, &previous_);
  }
  ~SignalBlock() { ::pthread_sigmask(SIG_SETMASK, &previous_, nullptr); }
  SignalBlock(const SignalBlock&) = delete;
  SignalBlock& operator=(const SignalBlock&) = delete;

 private:
  sigset_t previous_;
};

std::string errno_text(int error) { return std::generic_category().message(error); }

// Whether `text` is well-formed UTF-8 (RFC 3629), which nlohmann's serializer checks.
bool is_utf8(const std::string& text) {
  try {
    static_cast<void>(nlohmann::json(text).dump());
    return true;
  } catch (const nlohmann::json::type_error&) {
    return false;
  }
}

// `<prefix><pid>-<n>`: the pid of the process that made it, or 0 if the name is not one.
pid_t staging_owner(const std::string& name) {
  const std::string prefix = kStagingPrefix;
  if (name.compare(0, prefix.size(), prefix) != 0) return 0;
  pid_t pid = 0;
  std::size_t i = prefix.size();
  for (; i < name.size() && name[i] >= '0' && name[i] <= '9' && pid < 100'000'000; ++i)
    pid = pid * 10 + (name[i] - '0');
  return i < name.size() && name[i] == '-' ? pid : 0;
}

// Staging folders beside the target whose process is gone (killed by SIGKILL, a crash).
void remove_stale_staging(const fs::path& parent) {
  std::error_code ec;
  for (fs::directory_iterator it(parent, ec), end; !ec && it != end; it.increment(ec)) {
    const pid_t pid = staging_owner(it->path().filename().string());
    if (pid <= 0 || pid == ::getpid()) continue;
    if (::kill(pid, 0) == -1 && errno == ESRCH) {
      std::error_code ignored;
      fs::remove_all(it->path(), ignored);
    }
  }
}

// The target as one absolute path without "." or "..", symbolic links resolved.
fs::path resolve_target(const fs::path& dir) {
  if (dir.empty()) throw OutputError("output directory: empty path");
  std::error_code ec;
  fs::path path = fs::absolute(dir, ec);
  if (!ec) path = fs::weakly_canonical(path, ec);
  if (ec) throw OutputError("output directory '" + dir.string() + "': " + ec.message());
  if (!path.has_filename()) path = path.parent_path();
  if (path == path.root_path() || path.filename() == "..")
    throw OutputError("output directory '" + dir.string() + "' cannot be a result folder");
  return path;
}

void write_all(int fd, const std::string& contents, const fs::path& path) {
  const char* data = contents.data();
  std::size_t left = contents.size();
  while (left > 0) {
    const ssize_t written = ::write(fd, data, left);
    if (written < 0 && errno == EINTR) continue;
    if (written <= 0) {
      const int error = written < 0 ? errno : ENOSPC;
      ::close(fd);
      throw OutputError("cannot write '" + path.string() + "': " + errno_text(error));
    }
    data += written;
    left -= static_cast<std::size_t>(written);
  }
}

// `<prefix><pid>-<n>`, n counting up in this process.
std::string next_staging_name() {
  static std::atomic<unsigned> counter{0};
  return kStagingPrefix + std::to_string(::getpid()) + "-" + std::to_string(counter++);
}

// fsync of a folder, so that the names in it (new files, a rename) are on disk too.
int sync_directory(const fs::path& dir) noexcept {
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return errno;
  const int result = ::fsync(fd) == 0 ? 0 : errno;
  ::close(fd);
  return result;
}

// A summary text, parsed (parse_summary).
struct SummaryScan {
  bool object = false;    // the text is a JSON object
  bool empty = true;      // without members
  int markers = 0;        // top-level members named kResultMarkerKey
  std::string repeated;   // a name given twice in one object (JSON-quoted), or empty
  nlohmann::json marker;  // the value of the last marker; of the rest, nothing is kept
};

// Why a text is not one JSON value: what() is the reason, with line and column.
class JsonSyntaxError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Parses `text` as one strict JSON value (RFC 8259: nlohmann's parser refuses comments,
// trailing commas, NaN, invalid UTF-8) at most kMaxJsonDepth levels deep. The parser keeps
// the last of equal names, so names are tracked per object to find a repeated one.
// @throws JsonSyntaxError where `text` is not one JSON value.
SummaryScan parse_summary(std::string_view text) {
  using nlohmann::json;
  SummaryScan scan;
  // names[d]: those of the object opened last at depth d. Objects left out of the document
  // report no end, so each start clears its depth instead.
  std::vector<std::set<std::string>> names;
  bool in_marker = false;  // within the value of a top-level kResultMarkerKey
  const json::parser_callback_t track = [&](int depth, json::parse_event_t event, json& parsed) {
    switch (event) {
      case json::parse_event_t::object_start:
        names.resize(static_cast<std::size_t>(depth) + 1);
        names.back().clear();
        [[fallthrough]];
      case json::parse_event_t::array_start:
        if (depth >= kMaxJsonDepth)
          throw JsonSyntaxError("nested deeper than " + std::to_string(kMaxJsonDepth) + " levels");
        break;
      case json::parse_event_t::key: {
        const auto& name = parsed.get_ref<const std::string&>();
        if (depth == 1) {
          scan.empty = false;
          in_marker = name == kResultMarkerKey;
          if (in_marker) {
            ++scan.markers;  // counted, not a repeated name
            return true;
          }
        }
        if (!names[static_cast<std::size_t>(depth) - 1].insert(name).second &&
            scan.repeated.empty())
          scan.repeated = parsed.dump();
        break;
      }
      default:
        break;
    }
    return depth != 1 || in_marker;  // keeps the top-level value and the marker only
  };
  json document;
  try {
    document = json::parse(text.begin(), text.end(), track, /*allow_exceptions=*/true,
                           /*ignore_comments=*/false);
  } catch (const json::exception& error) {  // out_of_range: a number beyond double
    const std::string what = error.what();  // "[json.exception.parse_error.101] parse error..."
    const std::size_t tag = what.find("] ");
    std::string reason = tag == std::string::npos ? what : what.substr(tag + 2);
    // The text last read is quoted raw: dropped when it is not UTF-8, as a message must be.
    if (!is_utf8(reason)) reason.erase(std::min(reason.find("; last read:"), reason.size()));
    throw JsonSyntaxError(reason);
  }
  scan.object = document.is_object();
  if (scan.object && scan.markers > 0) scan.marker = std::move(document[kResultMarkerKey]);
  return scan;
}

// What is wrong with a marker's value (empty if nothing): it must be {"format":
// kResultFormat, "files": [names, summary.json among them]}, no other member.
std::string marker_problem(const nlohmann::json& marker, std::vector<std::string>& files) {
  const std::string malformed = std::string("its summary.json's \"") + kResultMarkerKey +
                                "\" member is not {\"format\": " + std::to_string(kResultFormat) +
                                ", \"files\": [..., \"" + kSummaryFile + "\"]}";
  if (!marker.is_object()) return malformed;
  const auto format = marker.find("format");
  const bool integer = format != marker.end() && format->is_number_integer();
  if (integer && *format != kResultFormat)
    return "its summary.json is of beamlqr result format " + format->dump() + ", not format " +
           std::to_string(kResultFormat);
  const auto list = marker.find("files");
  if (!integer || marker.size() != 2 || list == marker.end() || !list->is_array()) return malformed;
  files.clear();
  for (const nlohmann::json& name : *list) {
    if (!name.is_string()) return malformed;
    files.push_back(name.get<std::string>());
  }
  if (std::find(files.begin(), files.end(), kSummaryFile) == files.end()) return malformed;
  return {};
}

// Reads the regular file `path` (not through a link, at most kMaxSummaryBytes) into
// `text`; what kept it from doing so, or empty.
std::string read_summary_text(const fs::path& path, std::string& text) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_NOFOLLOW | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    const int error = errno;
    return "its summary.json cannot be read: " + errno_text(error);
  }
  const std::string too_large =
      "its summary.json is larger than " + std::to_string(kMaxSummaryBytes >> 20) + " MiB";
  struct stat info {};
  std::string problem;
  if (::fstat(fd, &info) != 0 || !S_ISREG(info.st_mode)) {
    problem = "its summary.json is not a regular file";
  } else if (static_cast<std::uintmax_t>(info.st_size) > kMaxSummaryBytes) {
    problem = too_large;
  } else {
    text.reserve(static_cast<std::size_t>(info.st_size));
    std::vector<char> chunk(std::size_t{1} << 16);
    while (problem.empty()) {  // to the end, which may have moved since fstat
      const ssize_t got = ::read(fd, chunk.data(), chunk.size());
      if (got < 0 && errno == EINTR) continue;
      if (got < 0) problem = "its summary.json cannot be read: " + errno_text(errno);
      if (got <= 0) break;
      text.append(chunk.data(), static_cast<std::size_t>(got));
      if (text.size() > kMaxSummaryBytes) problem = too_large;
    }
  }
  ::close(fd);
  return problem;
}

const char* type_name(fs::file_type type) {
  switch (type) {
    case fs::file_type::directory:
      return "a folder";
    case fs::file_type::symlink:
      return "a symbolic link";
    default:
      return "not a regular file";
  }
}

// Why the existing `dir` (symbolic links resolved) may not be replaced by a result, as the
// end of a sentence starting with the folder's name; empty if it may be (class comment).
std::string replace_problem(const fs::path& dir) {
  std::error_code ec;
  const fs::file_status status = fs::symlink_status(dir, ec);
  if (status.type() == fs::file_type::not_found) return {};
  if (ec) return "cannot be read: " + ec.message();
  if (!fs::is_directory(status)) return "exists and is not a folder";
  std::vector<std::pair<std::string, fs::file_type>> entries;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const fs::file_type type = it->symlink_status(ec).type();
    if (!ec) entries.emplace_back(it->path().filename().string(), type);
  }
  if (ec) return "cannot be read: " + ec.message();
  if (entries.empty()) return {};

  const std::string refused = "is neither empty nor a beamlqr result folder: ";
  const auto summary = std::find_if(entries.begin(), entries.end(),
                                    [](const auto& e) { return e.first == kSummaryFile; });
  if (summary == entries.end()) return refused + "it has no summary.json";
  if (summary->second != fs::file_type::regular)
    return refused + "its summary.json is " + type_name(summary->second);
  std::string text;
  if (std::string problem = read_summary_text(dir / kSummaryFile, text); !problem.empty())
    return refused + problem;
  SummaryScan scan;
  try {
    scan = parse_summary(text);
  } catch (const JsonSyntaxError& error) {
    return refused + "its summary.json is not valid JSON (" + error.what() + ")";
  }
  if (scan.markers == 0)
    return refused + "its summary.json has no \"" + kResultMarkerKey +
           "\" marker (written by another program, or by a beamlqr older than the marker)";
  if (scan.markers > 1)
    return refused + "its summary.json has " + std::to_string(scan.markers) + " \"" +
           kResultMarkerKey + "\" members";
  if (!scan.repeated.empty())
    return refused + "its summary.json has the name " + scan.repeated + " twice in one object";
  std::vector<std::string> files;
  if (std::string problem = marker_problem(scan.marker, files); !problem.empty())
    return refused + problem;
  for (const auto& [name, type] : entries) {
    if (type == fs::file_type::directory) return refused + "it holds a folder '" + name + "'";
    if (std::find(files.begin(), files.end(), name) == files.end())
      return refused + "it holds '" + name + "', which its summary.json does not list";
    if (type != fs::file_type::regular)
      return refused + "its '" + name + "' is " + type_name(type) + ", not a file a run wrote";
  }
  return {};
}

}  // namespace

AtomicOutputDirectory::AtomicOutputDirectory(fs::path dir) : dir_(resolve_target(dir)) {
  // A signal before the folders made here are registered would leave them behind.
  const SignalBlock block;
  const fs::path parent = dir_.parent_path();
  std::error_code ec;
  for (fs::path p = parent; !fs::exists(p, ec) && !ec; p = p.parent_path()) {
    created_.push_back(p);
    if (p == p.parent_path()) break;
  }
  fs::create_directories(parent, ec);
  std::error_code is_directory_ec;
  if (ec || !fs::is_directory(parent, is_directory_ec)) {
    discard();
    throw OutputError("cannot create output directory '" + dir.string() + "'" +
                      (ec ? ": " + ec.message() : ": '" + parent.string() + "' is not a folder"));
  }
  if (const std::string problem = replace_problem(dir_); !problem.empty()) {
    discard();
    throw OutputError("output directory '" + dir.string() + "' " + problem);
  }
  remove_stale_staging(parent);

  registration_ = std::make_unique<SignalRegistration>();
  for (const fs::path& created : created_) registration_->created.push_back(created.string());
  while (true) {
    staging_ = parent / next_staging_name();
    registration_->staging = staging_.string();
    if (::mkdir(staging_.c_str(), 0777) == 0) break;
    const int error = errno;
    if (error == EEXIST) continue;
    staging_.clear();
    discard();
    throw OutputError("output directory '" + dir.string() + "': cannot create a folder in '" +
                      parent.string() + "': " + errno_text(error));
  }
  try {
    publish(registration_.get());
  } catch (...) {
    discard();
    throw;
  }
}

AtomicOutputDirectory::~AtomicOutputDirectory() {
  if (!committed_) discard();
}

void AtomicOutputDirectory::write(const std::string& name, const std::string& contents) {
  require(name != kSummaryFile, std::string("AtomicOutputDirectory::write: ") + kSummaryFile +
                                    " is written by write_summary, which marks the result");
  stage(name, contents);
}

void AtomicOutputDirectory::write_summary(const std::string& json_object) {
  const std::string what = "AtomicOutputDirectory::write_summary: ";
  require(!summary_written_, what + kSummaryFile + " is written twice");
  SummaryScan scan;
  try {
    scan = parse_summary(json_object);
  } catch (const JsonSyntaxError& error) {
    throw std::invalid_argument(what + "the summary is not valid JSON (" + error.what() + ")");
  }
  require(scan.object, what + "the summary is not a JSON object");
  require(scan.markers == 0, what + "the summary has a member \"" + kResultMarkerKey +
                                 "\" of its own, the name of the result marker");
  // A later run's check would refuse it.
  require(scan.repeated.empty(),
          what + "the summary has the name " + scan.repeated + " twice in one object");
  // The marker as the first member, in the layout of a two-space indented dump (one level
  // deeper than its own); the caller's text is kept as it is.
  std::vector<std::string> files = staged_;
  files.push_back(kSummaryFile);
  const nlohmann::ordered_json value = {{"format", kResultFormat}, {"files", files}};
  std::string marker = "\n  " + nlohmann::json(kResultMarkerKey).dump() + ": " + value.dump(2);
  for (std::size_t line = marker.find('\n', 1); line != std::string::npos;
       line = marker.find('\n', line + 1))
    marker.insert(line + 1, "  ");
  // The text is an object: its first '{' (after white space, or a byte order mark, which
  // the parser skips) is its own.
  const std::size_t body = json_object.find('{') + 1;
  stage(kSummaryFile, json_object.substr(0, body) + marker + (scan.empty ? "\n" : ",") +
                          json_object.substr(body));
  summary_written_ = true;
}

void AtomicOutputDirectory::stage(const std::string& name, const std::string& contents) {
  require(!name.empty() && name.find('/') == std::string::npos &&
              name.find('\0') == std::string::npos && name != "." && name != ".." &&
              name.size() <= kMaxNameBytes && is_utf8(name),
          "AtomicOutputDirectory::write: '" + name.substr(0, name.find('\0')) +
              "' is not a plain file name");
  for (const std::string& staged : staged_)
    require(staged != name, "AtomicOutputDirectory::write: '" + name + "' is written twice");
  require(!summary_written_, "AtomicOutputDirectory::write: '" + name + "' is written after " +
                                 kSummaryFile + ", whose marker lists the folder's files");
  if (committed_) throw OutputError("AtomicOutputDirectory::write: already committed");
  const fs::path target = staging_ / name;
  // Registered before the file exists, so a signal never leaves it behind.
  auto* file = new SignalRegistration::File{target.string(), registration_->files.load()};
  registration_->files.store(file);
  staged_.push_back(name);

  const int fd = ::open(target.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
  if (fd < 0) {
    const int error = errno;
    throw OutputError("cannot create '" + target.string() + "': " + errno_text(error));
  }
  write_all(fd, contents, target);
  const int sync_error = ::fsync(fd) == 0 ? 0 : errno;
  const int close_error = ::close(fd) == 0 ? 0 : errno;
  if (sync_error != 0 || close_error != 0)
    throw OutputError("cannot write '" + target.string() +
                      "': " + errno_text(sync_error != 0 ? sync_error : close_error));
}

void AtomicOutputDirectory::commit() {
  if (committed_) return;
  // The constructor's check, again: a run may take hours, and the user may have put files
  // into the folder meanwhile.
  if (const std::string problem = replace_problem(dir_); !problem.empty())
    throw OutputError("output directory '" + dir_.string() + "' " + problem +
                      " (it changed during the run; left as it is)");
  if (const int error = sync_directory(staging_); error != 0)
    throw OutputError("cannot flush '" + staging_.string() + "': " + errno_text(error));
  const SignalBlock block;
  // A new target appears with rename(); an existing one (empty or a result, checked above,
  // or the result of a concurrent run) is swapped out in one step.
  bool swapped = false;
  for (int attempt = 0;; ++attempt) {
    if (::rename(staging_.c_str(), dir_.c_str()) == 0) break;
    int error = errno;
    if (error == ENOTEMPTY || error == EEXIST) {
      if (::renameat2(AT_FDCWD, staging_.c_str(), AT_FDCWD, dir_.c_str(), RENAME_EXCHANGE) == 0) {
        swapped = true;
        break;
      }
      error = errno;
      if (error == ENOENT && attempt < 8) continue;  // a concurrent run moved it meanwhile
      if (error == EINVAL && attempt < 8) {
        // No atomic exchange on this file system: the old result goes aside under a staging
        // name (removed below, or by a later run), then the new one is renamed in.
        const fs::path aside = dir_.parent_path() / next_staging_name();
        if (::rename(dir_.c_str(), aside.c_str()) == 0) {
          std::error_code ignored;
          if (::rename(staging_.c_str(), dir_.c_str()) == 0) {
            fs::remove_all(aside, ignored);
            break;
          }
          error = errno;
          ::rename(aside.c_str(), dir_.c_str());  // put the old result back
        } else {
          error = errno;
          if (error == ENOENT) continue;
        }
      }
    }
    throw OutputError("cannot move the result into '" + dir_.string() + "': " + errno_text(error));
  }
  committed_ = true;
  withdraw(registration_.get());
  // After a swap the staging path holds the previous result.
  std::error_code ec;
  if (swapped) fs::remove_all(staging_, ec);
  sync_directory(dir_.parent_path());  // best effort: the rename is done and visible
}

void AtomicOutputDirectory::discard() noexcept {
  const SignalBlock block;
  if (registration_) withdraw(registration_.get());
  std::error_code ec;
  if (!staging_.empty()) fs::remove_all(staging_, ec);
  // Parents this object created, innermost first, and only while they are empty.
  for (const fs::path& created : created_)
    if (!fs::remove(created, ec) || ec) break;
}

void remove_staging_on_signals() {
  g_signal_thread = ::pthread_self();
  for (const int signal_number : kCleanupSignals) {
    struct sigaction previous {};
    if (::sigaction(signal_number, nullptr, &previous) != 0) continue;
    if (previous.sa_handler == SIG_IGN) continue;  // e.g. SIGHUP under nohup
    struct sigaction action {};
    action.sa_handler = remove_staging_and_reraise;
    sigemptyset(&action.sa_mask);
    for (const int blocked : kCleanupSignals) sigaddset(&action.sa_mask, blocked);
    ::sigaction(signal_number, &action, nullptr);
  }
}

}  // namespace beamlqr::io
