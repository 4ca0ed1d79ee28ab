#pragma once
// creepkit::io::ResultFile — a small HDF5 writer for analysis results (creepkit-analyze, -fit, …).
// The file is written under a temporary name beside the target ("<target>.tmp-<pid>", AtomicFile) and
// renamed onto the target by close(), so a result file is never half-written; without close() (an
// exception, a crash) the temporary is removed and any previous result stays in place.
//
// Datasets are addressed by '/'-separated paths ("/grains/D2"); intermediate groups are created.
// Units: the writer takes a `creepkit_unit` string per dataset (e.g. "d_p", "t_0", "Y d_p^2"; empty =
// dimensionless, no attribute). Row-appendable datasets ([P][...], unlimited first dimension, chunked
// and deflate-compressed) let an analysis stream frame pairs with O(N) memory.
// Errors: std::invalid_argument for a size mismatch (message names the dataset, the sizes),
// std::runtime_error for HDF5 failures (message names the file and the dataset).
#include <nlohmann/json.hpp>

#include <cstdint>
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace creepkit::io {

enum class ResultType { kFloat64, kInt64, kUInt8 };

class ResultFile {
 public:
  /// Creates the temporary file. Throws std::runtime_error naming the path if it cannot be created.
  explicit ResultFile(const std::filesystem::path& target);
  ~ResultFile();  ///< discards the temporary unless close() succeeded
  ResultFile(const ResultFile&) = delete;
  ResultFile& operator=(const ResultFile&) = delete;

  /// Writes an N-d dataset of shape `dims` (row-major; product(dims) == data.size(); empty dims = scalar).
  void write(const std::string& path, std::span<const double> data, const std::vector<std::int64_t>& dims,
             const std::string& unit = "");
  void write(const std::string& path, std::span<const std::int64_t> data, const std::vector<std::int64_t>& dims,
             const std::string& unit = "");
  void write(const std::string& path, std::span<const std::uint8_t> data, const std::vector<std::int64_t>& dims,
             const std::string& unit = "");
  /// 1-d convenience overloads: shape [data.size()].
  void write_vector(const std::string& path, const std::vector<double>& data, const std::string& unit = "") {
    write(path, std::span<const double>(data), {static_cast<std::int64_t>(data.size())}, unit);
  }
  void write_vector(const std::string& path, const std::vector<std::int64_t>& data, const std::string& unit = "") {
    write(path, std::span<const std::int64_t>(data), {static_cast<std::int64_t>(data.size())}, unit);
  }

  /// Creates an empty dataset [0][row_dims…] whose rows are appended with append_rows(); returns a handle.
  /// `row_dims` may be empty ([P] series).
  std::size_t create_rows(const std::string& path, ResultType type, const std::vector<std::int64_t>& row_dims,
                          const std::string& unit = "");
  /// Appends data.size() / row size rows (data.size() must be a positive multiple of the row size).
  void append_rows(std::size_t handle, std::span<const double> data);
  void append_rows(std::size_t handle, std::span<const std::int64_t> data);
  void append_rows(std::size_t handle, std::span<const std::uint8_t> data);
  /// Rows appended so far to `handle`.
  std::int64_t rows(std::size_t handle) const;

  /// Attributes on a group or dataset (the group is created if the path does not exist yet).
  void set_attribute(const std::string& object, const std::string& name, const std::string& value);
  void set_attribute(const std::string& object, const std::string& name, double value);
  void set_attribute(const std::string& object, const std::string& name, std::int64_t value);
  /// Sets the `creepkit_unit` attribute of an existing dataset.
  void set_unit(const std::string& dataset, const std::string& unit);
  /// Stores `value` as a scalar variable-length UTF-8 string dataset holding value.dump(2).
  void write_json(const std::string& path, const nlohmann::json& value);

  /// Flushes, closes and renames onto the target. Throws std::runtime_error on failure (the temporary
  /// is then removed). A second call is a no-op.
  void close();

  const std::filesystem::path& target() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// A dataset read back: row-major data and its shape.
template <typename T>
struct ResultDataset {
  std::vector<T> data;
  std::vector<std::int64_t> dims;
  std::int64_t size() const { return static_cast<std::int64_t>(data.size()); }
};

/// Minimal readers for result (or any HDF5) files. Values are converted to double / int64 by HDF5.
/// Throw std::runtime_error "<file>: <dataset>: problem" for a missing file or dataset, or a dtype of
/// the wrong class (string, compound).
ResultDataset<double> read_double_dataset(const std::filesystem::path& file, const std::string& dataset);
ResultDataset<std::int64_t> read_int_dataset(const std::filesystem::path& file, const std::string& dataset);
/// A scalar string dataset (e.g. written by write_json) or string attribute of an object.
std::string read_string_dataset(const std::filesystem::path& file, const std::string& dataset);
std::string read_string_attribute(const std::filesystem::path& file, const std::string& object,
                                  const std::string& name);
/// True if the object (group or dataset) exists.
bool has_object(const std::filesystem::path& file, const std::string& object);

}  // namespace creepkit::io
