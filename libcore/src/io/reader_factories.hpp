#pragma once
// Private: the concrete TrajectoryReader factories behind open_trajectory().
#include "creepkit/io/trajectory_reader.hpp"

namespace creepkit::io::detail {

std::unique_ptr<TrajectoryReader> open_h5md(const std::filesystem::path& path, const ReaderOptions& options);
std::unique_ptr<TrajectoryReader> open_lammps_dump(const std::filesystem::path& path, const ReaderOptions& options);

}  // namespace creepkit::io::detail
