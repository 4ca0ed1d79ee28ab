#pragma once
// Files for tests: scratch directories (one per test program, tag and process) and whole-file reads.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace creepkit::test {

/// TMPDIR/creepkit-test-TAG-PID, created if missing (kept between tests of one process).
inline std::filesystem::path scratch_dir(const std::string& tag) {
  const std::filesystem::path d =
      std::filesystem::temp_directory_path() / ("creepkit-test-" + tag + "-" + std::to_string(::getpid()));
  std::filesystem::create_directories(d);
  return d;
}

/// scratch_dir(tag)/name, emptied: removed with everything in it, then created again.
inline std::filesystem::path fresh_dir(const std::string& tag, const std::string& name) {
  const std::filesystem::path d = scratch_dir(tag) / name;
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

/// The whole file as a string ("" if it cannot be opened).
inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

#ifdef CREEPKIT_TEST_DATA_DIR
/// The committed N = 64 packing at P = 1e-3 (tests/data/packings/README.md) that dynamics tests start from.
inline const std::string kSmallPacking = std::string(CREEPKIT_TEST_DATA_DIR) + "/packings/oct_n64_p1e-3_s3.h5";
#endif

}  // namespace creepkit::test
