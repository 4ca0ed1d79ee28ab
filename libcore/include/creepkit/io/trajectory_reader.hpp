#pragma once
// creepkit::io::TrajectoryReader — streaming, random-access reading of stored trajectories into
// core::Frame, whatever engine wrote them (docs/file-format.md):
//   * creepkit H5MD files (the simulation frame is restored: h bitwise, positions to ≤ 1e-15 relative);
//   * any H5MD 1.1 file with one group under /particles (e.g. MDAnalysis's writer): frames come in the
//     file's own frame (box/edges rows = box vectors), kind 0, no contacts;
//   * LAMMPS text dumps (`dump custom`), orthogonal or triclinic; positions relative to the box origin
//     (xlo, ylo, zlo), so lattice coordinates s = h⁻¹ r are LAMMPS's xs ys zs.
// Memory is O(N) per frame: read_frame(k) reads only frame k (LAMMPS dumps are indexed once by byte
// offset at open). Frames come with grains sorted by ascending id. Positions stored without image
// counters get them from consecutive stored frames (unwrapped_by_minimum_image()), so that every frame,
// read in any order, has consistent unwrapped coordinates.
//
// Units: whatever the file holds, times ReaderOptions::length_scale for lengths; time from the file
// (H5MD position/time, LAMMPS ITEM: TIME) or, when ReaderOptions::time_per_step is set, step × it.
// Errors: std::runtime_error with one line "<file>: <dataset or line N>: <problem>".
#include "creepkit/core/frame.hpp"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace creepkit::io {

enum class TrajectoryFormat { kAuto, kH5md, kLammps };

/// "auto" | "h5md" | "lammps" → format; throws std::invalid_argument listing the allowed names.
TrajectoryFormat parse_trajectory_format(std::string_view name);

struct ReaderOptions {
  /// Multiplies every length (positions, box) read from the file [d_p per file length unit]; > 0.
  double length_scale = 1.0;
  /// If > 0: time = step × time_per_step [t_0 per step], overriding the file's times. 0 = use the
  /// file's times (LAMMPS without ITEM: TIME: time = step, with a warning).
  double time_per_step = 0.0;
  /// LAMMPS: the four quaternion columns (w, x, y, z) by name; empty = auto (quatw quati quatj quatk,
  /// else d2_quat[1..4] of a fix property/atom, else the single compute c_X with columns c_X[1..4]).
  std::vector<std::string> quat_columns;
};

class TrajectoryReader {
 public:
  virtual ~TrajectoryReader() = default;

  virtual std::int64_t n_frames() const = 0;
  virtual std::int64_t n_grains() const = 0;
  /// Frame k (0-based). Throws std::out_of_range for k outside [0, n_frames()), std::runtime_error for
  /// bad data in that frame.
  virtual core::Frame read_frame(std::int64_t k) = 0;
  /// Per-frame times [t_0 or file units], steps and kinds (core::FrameKind bitmask; 0 for foreign files).
  virtual const std::vector<double>& times() const = 0;
  virtual const std::vector<std::int64_t>& steps() const = 0;
  virtual const std::vector<std::uint8_t>& kinds() const = 0;
  /// /parameters as JSON (H5MD files that have it), else nullopt.
  virtual std::optional<nlohmann::json> parameters() const = 0;
  /// H5MD `complete` root attribute (creepkit files), else nullopt.
  virtual std::optional<bool> complete() const { return std::nullopt; }
  /// True if frames carry contacts (creepkit files written with contacts).
  virtual bool has_contacts() const { return false; }
  /// True if the file stores no image counters for its positions and read_frame() derives them by
  /// unwrapping consecutive stored frames (core::unwrap_images: minimum image in lattice coordinates,
  /// counters 0 in frame 0; a displacement above w_min/4 between two frames is an error naming the frame
  /// and the grain). False for files with image counters, unwrapped LAMMPS columns, or a single frame.
  virtual bool unwrapped_by_minimum_image() const { return false; }
  /// Precision and unit caveats found while opening (e.g. float32 positions, < 8 significant digits).
  virtual const std::vector<std::string>& warnings() const = 0;
  virtual const std::filesystem::path& path() const = 0;
};

/// Opens a trajectory. kAuto: HDF5 signature → H5MD, else LAMMPS dump. Throws std::runtime_error naming
/// the file for a missing/unreadable file or bad layout, std::invalid_argument for bad options.
std::unique_ptr<TrajectoryReader> open_trajectory(const std::filesystem::path& path,
                                                  TrajectoryFormat format = TrajectoryFormat::kAuto,
                                                  const ReaderOptions& options = {});

}  // namespace creepkit::io
