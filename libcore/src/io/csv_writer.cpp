#include "creepkit/io/csv_writer.hpp"

#include "creepkit/core/format.hpp"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <stdexcept>

namespace creepkit::io {

CsvWriter::CsvWriter(const std::filesystem::path& path, const std::vector<std::string>& columns)
    : file_(path), ncol_(columns.size()) {
  if (columns.empty()) throw std::invalid_argument(path.string() + ": a CSV table needs at least one column");
  for (const auto& c : columns)
    if (c.find_first_of(",\n\r\"") != std::string::npos)
      throw std::invalid_argument(path.string() + ": column name '" + c + "' contains a comma, quote or newline");
  fp_ = std::fopen(file_.temp_path().c_str(), "w");
  if (!fp_) throw std::runtime_error(path.string() + ": cannot open for writing: " + std::strerror(errno));
  for (std::size_t k = 0; k < columns.size(); ++k) std::fprintf(fp_, "%s%s", k ? "," : "", columns[k].c_str());
  std::fputc('\n', fp_);
}

CsvWriter::~CsvWriter() {
  if (fp_) std::fclose(fp_);
}

void CsvWriter::row(std::span<const double> v) {
  if (v.size() != ncol_)
    throw std::invalid_argument(file_.target().string() + ": row has " + std::to_string(v.size()) +
                                " values, the header " + std::to_string(ncol_));
  for (std::size_t k = 0; k < v.size(); ++k) {
    if (k) std::fputc(',', fp_);
    std::fputs(core::format_shortest(v[k]).c_str(), fp_);
  }
  std::fputc('\n', fp_);
}

void CsvWriter::close() {
  if (!fp_) return;
  const bool bad = std::ferror(fp_) != 0;
  const int rc = std::fclose(fp_);
  fp_ = nullptr;
  if (bad || rc != 0) throw std::runtime_error(file_.target().string() + ": write failed");
  file_.commit();
}

}  // namespace creepkit::io
