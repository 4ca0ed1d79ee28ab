#pragma once
// creepkit::io::H5mdWriter — writes a creepkit trajectory: an H5MD 1.1 file that MDAnalysis, OVITO and
// h5py read, plus everything creepkit needs to restore the simulation exactly (docs/file-format.md).
//
// Frame convention. H5MD readers assume the lower-triangular gauge (box/edges rows a1 ∥ x, a2 in xy).
// For each frame the writer computes Q = cell.rotation_from_triangular() (h = Q h_tri) and stores
//   /particles/grains/box/edges/value[f]      = h_triᵀ  (rows = box vectors) [d_p]
//   /particles/grains/position/value[f][i]    = Qᵀ r_i                        [d_p]
//   /particles/grains/orientation/value[f][i] = q(Qᵀ) ⊗ q_i  (w,x,y,z)
//   /creepkit/frames/h[f]                     = h (simulation frame, exact)    [d_p]
//   /creepkit/frames/rotation[f]              = Q
// creepkit's reader returns h bitwise and r_i = Q (Qᵀ r_i), q_i likewise, computed in long double:
// positions round-trip to ≤ 1e-15 relative to max(|r_i|, max|h|) (see docs/file-format.md).
//
// Units are creepkit's reduced units: lengths d_p, time t_0, forces Y d_p², volumes d_p³. Datasets carry
// an attribute `creepkit_unit` and never an H5MD `unit` (MDAnalysis rejects unknown unit strings).
//
// Durability: every append() ends with H5Fflush, so a writer killed at any moment leaves all frames it
// had appended readable; the root attribute `complete` is 0 until close() sets it to 1.
// Errors: std::invalid_argument for a frame that does not fit the layout (message names the field and
// the expected value), std::runtime_error for HDF5 failures (message names the file).
#include "creepkit/core/frame.hpp"

#include <nlohmann/json.hpp>

#include <Eigen/Core>

#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <variant>
#include <vector>

namespace creepkit::io {

/// Version of the creepkit trajectory layout written to /parameters/format_version and /creepkit.
inline constexpr std::int64_t kTrajectoryFormatVersion = 1;

/// One per-frame observable (/observables/<name>): a scalar, or a 3×3 tensor stored in the triangular
/// (file) frame as Qᵀ T Q.
struct ObservableSpec {
  std::string name;
  std::string unit;     ///< creepkit_unit attribute, e.g. "Y"; empty for dimensionless
  bool tensor = false;  ///< false: value [F]; true: value [F][3][3]
};
using ObservableValue = std::variant<double, Eigen::Matrix3d>;

/// What every frame of the file carries. Fixed when the file is created.
struct H5mdLayout {
  std::int64_t n_grains = 0;      ///< N ≥ 1, the same for every frame
  bool orientation = true;        ///< /particles/grains/orientation (frames must carry N quaternions)
  bool image = false;             ///< /particles/grains/image (frames must carry N image counters)
  bool contacts = false;          ///< /creepkit/contacts (a frame may still carry none: stored = 0)
  std::vector<ObservableSpec> observables;
};

struct H5mdWriterOptions {
  std::string author = "creepkit";  ///< /h5md/author name
  std::string command_line;         ///< provenance, written to /parameters/command_line
  int deflate = 1;                  ///< deflate level 0..9 (0 = uncompressed), shuffle on when > 0; applied to the
                                    ///< per-frame grain arrays, and to every dataset when crash_safe is false
  bool crash_safe = true;           ///< datasets appended row by row stay unfiltered, so a writer killed at any
                                    ///< moment leaves a readable file (docs/file-format.md); false only for
                                    ///< files written whole under a temporary name (packings)
  bool fsync = true;                ///< DurableTrajectoryWriter only: fsync each commit, so a power cut or an OS
                                    ///< crash also leaves the last commit (a killed process does without it)
};

class H5mdWriter {
 public:
  /// Creates `path` (replacing a file there), writes /h5md, /parameters (from `parameters`, a JSON object,
  /// plus format_version, creepkit_version, git_commit, command_line) and the empty time-dependent groups.
  /// The file is built as "<path>.tmp-<pid>" and renamed onto `path` once that layout is flushed, so `path`
  /// never holds a file without a valid root (a SIGKILL during the layout leaves only the temporary).
  /// Throws std::invalid_argument for a bad layout (n_grains < 1, duplicate observable names, parameters
  /// not an object), std::runtime_error if the file cannot be created.
  static H5mdWriter create(const std::filesystem::path& path, const H5mdLayout& layout,
                           const nlohmann::json& parameters = nlohmann::json::object(),
                           const H5mdWriterOptions& options = {});

  /// Reopens an existing creepkit trajectory to append frames (for --resume): reads its layout, sets
  /// complete = 0. Throws std::runtime_error naming the file if it is not a creepkit trajectory.
  static H5mdWriter open_append(const std::filesystem::path& path, const H5mdWriterOptions& options = {});

  H5mdWriter(H5mdWriter&&) noexcept;
  H5mdWriter& operator=(H5mdWriter&&) noexcept;
  ~H5mdWriter();  ///< closes the file WITHOUT setting complete = 1 unless close() was called

  /// Appends one frame and flushes. The frame must have layout().n_grains grains, orientation/image
  /// arrays of that size when the layout has them, unique ids, finite positions; contacts with id[i] <
  /// id[j] and indices in range. `observables` must hold exactly the layout's observables by name.
  void append(const core::Frame& frame, const std::map<std::string, ObservableValue>& observables = {});

  /// Appends one entry of the dense macroscopic cell series /creepkit/macro/{step,time,h}. Not flushed
  /// by itself (flushed with the next frame, flush() or close()).
  void append_macro(std::int64_t step, double time, const core::Cell& cell);
  /// Appends one entry of a named series /creepkit/series/<name>/{step,time,value}, created on first
  /// use with its `unit`; every entry of one series must have the same kind (scalar or 3×3).
  void append_series(const std::string& name, const std::string& unit, std::int64_t step, double time,
                     double value);
  void append_series(const std::string& name, const std::string& unit, std::int64_t step, double time,
                     const Eigen::Matrix3d& value);

  /// Drops frames ≥ n_frames (and their contacts), and macro/series entries with step greater than the
  /// last kept frame's step (all of them if n_frames = 0). Throws std::invalid_argument if n_frames >
  /// this->n_frames().
  void truncate_to_frames(std::int64_t n_frames);

  std::int64_t n_frames() const;
  const H5mdLayout& layout() const;
  const std::filesystem::path& path() const;

  /// H5Fflush.
  void flush();
  /// Sets complete = 1, flushes and closes. Further calls are errors; a second close() is a no-op.
  void close();

 private:
  struct Impl;
  explicit H5mdWriter(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace creepkit::io
