#pragma once
// One HDF5 dataset of doubles, flattened, for tests that check files written by the apps.
#include "creepkit/io/result_file.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace creepkit::test {

inline std::vector<double> dataset(const std::filesystem::path& file, const std::string& name) {
  return io::read_double_dataset(file, name).data;
}

}  // namespace creepkit::test
