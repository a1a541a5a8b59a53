#pragma once
/// @file
/// All-or-nothing output of a study's result files.

#include <filesystem>
#include <string>
#include <vector>

namespace beamlqr::io {

/// Stages result files in a hidden folder inside `dir` and renames them into place on
/// commit(). If the object is destroyed before commit() (an exception, a failed check),
/// the staged files are removed, and so is `dir` if this object created it: a failed run
/// leaves nothing behind.
/// @code
///   AtomicOutputDirectory out(dir);         // throws OutputError if dir is unwritable
///   out.write("summary.json", json_text);
///   out.commit();
/// @endcode
class AtomicOutputDirectory {
 public:
  /// Creates `dir` (and parents) when missing and a staging folder inside it.
  /// @throws OutputError when `dir` cannot be created or written.
  explicit AtomicOutputDirectory(std::filesystem::path dir);
  ~AtomicOutputDirectory();
  AtomicOutputDirectory(const AtomicOutputDirectory&) = delete;
  AtomicOutputDirectory& operator=(const AtomicOutputDirectory&) = delete;

  /// Stages `contents` as file `name` (a plain file name, no directory part).
  /// @throws std::invalid_argument on a bad name; OutputError when writing fails.
  void write(const std::string& name, const std::string& contents);

  /// Renames every staged file into `dir`, replacing files of the same name.
  /// @throws OutputError when a rename fails.
  void commit();

  [[nodiscard]] const std::filesystem::path& directory() const noexcept { return dir_; }

 private:
  void discard() noexcept;

  std::filesystem::path dir_;
  std::filesystem::path staging_;
  std::vector<std::string> staged_;
  std::filesystem::path created_root_;  // outermost folder this object created, if any
  bool committed_ = false;
};

}  // namespace beamlqr::io
