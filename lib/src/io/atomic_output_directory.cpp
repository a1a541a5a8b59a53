#include "beamlqr/io/atomic_output_directory.hpp"

#include <fcntl.h>
#include <pthread.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <system_error>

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
  const fs::file_status status = fs::symlink_status(dir_, ec);
  if (fs::exists(status)) {
    std::string problem;
    if (!fs::is_directory(status)) {
      problem = "exists and is not a folder";
    } else {
      const bool empty = fs::is_empty(dir_, ec);
      std::error_code summary_ec;
      if (ec)
        problem = "cannot be read: " + ec.message();
      else if (!empty && !fs::is_regular_file(fs::status(dir_ / "summary.json", summary_ec)))
        problem = "exists and is neither empty nor a result folder (no summary.json)";
    }
    if (!problem.empty()) {
      discard();
      throw OutputError("output directory '" + dir.string() + "' " + problem);
    }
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
  require(!name.empty() && name.find('/') == std::string::npos &&
              name.find('\0') == std::string::npos && name != "." && name != ".." &&
              name.size() <= kMaxNameBytes,
          "AtomicOutputDirectory::write: '" + name.substr(0, name.find('\0')) +
              "' is not a plain file name");
  for (const std::string& staged : staged_)
    require(staged != name, "AtomicOutputDirectory::write: '" + name + "' is written twice");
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
  if (const int error = sync_directory(staging_); error != 0)
    throw OutputError("cannot flush '" + staging_.string() + "': " + errno_text(error));
  const SignalBlock block;
  // A new target appears with rename(); an existing one (empty or a result, checked by the
  // constructor, or the result of a concurrent run) is swapped out in one step.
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
