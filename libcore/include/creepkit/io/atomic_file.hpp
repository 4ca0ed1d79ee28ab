#pragma once
// Result files are never half-written: write to a temporary name in the same directory, then rename.
#include <filesystem>
#include <string>

namespace creepkit::io {

/// Owns a temporary path beside `target` ("<target>.tmp-<pid>"). commit() renames it onto the target
/// (atomic on POSIX within one file system); the destructor removes the temporary if commit() was not
/// called, so a failed run leaves the previous result (or nothing) in place.
class AtomicFile {
 public:
  explicit AtomicFile(std::filesystem::path target);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  /// Where to write now.
  const std::filesystem::path& temp_path() const { return temp_; }
  const std::filesystem::path& target() const { return target_; }
  /// Rename the temporary onto the target. Throws std::runtime_error naming both paths on failure.
  void commit();

 private:
  std::filesystem::path target_;
  std::filesystem::path temp_;
  bool committed_ = false;
};

}  // namespace creepkit::io
