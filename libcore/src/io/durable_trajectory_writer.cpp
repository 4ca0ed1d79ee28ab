#include "creepkit/io/durable_trajectory_writer.hpp"
#include "path_exists.hpp"

#include "creepkit/io/atomic_file.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <stdio.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <system_error>
#include <utility>

namespace creepkit::io {
namespace {

[[noreturn]] void fail_errno(const std::filesystem::path& p, const std::string& what) {
  throw std::runtime_error(p.string() + ": " + what + ": " + std::strerror(errno));
}

// fsync of any descriptor of a file writes out that file's dirty pages (the HDF5 handle's included).
void sync_path(const std::filesystem::path& p, bool directory) {
  const int fd = ::open(p.c_str(), directory ? (O_RDONLY | O_DIRECTORY) : O_RDONLY);
  if (fd < 0) fail_errno(p, "cannot open to fsync");
  const int rc = ::fsync(fd);
  ::close(fd);
  if (rc != 0 && !(directory && errno == EINVAL)) fail_errno(p, "fsync failed");
}

std::filesystem::path directory_of(const std::filesystem::path& p) {
  return p.parent_path().empty() ? std::filesystem::path(".") : p.parent_path();
}

std::filesystem::path old_path(const std::filesystem::path& path) { return std::filesystem::path(path.string() + ".old"); }

// Swaps the names `path` and `twin` so that `path` names a complete file at every moment: an atomic
// exchange where the file system has one, else a hard link keeps the old file reachable while the
// rename moves `path` onto the twin.
void swap_names(const std::filesystem::path& path, const std::filesystem::path& twin) {
  if (::renameat2(AT_FDCWD, twin.c_str(), AT_FDCWD, path.c_str(), RENAME_EXCHANGE) == 0) return;
  if (errno != EINVAL && errno != ENOSYS && errno != ENOENT) fail_errno(path, "cannot exchange with " + twin.string());
  const std::filesystem::path old = old_path(path);
  std::error_code ec;
  std::filesystem::remove(old, ec);
  const bool had = detail::path_exists(path);
  if (had && ::link(path.c_str(), old.c_str()) != 0) fail_errno(path, "cannot link to " + old.string());
  if (std::rename(twin.c_str(), path.c_str()) != 0) fail_errno(path, "cannot rename " + twin.string() + " onto it");
  if (had && std::rename(old.c_str(), twin.c_str()) != 0) fail_errno(twin, "cannot rename " + old.string() + " onto it");
}

// Refuses a trajectory that another process is writing: the HDF5 library holds an exclusive flock on
// every file it has open for writing (both twins, once the first frame is committed).
void refuse_if_written(const std::filesystem::path& p) {
  const int fd = ::open(p.c_str(), O_RDONLY);
  if (fd < 0) return;
  const bool busy = ::flock(fd, LOCK_EX | LOCK_NB) != 0 && errno == EWOULDBLOCK;
  ::close(fd);
  if (busy) throw std::runtime_error(p.string() + ": open for writing by another process (is the run still going?)");
}

}  // namespace

std::filesystem::path twin_path(const std::filesystem::path& path) { return std::filesystem::path(path.string() + ".twin"); }

DurableTrajectoryWriter::DurableTrajectoryWriter(std::filesystem::path path, H5mdWriter working, H5mdWriterOptions options)
    : path_(std::move(path)), options_(std::move(options)), working_(std::move(working)) {}

DurableTrajectoryWriter::DurableTrajectoryWriter(DurableTrajectoryWriter&& o) noexcept
    : path_(std::move(o.path_)), options_(std::move(o.options_)), working_(std::move(o.working_)), other_(std::move(o.other_)),
      pending_(std::move(o.pending_)), closed_(o.closed_) {
  o.closed_ = true;
}

DurableTrajectoryWriter::~DurableTrajectoryWriter() {
  if (closed_ || !working_) return;
  try {
    if (!pending_.empty()) commit();
  } catch (...) {  // a destructor cannot report: `path` still holds the previous commit
  }
  working_.reset();
  other_.reset();
  discard_twin();
}

DurableTrajectoryWriter DurableTrajectoryWriter::create(const std::filesystem::path& path, const H5mdLayout& layout,
                                                        const nlohmann::json& parameters, const H5mdWriterOptions& options) {
  const std::filesystem::path twin = twin_path(path);
  std::error_code ec;
  std::filesystem::remove(old_path(path), ec);
  H5mdWriter w = H5mdWriter::create(twin, layout, parameters, options);
  if (options.fsync) sync_path(twin, false);
  {  // the first published state: a copy of the empty layout, renamed onto `path`
    AtomicFile copy(path);
    std::filesystem::copy_file(twin, copy.temp_path(), std::filesystem::copy_options::overwrite_existing);
    if (options.fsync) sync_path(copy.temp_path(), false);
    copy.commit();
  }
  if (options.fsync) sync_path(directory_of(path), true);
  return DurableTrajectoryWriter(path, std::move(w), options);
}

DurableTrajectoryWriter DurableTrajectoryWriter::open_append(const std::filesystem::path& path, const H5mdWriterOptions& options) {
  if (!detail::path_exists(path)) throw std::runtime_error(path.string() + ": no such file");
  const std::filesystem::path twin = twin_path(path);
  refuse_if_written(path);
  refuse_if_written(twin);
  std::error_code ec;
  std::filesystem::remove(old_path(path), ec);
  std::filesystem::remove(twin, ec);
  {
    AtomicFile copy(twin);
    std::filesystem::copy_file(path, copy.temp_path(), std::filesystem::copy_options::overwrite_existing);
    copy.commit();
  }
  return DurableTrajectoryWriter(path, H5mdWriter::open_append(twin, options), options);
}

void DurableTrajectoryWriter::apply(Operation op) {
  if (closed_ || !working_) throw std::logic_error(path_.string() + ": trajectory writer used after close()");
  op(*working_);
  pending_.push_back(std::move(op));
}

void DurableTrajectoryWriter::commit() {
  const std::filesystem::path twin = twin_path(path_);
  working_->flush();
  if (options_.fsync) sync_path(twin, false);
  swap_names(path_, twin);
  if (options_.fsync) sync_path(directory_of(path_), true);
  // The file published until now is at `twin`: bring it level and make it the working twin.
  if (!other_) other_.emplace(H5mdWriter::open_append(twin, options_));
  for (const Operation& op : pending_) op(*other_);
  other_->flush();
  pending_.clear();
  std::swap(working_, other_);
}

void DurableTrajectoryWriter::discard_twin() noexcept {
  std::error_code ec;
  std::filesystem::remove(twin_path(path_), ec);
  std::filesystem::remove(old_path(path_), ec);
}

void DurableTrajectoryWriter::append(const core::Frame& frame, const std::map<std::string, ObservableValue>& observables) {
  apply([frame, observables](H5mdWriter& w) { w.append(frame, observables); });
  commit();
}

void DurableTrajectoryWriter::append_macro(std::int64_t step, double time, const core::Cell& cell) {
  apply([step, time, cell](H5mdWriter& w) { w.append_macro(step, time, cell); });
}

void DurableTrajectoryWriter::append_series(const std::string& name, const std::string& unit, std::int64_t step, double time,
                                            double value) {
  apply([name, unit, step, time, value](H5mdWriter& w) { w.append_series(name, unit, step, time, value); });
}

void DurableTrajectoryWriter::append_series(const std::string& name, const std::string& unit, std::int64_t step, double time,
                                            const Eigen::Matrix3d& value) {
  apply([name, unit, step, time, value](H5mdWriter& w) { w.append_series(name, unit, step, time, value); });
}

void DurableTrajectoryWriter::truncate_to_frames(std::int64_t n_frames) {
  apply([n_frames](H5mdWriter& w) { w.truncate_to_frames(n_frames); });
}

std::int64_t DurableTrajectoryWriter::n_frames() const { return working_->n_frames(); }
const H5mdLayout& DurableTrajectoryWriter::layout() const { return working_->layout(); }

void DurableTrajectoryWriter::flush() {
  if (closed_ || pending_.empty()) return;  // `path` already holds everything (a frame commits itself)
  commit();
}

void DurableTrajectoryWriter::close() {
  if (closed_) return;
  const std::filesystem::path twin = twin_path(path_);
  working_->close();
  if (options_.fsync) sync_path(twin, false);
  swap_names(path_, twin);
  if (options_.fsync) sync_path(directory_of(path_), true);
  working_.reset();
  other_.reset();
  discard_twin();
  closed_ = true;
}

}  // namespace creepkit::io
