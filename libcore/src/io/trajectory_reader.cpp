#include "creepkit/io/trajectory_reader.hpp"
#include "path_exists.hpp"

#include "h5_detail.hpp"
#include "reader_factories.hpp"

#include "creepkit/core/excerpt.hpp"

#include <cmath>
#include <stdexcept>

namespace creepkit::io {

TrajectoryFormat parse_trajectory_format(std::string_view name) {
  if (name == "auto") return TrajectoryFormat::kAuto;
  if (name == "h5md") return TrajectoryFormat::kH5md;
  if (name == "lammps") return TrajectoryFormat::kLammps;
  throw std::invalid_argument("trajectory format '" + core::excerpt(name) + "' unknown; allowed: auto, h5md, lammps");
}

std::unique_ptr<TrajectoryReader> open_trajectory(const std::filesystem::path& path, TrajectoryFormat format,
                                                  const ReaderOptions& options) {
  if (!(options.length_scale > 0) || !std::isfinite(options.length_scale))
    throw std::invalid_argument(path.string() + ": length_scale = " + std::to_string(options.length_scale) +
                                ", must be finite and > 0");
  if (!(options.time_per_step >= 0) || !std::isfinite(options.time_per_step))
    throw std::invalid_argument(path.string() + ": time_per_step = " + std::to_string(options.time_per_step) +
                                ", must be finite and >= 0 (0 = use the file's times)");
  if (!detail::path_exists(path)) throw std::runtime_error(path.string() + ": no such file");
  if (format == TrajectoryFormat::kAuto)
    format = detail::has_hdf5_signature(path) ? TrajectoryFormat::kH5md : TrajectoryFormat::kLammps;
  if (format == TrajectoryFormat::kH5md) return detail::open_h5md(path, options);
  return detail::open_lammps_dump(path, options);
}

}  // namespace creepkit::io
