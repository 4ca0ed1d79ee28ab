#pragma once
// creepkit::io::DurableTrajectoryWriter — an H5mdWriter (h5md_writer.hpp) whose file no kill can break.
//
// Guarantee. At every moment, including during a SIGKILL, an out-of-memory kill or (with the fsyncs below)
// a power cut, `path` names a complete HDF5 file that no process is modifying: the state of the last
// commit. A commit happens at every appended frame, at flush() and at close(). A reader of `path` loses at
// most what was appended since the last commit (the frame being written and the series entries after it).
//
// How. The trajectory exists as two twin files with the same content: the published one at `path` and the
// working one at `path + ".twin"`. Every write goes to the working twin only. A commit
//   1. flushes the working twin (H5Fflush) and fsyncs it (H5mdWriterOptions::fsync; without the fsyncs a
//      killed process still leaves the last commit, but a power cut or an OS crash may not);
//   2. swaps the names: link(path, path.old); rename(path.twin, path); rename(path.old, path.twin); then
//      fsyncs the directory (with fsync on). `path` moves from one complete file to the other in one rename
//      (renameat2's atomic exchange where the file system has it);
//   3. replays the operations of this commit on the twin that was published until now (now unpublished),
//      which becomes the working twin of the next commit.
// So each frame is written twice, and the run needs twice the file's size on disk while it runs. close()
// sets complete = 1 in the working twin, commits, and deletes the twin: a finished run leaves one file.
// A writer stopped without close() (a requested stop, an exception) commits what it has and deletes the
// twin; a killed one leaves `path.twin` (and possibly `path.old`), which open_append() discards.
//
// Readers. `path` is an ordinary HDF5 file (no SWMR, no status flags): h5py, MDAnalysis and creepkit's
// readers open it after any kill. A reader that keeps the file open across the writer's next two commits
// may see it change under it (the twin it holds becomes the working one): reopen to follow a live run.
//
// Errors: as H5mdWriter's; std::runtime_error naming the file when a rename, link or fsync fails.
#include "creepkit/io/h5md_writer.hpp"

#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace creepkit::io {

class DurableTrajectoryWriter {
 public:
  /// A new trajectory at `path` (replacing a file there and any stale twin), committed with its empty
  /// layout. Arguments as H5mdWriter::create.
  static DurableTrajectoryWriter create(const std::filesystem::path& path, const H5mdLayout& layout,
                                        const nlohmann::json& parameters = nlohmann::json::object(),
                                        const H5mdWriterOptions& options = {});

  /// Reopens the published trajectory at `path` to append (for --resume): refuses (std::runtime_error) a
  /// trajectory another process has open for writing, discards a stale twin, copies `path` to a new twin
  /// (once, O(file size)) and opens it as in H5mdWriter::open_append.
  static DurableTrajectoryWriter open_append(const std::filesystem::path& path, const H5mdWriterOptions& options = {});

  /// The moved-from writer is left closed (its destructor does nothing).
  DurableTrajectoryWriter(DurableTrajectoryWriter&& other) noexcept;
  DurableTrajectoryWriter& operator=(DurableTrajectoryWriter&&) = delete;
  /// Without close(): commits what was appended since the last commit, if anything (complete stays 0),
  /// closes both twins and deletes the twin.
  ~DurableTrajectoryWriter();

  /// H5mdWriter::append, then a commit.
  void append(const core::Frame& frame, const std::map<std::string, ObservableValue>& observables = {});
  /// H5mdWriter::append_macro / append_series: committed with the next frame, flush() or close().
  void append_macro(std::int64_t step, double time, const core::Cell& cell);
  void append_series(const std::string& name, const std::string& unit, std::int64_t step, double time, double value);
  void append_series(const std::string& name, const std::string& unit, std::int64_t step, double time,
                     const Eigen::Matrix3d& value);
  /// H5mdWriter::truncate_to_frames: committed with the next frame, flush() or close().
  void truncate_to_frames(std::int64_t n_frames);

  std::int64_t n_frames() const;
  const H5mdLayout& layout() const;
  const std::filesystem::path& path() const { return path_; }

  /// Commits what was appended since the last commit, if anything: after it returns, `path` holds
  /// everything appended so far.
  void flush();
  /// Sets complete = 1, commits, closes both twins and deletes the twin. A second close() is a no-op.
  void close();

 private:
  using Operation = std::function<void(H5mdWriter&)>;
  DurableTrajectoryWriter(std::filesystem::path path, H5mdWriter working, H5mdWriterOptions options);
  void apply(Operation op);
  void commit();
  void discard_twin() noexcept;

  std::filesystem::path path_;
  H5mdWriterOptions options_;
  std::optional<H5mdWriter> working_;   // at path_.twin, receives every operation first
  std::optional<H5mdWriter> other_;     // the other twin, behind the working one by pending_
  std::vector<Operation> pending_;      // the operations since the last commit
  bool closed_ = false;
};

/// The name of the working twin of the trajectory at `path`: `path` + ".twin".
std::filesystem::path twin_path(const std::filesystem::path& path);

}  // namespace creepkit::io
