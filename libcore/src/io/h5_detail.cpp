#include "h5_detail.hpp"

#include "h5_object_header.hpp"
#include "h5_vlen_check.hpp"
#include "path_exists.hpp"

#include "creepkit/core/excerpt.hpp"

#include <algorithm>
#include <array>
#include <cstring>
#include <fstream>
#include <limits>
#include <stdexcept>

namespace creepkit::io::detail {

namespace {

[[noreturn]] void fail(const std::string& what) { throw std::runtime_error(what); }

void check(herr_t rc, const std::string& what) {
  if (rc < 0) fail("HDF5 error: " + what);
}

hid_t checked(hid_t id, const std::string& what) {
  if (id < 0) fail("HDF5 error: " + what);
  return id;
}

H5Id scalar_space() { return H5Id(checked(H5Screate(H5S_SCALAR), "H5Screate")); }

void write_attr_raw(hid_t obj, const std::string& name, hid_t type, hid_t space, const void* buf) {
  if (H5Aexists(obj, name.c_str()) > 0) check(H5Adelete(obj, name.c_str()), "H5Adelete " + name);
  H5Id a(checked(H5Acreate2(obj, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT), "H5Acreate " + name));
  check(H5Awrite(a.get(), type, buf), "H5Awrite " + name);
}

H5Id fapl(bool locking) {
  H5Id p(checked(H5Pcreate(H5P_FILE_ACCESS), "H5Pcreate"));
  check(H5Pset_libver_bounds(p.get(), H5F_LIBVER_V18, H5F_LIBVER_LATEST), "H5Pset_libver_bounds");
  if (!locking) check(H5Pset_file_locking(p.get(), false, true), "H5Pset_file_locking");
  return p;
}

// For files we write: the metadata cache never evicts, so dirty metadata (object headers with the new
// extents, chunk-index nodes, the superblock's end of allocation) reaches the disk only in an explicit
// H5Fflush, where the superblock is written last. Between two flushes the file on disk stays the file of
// the last flush plus raw data in space it does not reference; a process killed there (SIGKILL, power)
// leaves a file that opens and reads up to its last flushed frame. The cache grows instead of evicting:
// a trajectory's metadata is a few MB even for 10^4 frames.
H5Id writer_fapl() {
  H5Id p = fapl(true);
  H5AC_cache_config_t c;
  c.version = H5AC__CURR_CACHE_CONFIG_VERSION;
  check(H5Pget_mdc_config(p.get(), &c), "H5Pget_mdc_config");
  c.incr_mode = H5C_incr__off;
  c.flash_incr_mode = H5C_flash_incr__off;
  c.decr_mode = H5C_decr__off;
  c.evictions_enabled = false;
  check(H5Pset_mdc_config(p.get(), &c), "H5Pset_mdc_config");
  return p;
}

}  // namespace

H5Id vl_string_type() {
  H5Id t(checked(H5Tcopy(H5T_C_S1), "H5Tcopy"));
  check(H5Tset_size(t.get(), H5T_VARIABLE), "H5Tset_size");
  check(H5Tset_cset(t.get(), H5T_CSET_UTF8), "H5Tset_cset");
  return t;
}


void H5Id::reset() {
  if (id_ >= 0) {
    switch (H5Iget_type(id_)) {
      case H5I_FILE: H5Fclose(id_); break;
      case H5I_GROUP: H5Gclose(id_); break;
      case H5I_DATASET: H5Dclose(id_); break;
      case H5I_DATASPACE: H5Sclose(id_); break;
      case H5I_DATATYPE: H5Tclose(id_); break;
      case H5I_ATTR: H5Aclose(id_); break;
      case H5I_GENPROP_LST: H5Pclose(id_); break;
      default: H5Idec_ref(id_); break;
    }
  }
  id_ = H5I_INVALID_HID;
}

void quiet_hdf5() {
  static const bool done = [] {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    return true;
  }();
  (void)done;
}

bool has_hdf5_signature(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::array<char, 8> sig{};
  if (!in.read(sig.data(), 8)) return false;
  static constexpr std::array<char, 8> kSig = {'\x89', 'H', 'D', 'F', '\r', '\n', '\x1a', '\n'};
  return sig == kSig;
}

H5Id open_file_read(const std::filesystem::path& path) {
  quiet_hdf5();
  if (!path_exists(path)) fail(path.string() + ": no such file");
  if (!has_hdf5_signature(path)) fail(path.string() + ": not an HDF5 file (no HDF5 signature)");
  H5Id p = fapl(false);
  hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, p.get());
  if (f < 0) {  // already open in this process with other locking settings (e.g. by a writer)
    H5Id q = fapl(true);
    f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, q.get());
  }
  if (f < 0) fail(path.string() + ": cannot open HDF5 file for reading");
  return H5Id(f);
}

H5Id open_file_rdwr(const std::filesystem::path& path) {
  quiet_hdf5();
  if (!path_exists(path)) fail(path.string() + ": no such file");
  H5Id p = writer_fapl();
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDWR, p.get());
  if (f < 0) fail(path.string() + ": cannot open HDF5 file for writing (locked by another process, or not HDF5)");
  return H5Id(f);
}

H5Id create_file(const std::filesystem::path& path) {
  quiet_hdf5();
  H5Id p = writer_fapl();
  const hid_t f = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, p.get());
  if (f < 0) fail(path.string() + ": cannot create HDF5 file");
  return H5Id(f);
}

namespace {

/// The path libhdf5 knows an open object by ("/" for a file), cut to a printable excerpt.
std::string object_name(hid_t obj) {
  const ssize_t len = H5Iget_name(obj, nullptr, 0);
  if (len <= 0 || len > 4096) return "/";
  std::string name(static_cast<std::size_t>(len), '\0');
  H5Iget_name(obj, name.data(), name.size() + 1);
  return core::excerpt(name);
}

}  // namespace

bool exists(hid_t loc, const std::string& path) {
  check_object_header(loc, object_name(loc));
  std::size_t pos = (!path.empty() && path[0] == '/') ? 1 : 0;
  while (pos < path.size()) {
    std::size_t next = path.find('/', pos);
    if (next == std::string::npos) next = path.size();
    if (next > pos) {
      const std::string prefix = path.substr(0, next);
      if (H5Lexists(loc, prefix.c_str(), H5P_DEFAULT) <= 0) return false;
      if (H5Oexists_by_name(loc, prefix.c_str(), H5P_DEFAULT) <= 0) return false;
      // Every object on the path has its header checked before libhdf5 decodes more of it: the next
      // name is looked up in this group's local heap, and the caller reads the last object's attributes.
      H5Id obj(H5Oopen(loc, prefix.c_str(), H5P_DEFAULT));
      if (!obj.valid()) return false;
      check_object_header(obj.get(), prefix);
    }
    pos = next + 1;
  }
  return true;
}

H5Id open_group(hid_t loc, const std::string& path, const std::string& file) {
  if (!exists(loc, path)) fail(file + ": missing group " + path);
  const hid_t g = H5Gopen2(loc, path.c_str(), H5P_DEFAULT);
  if (g < 0) fail(file + ": " + path + " is not a group");
  return H5Id(g);
}

H5Id open_dataset(hid_t loc, const std::string& path, const std::string& file) {
  if (!exists(loc, path)) fail(file + ": missing dataset " + path);
  H5Id d(H5Dopen2(loc, path.c_str(), H5P_DEFAULT));
  if (!d.valid()) fail(file + ": " + path + " is not a dataset");
  check_storage(d.get(), file + ": " + path);
  return d;
}

void check_storage(hid_t dset, const std::string& where) {
  H5Id dcpl(H5Dget_create_plist(dset));
  H5Id type(H5Dget_type(dset));
  H5Id space(H5Dget_space(dset));
  if (!dcpl.valid() || !type.valid() || !space.valid()) fail(where + ": cannot read the dataset's layout (corrupt file?)");
  const H5D_layout_t layout = H5Pget_layout(dcpl.get());
  if (layout == H5D_CHUNKED) {  // libhdf5 allocates one whole chunk per read: its size is bounded like any read
    std::vector<hsize_t> chunk(H5S_MAX_RANK);
    const int rank = H5Pget_chunk(dcpl.get(), H5S_MAX_RANK, chunk.data());
    if (rank < 1) fail(where + ": cannot read the dataset's chunk shape (corrupt file?)");
    chunk.resize(static_cast<std::size_t>(rank));
    checked_values(dset, chunk, std::max<std::size_t>(H5Tget_size(type.get()), 1), where + ": chunk");
    return;  // the stored size of a chunked dataset is not checked: filters change it
  }
  if (layout != H5D_COMPACT && layout != H5D_CONTIGUOUS) return;
  const H5T_class_t cls = H5Tget_class(type.get());
  if (cls == H5T_VLEN || H5Tis_variable_str(type.get()) > 0) return;  // stored as heap references, not values
  const hssize_t n = H5Sget_simple_extent_npoints(space.get());
  const std::size_t size = H5Tget_size(type.get());
  const hsize_t stored = H5Dget_storage_size(dset);
  if (n < 0 || size == 0) fail(where + ": dataspace or type unreadable (corrupt file?)");
  const std::uint64_t values = static_cast<std::uint64_t>(n);
  const bool overflow = values > std::numeric_limits<std::uint64_t>::max() / size;
  const bool unwritten = layout == H5D_CONTIGUOUS && stored == 0;  // never written: reads the fill value
  if (overflow || (!unwritten && stored != values * size))
    fail(where + ": stores " + std::to_string(stored) + " bytes for " + std::to_string(values) + " values of " +
         std::to_string(size) + " bytes (corrupt file?)");
}

H5Id require_group(hid_t loc, const std::string& path) {
  if (exists(loc, path)) return H5Id(checked(H5Gopen2(loc, path.c_str(), H5P_DEFAULT), "H5Gopen " + path));
  H5Id lcpl(checked(H5Pcreate(H5P_LINK_CREATE), "H5Pcreate"));
  check(H5Pset_create_intermediate_group(lcpl.get(), 1), "H5Pset_create_intermediate_group");
  return H5Id(checked(H5Gcreate2(loc, path.c_str(), lcpl.get(), H5P_DEFAULT, H5P_DEFAULT), "H5Gcreate " + path));
}

std::vector<hsize_t> dims(hid_t dset) {
  H5Id s(checked(H5Dget_space(dset), "H5Dget_space"));
  const int nd = H5Sget_simple_extent_ndims(s.get());
  if (nd < 0) fail("HDF5 error: H5Sget_simple_extent_ndims");
  std::vector<hsize_t> d(static_cast<std::size_t>(nd));
  if (nd > 0) H5Sget_simple_extent_dims(s.get(), d.data(), nullptr);
  return d;
}

std::uint64_t read_limit_bytes(hid_t obj) {
  constexpr std::uint64_t kDeflateRatio = 1032, kSlack = std::uint64_t{1} << 20;
  H5Id f(H5Iget_file_id(obj));
  hsize_t size = 0;
  if (!f.valid() || H5Fget_filesize(f.get(), &size) < 0) return kSlack;
  const std::uint64_t cap = std::numeric_limits<std::uint64_t>::max() / (2 * kDeflateRatio);
  return kDeflateRatio * std::min<std::uint64_t>(size, cap) + kSlack;
}

std::size_t checked_values(hid_t obj, const std::vector<hsize_t>& dims, std::size_t elem_size, const std::string& where) {
  const std::uint64_t limit = read_limit_bytes(obj);
  const std::uint64_t max_values = limit / std::max<std::size_t>(elem_size, 1);
  std::uint64_t n = 1;
  for (hsize_t d : dims) {
    const std::uint64_t x = std::max<hsize_t>(d, 1);
    if (n > max_values / x) {
      std::string shape;
      for (hsize_t e : dims) {
        shape += '[';
        shape += std::to_string(e);
        shape += ']';
      }
      fail(where + ": shape " + shape + " claims more data than the file can hold (corrupt file?)");
    }
    n *= x;
  }
  return static_cast<std::size_t>(n);
}

H5T_class_t type_class(hid_t dset) {
  H5Id t(checked(H5Dget_type(dset), "H5Dget_type"));
  return H5Tget_class(t.get());
}

std::size_t type_size(hid_t dset) {
  H5Id t(checked(H5Dget_type(dset), "H5Dget_type"));
  return H5Tget_size(t.get());
}

void write_attr(hid_t obj, const std::string& name, const std::string& value) {
  H5Id t = vl_string_type();
  H5Id s = scalar_space();
  const char* p = value.c_str();
  write_attr_raw(obj, name, t.get(), s.get(), &p);
}

void write_attr(hid_t obj, const std::string& name, std::int64_t value) {
  H5Id s = scalar_space();
  write_attr_raw(obj, name, H5T_NATIVE_INT64, s.get(), &value);
}

void write_attr(hid_t obj, const std::string& name, double value) {
  H5Id s = scalar_space();
  write_attr_raw(obj, name, H5T_NATIVE_DOUBLE, s.get(), &value);
}

void write_attr_int32(hid_t obj, const std::string& name, const std::vector<std::int32_t>& value) {
  const hsize_t n = value.size();
  H5Id s(checked(H5Screate_simple(1, &n, nullptr), "H5Screate_simple"));
  write_attr_raw(obj, name, H5T_NATIVE_INT32, s.get(), value.data());
}

void write_attr_fixed_strings(hid_t obj, const std::string& name, const std::vector<std::string>& value) {
  std::size_t len = 1;
  for (const auto& v : value) len = std::max(len, v.size() + 1);
  H5Id t(checked(H5Tcopy(H5T_C_S1), "H5Tcopy"));
  check(H5Tset_size(t.get(), len), "H5Tset_size");
  check(H5Tset_strpad(t.get(), H5T_STR_NULLTERM), "H5Tset_strpad");
  check(H5Tset_cset(t.get(), H5T_CSET_ASCII), "H5Tset_cset");
  std::vector<char> buf(len * value.size(), '\0');
  for (std::size_t k = 0; k < value.size(); ++k) std::memcpy(&buf[k * len], value[k].data(), value[k].size());
  const hsize_t n = value.size();
  H5Id s(checked(H5Screate_simple(1, &n, nullptr), "H5Screate_simple"));
  write_attr_raw(obj, name, t.get(), s.get(), buf.data());
}

bool has_attr(hid_t obj, const std::string& name) { return H5Aexists(obj, name.c_str()) > 0; }

namespace {

/// An attribute's simple dataspace: its dimensions (empty for a scalar); throws for a null dataspace.
std::vector<hsize_t> attr_dims(hid_t attr, const std::string& name) {
  H5Id s(checked(H5Aget_space(attr), "H5Aget_space " + name));
  const int nd = H5Sget_simple_extent_ndims(s.get());
  if (nd < 0 || H5Sget_simple_extent_type(s.get()) == H5S_NULL) fail("attribute " + name + " has no data");
  std::vector<hsize_t> d(static_cast<std::size_t>(nd));
  if (nd > 0) H5Sget_simple_extent_dims(s.get(), d.data(), nullptr);
  return d;
}

/// Opens a numeric attribute holding exactly one value.
H5Id open_scalar_number_attr(hid_t obj, const std::string& name) {
  H5Id a(checked(H5Aopen(obj, name.c_str(), H5P_DEFAULT), "H5Aopen " + name));
  H5Id t(checked(H5Aget_type(a.get()), "H5Aget_type " + name));
  const H5T_class_t c = H5Tget_class(t.get());
  if (c != H5T_INTEGER && c != H5T_FLOAT) fail("attribute " + name + " is not a number");
  const std::vector<hsize_t> d = attr_dims(a.get(), name);
  for (hsize_t x : d)
    if (x != 1) fail("attribute " + name + " holds more than one value");
  return a;
}

}  // namespace

std::string read_attr_string(hid_t obj, const std::string& name) {
  H5Id a(checked(H5Aopen(obj, name.c_str(), H5P_DEFAULT), "H5Aopen " + name));
  H5Id ft(checked(H5Aget_type(a.get()), "H5Aget_type"));
  if (H5Tget_class(ft.get()) != H5T_STRING) fail("attribute " + name + " is not a string");
  H5Id s(checked(H5Aget_space(a.get()), "H5Aget_space"));
  const bool vl = H5Tis_variable_str(ft.get()) > 0;
  const std::size_t len = vl ? sizeof(char*) : H5Tget_size(ft.get());
  const std::size_t n = checked_values(a.get(), attr_dims(a.get(), name), len, "attribute " + name);
  if (vl) {
    H5Id mt = vl_string_type();
    std::vector<char*> p(n, nullptr);
    check(H5Aread(a.get(), mt.get(), p.data()), "H5Aread " + name);
    std::string out = p[0] ? p[0] : "";
    H5Dvlen_reclaim(mt.get(), s.get(), H5P_DEFAULT, p.data());
    return out;
  }
  if (len == 0) fail("attribute " + name + " has a string type of size 0");
  std::vector<char> buf(len * n + 1, '\0');
  check(H5Aread(a.get(), ft.get(), buf.data()), "H5Aread " + name);
  return std::string(buf.data(), strnlen(buf.data(), len));
}

std::optional<std::string> read_fixed_attr_string(hid_t obj, const std::string& name) {
  H5Id a(checked(H5Aopen(obj, name.c_str(), H5P_DEFAULT), "H5Aopen " + name));
  H5Id ft(checked(H5Aget_type(a.get()), "H5Aget_type"));
  if (H5Tget_class(ft.get()) != H5T_STRING) fail("attribute " + name + " is not a string");
  if (H5Tis_variable_str(ft.get()) != 0) return std::nullopt;
  return read_attr_string(obj, name);
}

std::int64_t read_attr_int(hid_t obj, const std::string& name) {
  H5Id a = open_scalar_number_attr(obj, name);
  std::int64_t v = 0;
  check(H5Aread(a.get(), H5T_NATIVE_INT64, &v), "H5Aread " + name);
  return v;
}

double read_attr_double(hid_t obj, const std::string& name) {
  H5Id a = open_scalar_number_attr(obj, name);
  double v = 0;
  check(H5Aread(a.get(), H5T_NATIVE_DOUBLE, &v), "H5Aread " + name);
  return v;
}

H5Id create_appendable(hid_t loc, const std::string& name, hid_t type, const std::vector<hsize_t>& row,
                       hsize_t chunk_rows, int deflate) {
  std::vector<hsize_t> cur{0}, max{H5S_UNLIMITED}, chunk{std::max<hsize_t>(chunk_rows, 1)};
  for (hsize_t r : row) {
    cur.push_back(r);
    max.push_back(r);
    chunk.push_back(std::max<hsize_t>(r, 1));
  }
  const int nd = static_cast<int>(cur.size());
  H5Id space(checked(H5Screate_simple(nd, cur.data(), max.data()), "H5Screate_simple " + name));
  H5Id dcpl(checked(H5Pcreate(H5P_DATASET_CREATE), "H5Pcreate"));
  check(H5Pset_chunk(dcpl.get(), nd, chunk.data()), "H5Pset_chunk " + name);
  if (deflate > 0) {
    check(H5Pset_shuffle(dcpl.get()), "H5Pset_shuffle");
    check(H5Pset_deflate(dcpl.get(), static_cast<unsigned>(deflate)), "H5Pset_deflate");
  }
  H5Id lcpl(checked(H5Pcreate(H5P_LINK_CREATE), "H5Pcreate"));
  check(H5Pset_create_intermediate_group(lcpl.get(), 1), "H5Pset_create_intermediate_group");
  return H5Id(checked(H5Dcreate2(loc, name.c_str(), type, space.get(), lcpl.get(), dcpl.get(), H5P_DEFAULT),
                      "H5Dcreate " + name));
}

void write_rows(hid_t dset, hid_t memtype, const void* buf, hsize_t start, hsize_t n_rows) {
  std::vector<hsize_t> d = dims(dset);
  if (d[0] < start + n_rows) {
    d[0] = start + n_rows;
    check(H5Dset_extent(dset, d.data()), "H5Dset_extent");
  }
  if (n_rows == 0) return;
  H5Id fs(checked(H5Dget_space(dset), "H5Dget_space"));
  std::vector<hsize_t> off(d.size(), 0), cnt = d;
  off[0] = start;
  cnt[0] = n_rows;
  check(H5Sselect_hyperslab(fs.get(), H5S_SELECT_SET, off.data(), nullptr, cnt.data(), nullptr), "select");
  H5Id ms(checked(H5Screate_simple(static_cast<int>(cnt.size()), cnt.data(), nullptr), "H5Screate_simple"));
  check(H5Dwrite(dset, memtype, ms.get(), fs.get(), H5P_DEFAULT, buf), "H5Dwrite");
}

namespace {

/// Reads the chunk dimensions into `chunk` (sized to the rank) and returns them times the value size, or 0
/// if they cannot be read, are zero, or exceed read_limit_bytes.
std::uint64_t chunk_byte_size(hid_t dset, hid_t dcpl, std::vector<hsize_t>& chunk) {
  H5Id type(H5Dget_type(dset));
  const std::uint64_t limit = read_limit_bytes(dset);
  std::uint64_t bytes = type.valid() ? H5Tget_size(type.get()) : 0;
  if (bytes == 0 || H5Pget_chunk(dcpl, static_cast<int>(chunk.size()), chunk.data()) !=
                        static_cast<int>(chunk.size()))
    return 0;
  for (hsize_t c : chunk) {
    if (c == 0 || bytes > limit / c) return 0;
    bytes *= c;
  }
  return bytes;
}

/// Where a chunk's bytes may lie: after the superblock and inside the file.
struct RawBounds {
  hsize_t begin = 0, end = 0;
};

/// The record of the chunk at `offset` as the chunk index holds it: it lies inside `bounds`, and an
/// unfiltered chunk stores exactly `chunk_bytes` (libhdf5 allocates the stored size and copies the chunk's
/// byte size into it; a chunk placed over the superblock made it copy past a buffer). An unallocated
/// chunk (no address, read as the fill value) fits.
bool chunk_record_fits(hid_t dset, const hsize_t* offset, std::uint64_t chunk_bytes, int n_filters,
                       RawBounds bounds) {
  unsigned filter_mask = 0;
  haddr_t addr = HADDR_UNDEF;
  hsize_t stored = 0;
  if (H5Dget_chunk_info_by_coord(dset, offset, &filter_mask, &addr, &stored) < 0) return false;
  if (addr == HADDR_UNDEF) return stored == 0;
  if (addr < bounds.begin || addr > bounds.end || stored > bounds.end - addr) return false;
  const unsigned all_skipped = n_filters >= 32 ? ~0u : (1u << n_filters) - 1u;
  const bool unfiltered = n_filters == 0 || (filter_mask & all_skipped) == all_skipped;
  return !unfiltered || stored == chunk_bytes;
}

}  // namespace

bool chunks_fit(hid_t dset, hsize_t first_row, hsize_t n_rows) {
  H5Id dcpl(H5Dget_create_plist(dset));
  if (!dcpl.valid()) return false;
  if (H5Pget_layout(dcpl.get()) != H5D_CHUNKED || n_rows == 0) return true;
  const std::vector<hsize_t> d = dims(dset);
  if (d.empty()) return false;
  std::vector<hsize_t> chunk(d.size(), 1);
  // libhdf5 allocates a whole chunk (its dimensions, not the dataset's, times the value size) to read a
  // part of one or to decompress it: a chunk no file of this size can fill is corrupt.
  const std::uint64_t chunk_bytes = chunk_byte_size(dset, dcpl.get(), chunk);
  const int n_filters = H5Pget_nfilters(dcpl.get());
  H5Id file(H5Iget_file_id(dset));
  RawBounds bounds;
  H5F_info2_t info;
  if (chunk_bytes == 0 || n_filters < 0 || !file.valid() || H5Fget_filesize(file.get(), &bounds.end) < 0 ||
      H5Fget_info2(file.get(), &info) < 0)
    return false;
  bounds.begin = info.super.super_size;
  // Every chunk the rows touch: first index along the rows, every index along the trailing dimensions.
  std::vector<hsize_t> at(d.size(), 0), first(d.size(), 0), last(d.size(), 0);
  first[0] = first_row / chunk[0];
  last[0] = (first_row + n_rows - 1) / chunk[0];
  for (std::size_t a = 1; a < d.size(); ++a) last[a] = d[a] ? (d[a] - 1) / chunk[a] : 0;
  at = first;
  for (std::size_t visited = 0; visited < (std::size_t{1} << 20); ++visited) {
    std::vector<hsize_t> offset(d.size());
    for (std::size_t a = 0; a < d.size(); ++a) offset[a] = at[a] * chunk[a];
    // A chunk the index cannot look up is as corrupt as one claiming more than the file: libhdf5 reads the
    // chunk's record (its stored size, up to 4 GB) on its own path and allocates that size first.
    if (!chunk_record_fits(dset, offset.data(), chunk_bytes, n_filters, bounds)) return false;
    std::size_t a = d.size();
    while (a-- > 0) {
      if (at[a] < last[a]) {
        ++at[a];
        break;
      }
      at[a] = first[a];
    }
    if (a == static_cast<std::size_t>(-1)) return true;
  }
  return true;  // more than 2^20 chunks per read: the rest is left to libhdf5
}
bool all_chunks_fit(hid_t dset) {
  const std::vector<hsize_t> d = dims(dset);
  return d.empty() || chunks_fit(dset, 0, d[0]);
}

bool read_rows(hid_t dset, hid_t memtype, void* buf, hsize_t start, hsize_t n_rows) {
  std::vector<hsize_t> d = dims(dset);
  if (d.empty()) {  // scalar dataset
    return start == 0 && n_rows == 1 && H5Dread(dset, memtype, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf) >= 0;
  }
  if (start + n_rows > d[0]) return false;
  if (n_rows == 0) return true;
  if (!chunks_fit(dset, start, n_rows)) return false;
  H5Id fs(H5Dget_space(dset));
  if (!fs.valid()) return false;
  std::vector<hsize_t> off(d.size(), 0), cnt = d;
  off[0] = start;
  cnt[0] = n_rows;
  if (H5Sselect_hyperslab(fs.get(), H5S_SELECT_SET, off.data(), nullptr, cnt.data(), nullptr) < 0) return false;
  H5Id ms(H5Screate_simple(static_cast<int>(cnt.size()), cnt.data(), nullptr));
  if (!ms.valid()) return false;
  return H5Dread(dset, memtype, ms.get(), fs.get(), H5P_DEFAULT, buf) >= 0;
}

void set_rows(hid_t dset, hsize_t n_rows) {
  std::vector<hsize_t> d = dims(dset);
  d[0] = n_rows;
  check(H5Dset_extent(dset, d.data()), "H5Dset_extent");
}

void write_string_dataset(hid_t loc, const std::string& name, const std::string& value) {
  H5Id t = vl_string_type();
  H5Id s = scalar_space();
  H5Id d(checked(H5Dcreate2(loc, name.c_str(), t.get(), s.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                 "H5Dcreate " + name));
  const char* p = value.c_str();
  H5Id x = small_transfer();
  check(H5Dwrite(d.get(), t.get(), H5S_ALL, H5S_ALL, x.get(), &p), "H5Dwrite " + name);
}

H5Id small_transfer() {
  // A variable-length string write goes through a type-conversion buffer that HDF5 callocs at its default
  // size (1 MiB) on every H5Dwrite: writing the /parameters tree (hundreds of small strings) spent 75% of
  // its ~0.2 s zeroing those buffers. 4 kB holds any small array of string pointers.
  H5Id x(checked(H5Pcreate(H5P_DATASET_XFER), "H5Pcreate"));
  check(H5Pset_buffer(x.get(), 4096, nullptr, nullptr), "H5Pset_buffer");
  return x;
}

std::string read_string_dataset(hid_t dset) {
  H5Id ft(checked(H5Dget_type(dset), "H5Dget_type"));
  if (H5Tget_class(ft.get()) != H5T_STRING) fail("dataset is not a string");
  H5Id s(checked(H5Dget_space(dset), "H5Dget_space"));
  if (H5Sget_simple_extent_npoints(s.get()) != 1) fail("string dataset is not scalar");
  if (H5Tis_variable_str(ft.get()) > 0) {
    check_vl_strings(dset, 1, "string dataset");
    H5Id mt = vl_string_type();
    char* p = nullptr;
    check(H5Dread(dset, mt.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, &p), "H5Dread string");
    std::string out = p ? p : "";
    H5Dvlen_reclaim(mt.get(), s.get(), H5P_DEFAULT, &p);
    return out;
  }
  const std::size_t len = H5Tget_size(ft.get());
  if (len == 0) fail("string dataset has a type of size 0");
  checked_values(dset, {1}, len, "string dataset");
  std::vector<char> buf(len + 1, '\0');
  check(H5Dread(dset, ft.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, buf.data()), "H5Dread string");
  return std::string(buf.data(), strnlen(buf.data(), len));
}

void hard_link(hid_t loc, const std::string& target, const std::string& link) {
  check(H5Lcreate_hard(loc, target.c_str(), loc, link.c_str(), H5P_DEFAULT, H5P_DEFAULT),
        "H5Lcreate_hard " + link + " -> " + target);
}

}  // namespace creepkit::io::detail
