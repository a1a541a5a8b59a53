#pragma once
/// @file
/// All-or-nothing output of a study's result files.

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace beamlqr::io {

/// Prefix of the hidden staging folders, `.beamlqr-staging-<pid>-<n>`, made beside a target.
inline constexpr const char* kStagingPrefix = ".beamlqr-staging-";

/// The file of a result folder that marks it as one (AtomicOutputDirectory::write_summary).
inline constexpr const char* kSummaryFile = "summary.json";
/// Top-level member of summary.json holding the marker, {"format": N, "files": [...]}.
inline constexpr const char* kResultMarkerKey = "beamlqr";
/// Version of the marker's layout that this library writes and replaces; a folder marked
/// with another is refused, since its rules are not known here.
inline constexpr int kResultFormat = 1;
/// Largest summary.json read when deciding whether a folder may be replaced (64 MiB).
inline constexpr std::uintmax_t kMaxSummaryBytes = std::uintmax_t{64} << 20;

/// Builds a result folder `dir` as a whole: files are written and flushed (fsync) into a
/// hidden staging folder beside `dir` (same parent, so the same file system) and commit()
/// makes them visible with one rename, atomically replacing a previous result folder.
/// Readers, and concurrent runs into the same `dir`, see the old complete result or a new
/// complete one, never a mixture: the last commit wins. Destroyed before commit() (an
/// exception, a failed check), it removes the staging folder and any parent folder it created.
///
/// What may be replaced: a missing `dir`, an empty folder, or a previous result, which is a
/// folder (a symbolic link to one is followed: the folder it names is checked and replaced,
/// the link kept) holding a regular summary.json (not a link) of at most kMaxSummaryBytes
/// that is valid JSON with the marker written by write_summary, of format kResultFormat,
/// and otherwise only regular files that the marker lists. Anything else - user files
/// beside a result, a linked or foreign or unreadable summary.json, subfolders - is refused
/// with an OutputError naming the reason, by the constructor (before a study computes
/// anything) and again by commit() (the folder may have changed meanwhile); it is left as is.
/// @code
///   AtomicOutputDirectory out(dir);         // throws OutputError if dir is unusable
///   out.write("a.csv", csv_text);
///   out.write_summary(json_object_text);    // summary.json, marked, listing a.csv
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

  /// Stages `contents` as file `name` (a plain file name: valid UTF-8, no '/', no NUL, not
  /// "." or "..", at most 255 bytes, not kSummaryFile, not staged before) and flushes it.
  /// @throws std::invalid_argument on a bad or repeated name, or after write_summary();
  ///         OutputError when writing fails.
  void write(const std::string& name, const std::string& contents);

  /// Stages `json_object`, the text of a JSON object, as summary.json with the marker that
  /// lets a later run replace this folder inserted as its first member:
  /// "beamlqr": {"format": kResultFormat, "files": [each staged file, then summary.json]}.
  /// The last file staged: the marker lists the folder's content.
  /// @throws std::invalid_argument when `json_object` is not a JSON object (RFC 8259, at
  ///         most 512 levels deep, no name twice in one object), has a "beamlqr" member of
  ///         its own, or summary.json is staged already; OutputError when writing fails.
  void write_summary(const std::string& json_object);

  /// Makes the staged files the content of `dir` in one rename; a previous result folder is
  /// swapped out and removed. INT, TERM, HUP and QUIT are held back while it runs.
  /// @throws OutputError when `dir` is no longer one that may be replaced (checked again
  ///         here) or the rename fails.
  void commit();

  [[nodiscard]] const std::filesystem::path& directory() const noexcept { return dir_; }

  struct SignalRegistration;  // the paths a signal handler removes (defined in the .cpp)

 private:
  void stage(const std::string& name, const std::string& contents);
  void discard() noexcept;

  std::filesystem::path dir_;        // the target, absolute, symbolic links resolved
  std::filesystem::path staging_;    // beside dir_
  std::vector<std::string> staged_;  // in the order written
  bool summary_written_ = false;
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
