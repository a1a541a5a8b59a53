#pragma once
/// @file
/// All-or-nothing output of a study's result files.

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace beamlqr::io {

/// Prefix of the hidden staging folders, `.beamlqr-staging-<pid>-<n>`, made beside a target.
inline constexpr const char* kStagingPrefix = ".beamlqr-staging-";

/// Builds a result folder `dir` as a whole: files are written and flushed (fsync) into a
/// hidden staging folder beside `dir` (same parent, so the same file system) and commit()
/// makes them visible with one rename, atomically replacing a previous result folder.
/// Readers, and concurrent runs into the same `dir`, see the old complete result or a new
/// complete one, never a mixture: the last commit wins. Destroyed before commit() (an
/// exception, a failed check), it removes the staging folder and any parent folder it created.
/// An existing `dir` must be empty or a previous result (it holds a regular summary.json);
/// anything else is refused by the constructor, before a study computes anything.
/// @code
///   AtomicOutputDirectory out(dir);         // throws OutputError if dir is unusable
///   out.write("summary.json", json_text);
///   out.commit();
/// @endcode
class AtomicOutputDirectory {
 public:
  /// Creates the parent of `dir` when missing and the staging folder beside `dir`, after
  /// removing staging folders of processes that no longer run (leftovers of a SIGKILL).
  /// @throws OutputError when `dir` is not usable as a result folder or cannot be written.
  explicit AtomicOutputDirectory(std::filesystem::path dir);
  ~AtomicOutputDirectory();
  AtomicOutputDirectory(const AtomicOutputDirectory&) = delete;
  AtomicOutputDirectory& operator=(const AtomicOutputDirectory&) = delete;

  /// Stages `contents` as file `name` (a plain file name: no '/', no NUL, not "." or "..",
  /// at most 255 bytes, not staged before) and flushes it to disk.
  /// @throws std::invalid_argument on a bad or repeated name; OutputError when writing fails.
  void write(const std::string& name, const std::string& contents);

  /// Makes the staged files the content of `dir` in one rename; a previous result folder is
  /// swapped out and removed. INT, TERM, HUP and QUIT are held back while it runs.
  /// @throws OutputError when the rename fails.
  void commit();

  [[nodiscard]] const std::filesystem::path& directory() const noexcept { return dir_; }

  struct SignalRegistration;  // the paths a signal handler removes (defined in the .cpp)

 private:
  void discard() noexcept;

  std::filesystem::path dir_;      // the target, absolute, symbolic links resolved
  std::filesystem::path staging_;  // beside dir_
  std::vector<std::string> staged_;
  std::vector<std::filesystem::path> created_;  // parent folders this object made, innermost first
  std::unique_ptr<SignalRegistration> registration_;
  bool committed_ = false;
};

/// Installs handlers for SIGINT, SIGTERM, SIGHUP and SIGQUIT (those not ignored) that remove
/// the staging folders of every live AtomicOutputDirectory, with async-signal-safe calls
/// only, then re-raise the signal with its default action, so the exit status shows it.
/// A signal that lands in another thread is handed on to the calling thread, so the
/// guarantee holds for the output folders this thread opens while other threads compute.
/// For programs (the beamlqr command line); a library user with handlers of its own skips it.
void remove_staging_on_signals();

}  // namespace beamlqr::io
