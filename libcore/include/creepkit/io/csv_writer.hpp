#pragma once
// Plain CSV tables that load in one line (numpy.loadtxt(delimiter=",", skiprows=1), pandas.read_csv):
// one header row of column names, then rows; numbers as the shortest text that reads back exactly (core::format_shortest), NaN as "nan".
// Written under a temporary name and renamed on close().
#include "creepkit/io/atomic_file.hpp"

#include <cstdio>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

namespace creepkit::io {

class CsvWriter {
 public:
  /// Opens "<path>.tmp-<pid>" for writing and writes the header. Throws std::runtime_error naming the
  /// path if it cannot be opened, std::invalid_argument if a column name contains ',' or a newline.
  CsvWriter(const std::filesystem::path& path, const std::vector<std::string>& columns);
  ~CsvWriter();
  CsvWriter(const CsvWriter&) = delete;
  CsvWriter& operator=(const CsvWriter&) = delete;

  /// One row; its length must equal the number of columns (std::invalid_argument otherwise).
  void row(std::span<const double> values);
  void row(std::initializer_list<double> values) { row(std::span<const double>(values.begin(), values.size())); }
  /// Flush, close and rename onto the target path. Without close() the file is discarded.
  void close();

 private:
  AtomicFile file_;
  std::FILE* fp_ = nullptr;
  std::size_t ncol_ = 0;
};

}  // namespace creepkit::io
