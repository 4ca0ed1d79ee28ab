#pragma once
// Private: whether a path names an existing file, without throwing. std::filesystem::exists(path) throws
// a filesystem_error for a path it cannot even look up (a name too long, a component that is not a
// directory), and that error's message carries the raw path; the readers report such a path as missing.
#include <filesystem>
#include <system_error>

namespace creepkit::io::detail {

inline bool path_exists(const std::filesystem::path& path) {
  std::error_code ec;
  return std::filesystem::exists(path, ec) && !ec;
}

}  // namespace creepkit::io::detail
