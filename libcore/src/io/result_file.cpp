#include "creepkit/io/result_file.hpp"

#include "creepkit/io/atomic_file.hpp"
#include "h5_detail.hpp"

#include <stdexcept>

namespace creepkit::io {

using detail::H5Id;

namespace {

hid_t mem_type(ResultType t) {
  switch (t) {
    case ResultType::kFloat64: return H5T_NATIVE_DOUBLE;
    case ResultType::kInt64: return H5T_NATIVE_INT64;
    case ResultType::kUInt8: return H5T_NATIVE_UINT8;
  }
  return H5T_NATIVE_DOUBLE;
}

hid_t file_type(ResultType t) {
  switch (t) {
    case ResultType::kFloat64: return H5T_IEEE_F64LE;
    case ResultType::kInt64: return H5T_STD_I64LE;
    case ResultType::kUInt8: return H5T_STD_U8LE;
  }
  return H5T_IEEE_F64LE;
}

const char* type_name(ResultType t) {
  switch (t) {
    case ResultType::kFloat64: return "float64";
    case ResultType::kInt64: return "int64";
    case ResultType::kUInt8: return "uint8";
  }
  return "?";
}

/// Splits "/a/b/c" into parent "/a/b" (or "/") and name "c".
std::pair<std::string, std::string> split_path(const std::string& file, const std::string& path) {
  if (path.empty() || path.back() == '/')
    throw std::invalid_argument(file + ": dataset path '" + path + "' is empty or ends with '/'");
  const std::size_t k = path.rfind('/');
  if (k == std::string::npos) return {"/", path};
  return {k == 0 ? std::string("/") : path.substr(0, k), path.substr(k + 1)};
}

}  // namespace

struct ResultFile::Impl {
  AtomicFile atomic;
  std::string file;  // target, for messages
  H5Id h5;
  struct Rows {
    std::string path;
    ResultType type;
    std::int64_t row_size;
    H5Id dset;
    std::int64_t rows = 0;
  };
  std::vector<Rows> appendable;
  bool closed = false;

  explicit Impl(const std::filesystem::path& target) : atomic(target), file(target.string()) {}

  void check_open() const {
    if (closed) throw std::logic_error(file + ": ResultFile used after close()");
  }

  H5Id parent_group(const std::string& path, std::string& name) {
    auto [parent, leaf] = split_path(file, path);
    name = leaf;
    if (detail::exists(h5.get(), path)) throw std::invalid_argument(file + ": " + path + " already exists");
    return detail::require_group(h5.get(), parent);
  }

  void write(const std::string& path, ResultType type, const void* data, std::size_t n,
             const std::vector<std::int64_t>& dims, const std::string& unit) {
    check_open();
    std::int64_t prod = 1;
    for (std::int64_t d : dims) {
      if (d < 0) throw std::invalid_argument(file + ": " + path + ": negative dimension " + std::to_string(d));
      prod *= d;
    }
    if (static_cast<std::size_t>(prod) != n)
      throw std::invalid_argument(file + ": " + path + ": " + std::to_string(n) + " values for a shape of " +
                                  std::to_string(prod));
    std::string name;
    H5Id g = parent_group(path, name);
    std::vector<hsize_t> hd(dims.begin(), dims.end());
    H5Id space(dims.empty() ? H5Screate(H5S_SCALAR) : H5Screate_simple(static_cast<int>(hd.size()), hd.data(), nullptr));
    H5Id dcpl(H5Pcreate(H5P_DATASET_CREATE));
    if (n >= 4096 && !dims.empty()) {  // chunk + compress big arrays, one chunk per leading index
      std::vector<hsize_t> chunk = hd;
      chunk[0] = 1;
      hsize_t csize = 1;
      for (hsize_t c : chunk) csize *= c;
      if (csize < 1024) chunk[0] = std::min<hsize_t>(hd[0], (1024 + csize - 1) / std::max<hsize_t>(csize, 1));
      H5Pset_chunk(dcpl.get(), static_cast<int>(chunk.size()), chunk.data());
      H5Pset_shuffle(dcpl.get());
      H5Pset_deflate(dcpl.get(), 1);
    }
    H5Id d(H5Dcreate2(g.get(), name.c_str(), file_type(type), space.get(), H5P_DEFAULT, dcpl.get(), H5P_DEFAULT));
    if (!d.valid() || (n > 0 && H5Dwrite(d.get(), mem_type(type), H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0))
      throw std::runtime_error(file + ": " + path + ": cannot write dataset");
    if (!unit.empty()) detail::write_attr(d.get(), "creepkit_unit", unit);
  }

  void append(std::size_t handle, ResultType type, const void* data, std::size_t n) {
    check_open();
    if (handle >= appendable.size()) throw std::invalid_argument(file + ": no appendable dataset #" + std::to_string(handle));
    Rows& r = appendable[handle];
    if (type != r.type)
      throw std::invalid_argument(file + ": " + r.path + " holds " + type_name(r.type) + ", got " + type_name(type) + " rows");
    const auto rs = static_cast<std::size_t>(r.row_size);
    if (n == 0 || (rs > 0 && n % rs != 0))
      throw std::invalid_argument(file + ": " + r.path + ": " + std::to_string(n) + " values is not a positive multiple of the row size " +
                                  std::to_string(rs));
    const auto nrows = static_cast<hsize_t>(rs ? n / rs : 0);
    try {
      detail::write_rows(r.dset.get(), mem_type(type), data, static_cast<hsize_t>(r.rows), nrows);
    } catch (const std::runtime_error& e) {
      throw std::runtime_error(file + ": " + r.path + ": " + e.what());
    }
    r.rows += static_cast<std::int64_t>(nrows);
  }

  H5Id object(const std::string& path) {
    if (!detail::exists(h5.get(), path)) return detail::require_group(h5.get(), path);
    H5Id o(H5Oopen(h5.get(), path.c_str(), H5P_DEFAULT));
    if (!o.valid()) throw std::runtime_error(file + ": cannot open " + path);
    return o;
  }
};

ResultFile::ResultFile(const std::filesystem::path& target) : impl_(std::make_unique<Impl>(target)) {
  impl_->h5 = detail::create_file(impl_->atomic.temp_path());
}

ResultFile::~ResultFile() {
  if (impl_ && !impl_->closed) {
    impl_->appendable.clear();
    impl_->h5.reset();
  }  // AtomicFile's destructor removes the temporary
}

void ResultFile::write(const std::string& path, std::span<const double> data, const std::vector<std::int64_t>& dims,
                       const std::string& unit) {
  impl_->write(path, ResultType::kFloat64, data.data(), data.size(), dims, unit);
}
void ResultFile::write(const std::string& path, std::span<const std::int64_t> data,
                       const std::vector<std::int64_t>& dims, const std::string& unit) {
  impl_->write(path, ResultType::kInt64, data.data(), data.size(), dims, unit);
}
void ResultFile::write(const std::string& path, std::span<const std::uint8_t> data,
                       const std::vector<std::int64_t>& dims, const std::string& unit) {
  impl_->write(path, ResultType::kUInt8, data.data(), data.size(), dims, unit);
}

std::size_t ResultFile::create_rows(const std::string& path, ResultType type, const std::vector<std::int64_t>& row_dims,
                                    const std::string& unit) {
  Impl& m = *impl_;
  m.check_open();
  std::int64_t rs = 1;
  for (std::int64_t d : row_dims) {
    if (d < 1) throw std::invalid_argument(m.file + ": " + path + ": row dimension " + std::to_string(d) + " must be >= 1");
    rs *= d;
  }
  std::string name;
  H5Id g = m.parent_group(path, name);
  std::vector<hsize_t> row(row_dims.begin(), row_dims.end());
  const hsize_t chunk_rows = rs >= 1024 ? 1 : static_cast<hsize_t>((4096 + rs - 1) / rs);
  // Per-grain float64 rows (D², γ_i, …) barely compress (~14 % with shuffle + deflate 1) while deflating
  // them cost ~40 % of a creepkit-analyze run: they are chunked but stored raw. Integer rows compress well.
  const int deflate = type == ResultType::kFloat64 ? 0 : 1;
  H5Id d = detail::create_appendable(g.get(), name, file_type(type), row, chunk_rows, deflate);
  if (!unit.empty()) detail::write_attr(d.get(), "creepkit_unit", unit);
  m.appendable.push_back({path, type, rs, std::move(d), 0});
  return m.appendable.size() - 1;
}

void ResultFile::append_rows(std::size_t h, std::span<const double> data) {
  impl_->append(h, ResultType::kFloat64, data.data(), data.size());
}
void ResultFile::append_rows(std::size_t h, std::span<const std::int64_t> data) {
  impl_->append(h, ResultType::kInt64, data.data(), data.size());
}
void ResultFile::append_rows(std::size_t h, std::span<const std::uint8_t> data) {
  impl_->append(h, ResultType::kUInt8, data.data(), data.size());
}

std::int64_t ResultFile::rows(std::size_t h) const {
  if (h >= impl_->appendable.size()) throw std::invalid_argument(impl_->file + ": no appendable dataset #" + std::to_string(h));
  return impl_->appendable[h].rows;
}

void ResultFile::set_attribute(const std::string& object, const std::string& name, const std::string& value) {
  impl_->check_open();
  H5Id o = impl_->object(object);
  detail::write_attr(o.get(), name, value);
}
void ResultFile::set_attribute(const std::string& object, const std::string& name, double value) {
  impl_->check_open();
  H5Id o = impl_->object(object);
  detail::write_attr(o.get(), name, value);
}
void ResultFile::set_attribute(const std::string& object, const std::string& name, std::int64_t value) {
  impl_->check_open();
  H5Id o = impl_->object(object);
  detail::write_attr(o.get(), name, value);
}

void ResultFile::set_unit(const std::string& dataset, const std::string& unit) {
  impl_->check_open();
  H5Id d = detail::open_dataset(impl_->h5.get(), dataset, impl_->file);
  detail::write_attr(d.get(), "creepkit_unit", unit);
}

void ResultFile::write_json(const std::string& path, const nlohmann::json& value) {
  Impl& m = *impl_;
  m.check_open();
  std::string name;
  H5Id g = m.parent_group(path, name);
  detail::write_string_dataset(g.get(), name, value.dump(2));
  H5Id d = detail::open_dataset(m.h5.get(), path, m.file);
  detail::write_attr(d.get(), "creepkit_type", std::string("json"));
}

void ResultFile::close() {
  Impl& m = *impl_;
  if (m.closed) return;
  m.appendable.clear();
  const herr_t rc = H5Fflush(m.h5.get(), H5F_SCOPE_GLOBAL);
  m.h5.reset();
  m.closed = true;
  if (rc < 0) throw std::runtime_error(m.file + ": HDF5 flush failed; result discarded");
  m.atomic.commit();
}

const std::filesystem::path& ResultFile::target() const { return impl_->atomic.target(); }

namespace {

template <typename T>
ResultDataset<T> read_numeric(const std::filesystem::path& file, const std::string& dataset, hid_t memtype) {
  H5Id f = detail::open_file_read(file);
  H5Id d = detail::open_dataset(f.get(), dataset, file.string());
  const H5T_class_t cls = detail::type_class(d.get());
  if (cls != H5T_INTEGER && cls != H5T_FLOAT)
    throw std::runtime_error(file.string() + ": " + dataset + ": wrong dtype (not a number)");
  ResultDataset<T> out;
  const std::vector<hsize_t> dims = detail::dims(d.get());
  detail::checked_values(d.get(), dims, sizeof(T), file.string() + ": " + dataset);  // bounds the product below
  if (!detail::all_chunks_fit(d.get()))
    throw std::runtime_error(file.string() + ": " + dataset + ": a chunk claims more bytes than the file holds (corrupt file?)");
  std::size_t n = 1;
  for (hsize_t x : dims) {
    out.dims.push_back(static_cast<std::int64_t>(x));
    n *= x;
  }
  out.data.resize(n);
  if (n > 0 && H5Dread(d.get(), memtype, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data.data()) < 0)
    throw std::runtime_error(file.string() + ": " + dataset + ": cannot read");
  return out;
}

}  // namespace

ResultDataset<double> read_double_dataset(const std::filesystem::path& file, const std::string& dataset) {
  return read_numeric<double>(file, dataset, H5T_NATIVE_DOUBLE);
}

ResultDataset<std::int64_t> read_int_dataset(const std::filesystem::path& file, const std::string& dataset) {
  return read_numeric<std::int64_t>(file, dataset, H5T_NATIVE_INT64);
}

std::string read_string_dataset(const std::filesystem::path& file, const std::string& dataset) {
  H5Id f = detail::open_file_read(file);
  H5Id d = detail::open_dataset(f.get(), dataset, file.string());
  try {
    return detail::read_string_dataset(d.get());
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(file.string() + ": " + dataset + ": " + e.what());
  }
}

std::string read_string_attribute(const std::filesystem::path& file, const std::string& object, const std::string& name) {
  H5Id f = detail::open_file_read(file);
  if (!detail::exists(f.get(), object)) throw std::runtime_error(file.string() + ": missing object " + object);
  H5Id o(H5Oopen(f.get(), object.c_str(), H5P_DEFAULT));
  if (!detail::has_attr(o.get(), name)) throw std::runtime_error(file.string() + ": " + object + ": missing attribute " + name);
  try {
    return detail::read_attr_string(o.get(), name);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(file.string() + ": " + object + ": " + e.what());
  }
}

bool has_object(const std::filesystem::path& file, const std::string& object) {
  H5Id f = detail::open_file_read(file);
  return object == "/" || detail::exists(f.get(), object);
}

}  // namespace creepkit::io
