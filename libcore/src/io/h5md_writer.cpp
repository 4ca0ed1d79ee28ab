#include "creepkit/io/h5md_writer.hpp"

#include "creepkit/io/atomic_file.hpp"

#include "creepkit/version.hpp"
#include "h5_detail.hpp"
#include "h5_group_links.hpp"
#include "h5_json.hpp"
#include "trajectory_layout.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>

namespace creepkit::io {

using namespace detail;  // NOLINT: private layer of this library

namespace {

constexpr hsize_t kSeriesChunk = 1024;
constexpr hsize_t kCellChunk = 256;
constexpr hsize_t kContactChunk = 16384;

// Deflate only where a chunk holds exactly one frame (the per-grain arrays): such a chunk is written once.
// A chunk that collects many appended rows (series, cell, contacts) is rewritten at every append, and a
// filtered chunk that changes size moves: HDF5 frees its old space and may hand it to the next allocation
// before the metadata pointing there is flushed, so a kill at that moment leaves a chunk the file can no
// longer inflate. Unfiltered chunks are rewritten in place with their old bytes unchanged.
// A file written whole under a temporary name (a packing) is never seen half-written: all of it is deflated.
int filter_level(hsize_t chunk_rows, const H5mdWriterOptions& o) {
  return (chunk_rows == 1 || !o.crash_safe) ? o.deflate : 0;
}

H5Id appendable(hid_t loc, const std::string& name, hid_t type, const std::vector<hsize_t>& row,
                hsize_t chunk_rows, const H5mdWriterOptions& o) {
  return detail::create_appendable(loc, name, type, row, chunk_rows, filter_level(chunk_rows, o));
}

std::string grains_message(const std::string& file, const std::string& what) { return file + ": " + what; }

}  // namespace

struct H5mdWriter::Impl {
  // One /observables series: its step, time and value datasets and the rows written so far.
  struct Series {
    H5Id step, time, value;
    bool tensor = false;
    hsize_t rows = 0;
  };

  std::filesystem::path path;
  std::string file;  // path as string for messages
  H5mdLayout layout;
  H5mdWriterOptions options;
  H5Id h5;
  H5Id pos_value, pos_step, pos_time, orient_value, image_value, id_value, edges_value;
  H5Id frame_h, frame_rot, frame_kind;
  H5Id c_offset, c_stored, c_pairs, c_volume, c_force;
  std::map<std::string, H5Id> obs;
  H5Id macro_step, macro_time, macro_h;
  hsize_t macro_rows = 0;
  std::map<std::string, Series> series;
  std::int64_t frames = 0;
  std::int64_t contacts_total = 0;
  bool closed = false;

  hid_t f() const { return h5.get(); }
  void check_open() const {
    if (closed || !h5.valid()) throw std::logic_error(file + ": H5mdWriter used after close()");
  }

  void create_layout(const nlohmann::json& parameters) {
    const auto n = static_cast<hsize_t>(layout.n_grains);
    write_attr(f(), "complete", std::int64_t{0});
    {
      H5Id g = require_group(f(), "/h5md");
      write_attr_int32(g.get(), "version", {1, 1});
      H5Id a = require_group(f(), "/h5md/author");
      write_attr(a.get(), "name", options.author);
      H5Id c = require_group(f(), "/h5md/creator");
      write_attr(c.get(), "name", std::string("creepkit"));
      write_attr(c.get(), "version", std::string(creepkit::kVersion));
    }
    require_group(f(), kGrains);
    pos_value = appendable(f(), std::string(kPosition) + "/value", H5T_IEEE_F64LE, {n, 3}, 1, options);
    write_attr(pos_value.get(), "creepkit_unit", std::string("d_p"));
    pos_step = appendable(f(), std::string(kPosition) + "/step", H5T_STD_I64LE, {}, kSeriesChunk, options);
    pos_time = appendable(f(), std::string(kPosition) + "/time", H5T_IEEE_F64LE, {}, kSeriesChunk, options);
    write_attr(pos_time.get(), "creepkit_unit", std::string("t_0"));
    const std::string ps = std::string(kPosition) + "/step", pt = std::string(kPosition) + "/time";
    auto link_time = [&](const std::string& group) {
      hard_link(f(), ps, group + "/step");
      hard_link(f(), pt, group + "/time");
    };
    {
      H5Id box = require_group(f(), kBox);
      write_attr(box.get(), "dimension", std::int64_t{3});
      write_attr_fixed_strings(box.get(), "boundary", {"periodic", "periodic", "periodic"});
    }
    edges_value = appendable(f(), std::string(kEdges) + "/value", H5T_IEEE_F64LE, {3, 3}, kCellChunk, options);
    write_attr(edges_value.get(), "creepkit_unit", std::string("d_p"));
    link_time(kEdges);
    id_value = appendable(f(), std::string(kId) + "/value", H5T_STD_I64LE, {n}, 1, options);
    link_time(kId);
    if (layout.orientation) {
      orient_value = appendable(f(), std::string(kOrientation) + "/value", H5T_IEEE_F64LE, {n, 4}, 1, options);
      write_attr(orient_value.get(), "creepkit_convention", std::string("unit quaternion (w,x,y,z), body to lab"));
      link_time(kOrientation);
    }
    if (layout.image) {
      image_value = appendable(f(), std::string(kImage) + "/value", H5T_STD_I32LE, {n, 3}, 1, options);
      link_time(kImage);
    }
    {
      H5Id ck = require_group(f(), kCreepkit);
      write_attr(ck.get(), "format_version", kTrajectoryFormatVersion);
    }
    frame_h = appendable(f(), std::string(kFrames) + "/h", H5T_IEEE_F64LE, {3, 3}, kCellChunk, options);
    write_attr(frame_h.get(), "creepkit_unit", std::string("d_p"));
    write_attr(frame_h.get(), "creepkit_convention", std::string("h[f][row][col], columns = lattice vectors, simulation frame"));
    frame_rot = appendable(f(), std::string(kFrames) + "/rotation", H5T_IEEE_F64LE, {3, 3}, kCellChunk, options);
    write_attr(frame_rot.get(), "creepkit_convention", std::string("Q[f][row][col]: r_simulation = Q r_file"));
    frame_kind = appendable(f(), std::string(kFrames) + "/kind", H5T_STD_U8LE, {}, kSeriesChunk, options);
    write_attr(frame_kind.get(), "creepkit_convention", std::string("bitmask: 1 start, 2 log, 4 uniform, 8 requested"));
    link_time(kFrames);
    if (layout.contacts) {
      const std::string c = kContacts;
      c_offset = appendable(f(), c + "/offset", H5T_STD_I64LE, {}, kSeriesChunk, options);
      const std::int64_t zero = 0;
      write_rows(c_offset.get(), H5T_NATIVE_INT64, &zero, 0, 1);
      c_stored = appendable(f(), c + "/stored", H5T_STD_U8LE, {}, kSeriesChunk, options);
      c_pairs = appendable(f(), c + "/pairs", H5T_STD_I64LE, {2}, kContactChunk, options);
      write_attr(c_pairs.get(), "creepkit_convention", std::string("grain ids (i, j), id_i < id_j"));
      c_volume = appendable(f(), c + "/volume", H5T_IEEE_F64LE, {}, kContactChunk, options);
      write_attr(c_volume.get(), "creepkit_unit", std::string("d_p^3"));
      c_force = appendable(f(), c + "/force", H5T_IEEE_F64LE, {3}, kContactChunk, options);
      write_attr(c_force.get(), "creepkit_unit", std::string("Y d_p^2"));
      write_attr(c_force.get(), "creepkit_convention", std::string("F_{i<-j}, force on i due to j, simulation frame"));
    }
    for (const auto& o : layout.observables) {
      const std::string g = std::string(kObservables) + "/" + o.name;
      std::vector<hsize_t> row;
      if (o.tensor) row = {3, 3};
      H5Id v = appendable(f(), g + "/value", H5T_IEEE_F64LE, row, o.tensor ? kCellChunk : kSeriesChunk, options);
      if (!o.unit.empty()) write_attr(v.get(), "creepkit_unit", o.unit);
      if (o.tensor) write_attr(v.get(), "creepkit_convention", std::string("triangular (file) frame: Q^T T Q"));
      link_time(g);
      obs.emplace(o.name, std::move(v));
    }
    {
      nlohmann::json p = parameters;
      p["format_version"] = kTrajectoryFormatVersion;
      p["creepkit_version"] = std::string(creepkit::kVersion);
      p["git_commit"] = std::string(creepkit::kGitCommit);
      p["command_line"] = options.command_line;
      H5Id g = require_group(f(), kParameters);
      write_json_group(g.get(), p);
    }
    H5Fflush(f(), H5F_SCOPE_GLOBAL);
  }

  void open_layout() {
    auto ds = [&](const std::string& p) { return open_dataset(f(), p, file); };
    if (!exists(f(), kCreepkit) || !exists(f(), std::string(kFrames) + "/h"))
      throw std::runtime_error(file + ": not a creepkit trajectory (missing /creepkit/frames/h)");
    pos_value = ds(std::string(kPosition) + "/value");
    pos_step = ds(std::string(kPosition) + "/step");
    pos_time = ds(std::string(kPosition) + "/time");
    edges_value = ds(std::string(kEdges) + "/value");
    id_value = ds(std::string(kId) + "/value");
    frame_h = ds(std::string(kFrames) + "/h");
    frame_rot = ds(std::string(kFrames) + "/rotation");
    frame_kind = ds(std::string(kFrames) + "/kind");
    const std::vector<hsize_t> d = dims(pos_value.get());
    if (d.size() != 3 || d[2] != 3) throw std::runtime_error(file + ": position/value is not [F][N][3]");
    layout.n_grains = static_cast<std::int64_t>(d[1]);
    layout.orientation = exists(f(), std::string(kOrientation) + "/value");
    if (layout.orientation) orient_value = ds(std::string(kOrientation) + "/value");
    layout.image = exists(f(), std::string(kImage) + "/value");
    if (layout.image) image_value = ds(std::string(kImage) + "/value");
    layout.contacts = exists(f(), kContacts);
    if (layout.contacts) {
      const std::string c = kContacts;
      c_offset = ds(c + "/offset");
      c_stored = ds(c + "/stored");
      c_pairs = ds(c + "/pairs");
      c_volume = ds(c + "/volume");
      c_force = ds(c + "/force");
    }
    layout.observables.clear();
    if (exists(f(), kObservables)) {
      H5Id g = open_group(f(), kObservables, file);
      for (const std::string& name : group_link_names(g.get(), file + ": " + kObservables)) {
        H5Id v = ds(std::string(kObservables) + "/" + name + "/value");
        ObservableSpec spec{name, has_attr(v.get(), "creepkit_unit") ? read_attr_string(v.get(), "creepkit_unit") : "",
                            dims(v.get()).size() == 3};
        layout.observables.push_back(spec);
        obs.emplace(name, std::move(v));
      }
    }
    if (exists(f(), std::string(kMacro) + "/h")) {
      macro_step = ds(std::string(kMacro) + "/step");
      macro_time = ds(std::string(kMacro) + "/time");
      macro_h = ds(std::string(kMacro) + "/h");
      macro_rows = std::min({dims(macro_step.get())[0], dims(macro_time.get())[0], dims(macro_h.get())[0]});
    }
    if (exists(f(), kSeries)) {
      H5Id g = open_group(f(), kSeries, file);
      for (const std::string& name : group_link_names(g.get(), file + ": " + kSeries)) {
        const std::string base = std::string(kSeries) + "/" + name;
        Series s;
        s.step = ds(base + "/step");
        s.time = ds(base + "/time");
        s.value = ds(base + "/value");
        s.tensor = dims(s.value.get()).size() == 3;
        s.rows = std::min({dims(s.step.get())[0], dims(s.time.get())[0], dims(s.value.get())[0]});
        series.emplace(name, std::move(s));
      }
    }
    // A writer killed mid-frame may leave some per-frame datasets one row longer: use the common length.
    std::vector<hid_t> per_frame = {pos_value.get(), pos_step.get(), pos_time.get(), edges_value.get(),
                                    id_value.get(), frame_h.get(), frame_rot.get(), frame_kind.get()};
    if (layout.orientation) per_frame.push_back(orient_value.get());
    if (layout.image) per_frame.push_back(image_value.get());
    if (layout.contacts) per_frame.push_back(c_stored.get());
    for (const auto& [name, v] : obs) per_frame.push_back(v.get());
    hsize_t nf = dims(pos_value.get())[0];
    for (hid_t h : per_frame) nf = std::min(nf, dims(h)[0]);
    if (layout.contacts) nf = std::min(nf, dims(c_offset.get())[0] - 1);
    // A writer killed inside append() can leave a dataset extent that counts a row whose data never
    // reached the file: drop trailing frames until every per-frame row (and its contacts) reads back.
    while (nf > 0 && !frame_readable(per_frame, nf - 1)) --nf;
    frames = static_cast<std::int64_t>(nf);
    truncate(frames);
  }

  static bool row_readable(hid_t d, hsize_t row) {
    const std::vector<hsize_t> dd = dims(d);
    hsize_t per_row = 1;
    for (std::size_t k = 1; k < dd.size(); ++k) per_row *= dd[k];
    std::vector<double> buf(static_cast<std::size_t>(per_row));
    return read_rows(d, H5T_NATIVE_DOUBLE, buf.data(), row, 1);
  }

  bool frame_readable(const std::vector<hid_t>& per_frame, hsize_t f) const {
    for (hid_t h : per_frame)
      if (!row_readable(h, f)) return false;
    if (!layout.contacts) return true;
    std::int64_t lo = 0, hi = 0;
    if (!read_rows(c_offset.get(), H5T_NATIVE_INT64, &lo, f, 1) || !read_rows(c_offset.get(), H5T_NATIVE_INT64, &hi, f + 1, 1))
      return false;
    if (hi < lo || static_cast<hsize_t>(hi) > dims(c_pairs.get())[0]) return false;
    return hi == lo || (row_readable(c_pairs.get(), static_cast<hsize_t>(hi - 1)) &&
                        row_readable(c_volume.get(), static_cast<hsize_t>(hi - 1)) &&
                        row_readable(c_force.get(), static_cast<hsize_t>(hi - 1)));
  }

  std::int64_t read_i64(hid_t d, hsize_t row) const {
    std::int64_t v = 0;
    if (!read_rows(d, H5T_NATIVE_INT64, &v, row, 1)) throw std::runtime_error(file + ": cannot read row " + std::to_string(row));
    return v;
  }

  static hsize_t rows_up_to_step(hid_t step, hsize_t rows, bool keep_none, std::int64_t last) {
    if (keep_none || rows == 0) return 0;
    std::vector<std::int64_t> s(rows);
    read_rows(step, H5T_NATIVE_INT64, s.data(), 0, rows);
    hsize_t k = 0;
    while (k < rows && s[k] <= last) ++k;
    return k;
  }

  void truncate(std::int64_t n) {
    const auto nf = static_cast<hsize_t>(n);
    std::vector<hid_t> per_frame = {pos_value.get(), pos_step.get(), pos_time.get(), edges_value.get(),
                                    id_value.get(), frame_h.get(), frame_rot.get(), frame_kind.get()};
    if (layout.orientation) per_frame.push_back(orient_value.get());
    if (layout.image) per_frame.push_back(image_value.get());
    if (layout.contacts) per_frame.push_back(c_stored.get());
    for (const auto& [name, v] : obs) per_frame.push_back(v.get());
    const std::int64_t last = n > 0 ? read_i64(pos_step.get(), nf - 1) : 0;
    for (hid_t h : per_frame) set_rows(h, nf);
    if (layout.contacts) {
      set_rows(c_offset.get(), nf + 1);
      contacts_total = read_i64(c_offset.get(), nf);
      const auto c = static_cast<hsize_t>(contacts_total);
      set_rows(c_pairs.get(), c);
      set_rows(c_volume.get(), c);
      set_rows(c_force.get(), c);
    }
    if (macro_step.valid()) {
      macro_rows = rows_up_to_step(macro_step.get(), macro_rows, n == 0, last);
      for (hid_t h : {macro_step.get(), macro_time.get(), macro_h.get()}) set_rows(h, macro_rows);
    }
    for (auto& [name, s] : series) {
      s.rows = rows_up_to_step(s.step.get(), s.rows, n == 0, last);
      for (hid_t h : {s.step.get(), s.time.get(), s.value.get()}) set_rows(h, s.rows);
    }
    frames = n;
    H5Fflush(f(), H5F_SCOPE_GLOBAL);
  }

  Series& require_series(const std::string& name, const std::string& unit, bool tensor) {
    auto it = series.find(name);
    if (it == series.end()) {
      if (name.empty() || name.find('/') != std::string::npos)
        throw std::invalid_argument(file + ": series name '" + name + "' is empty or contains '/'");
      const std::string base = std::string(kSeries) + "/" + name;
      Series s;
      s.tensor = tensor;
      s.step = appendable(f(), base + "/step", H5T_STD_I64LE, {}, kSeriesChunk, options);
      s.time = appendable(f(), base + "/time", H5T_IEEE_F64LE, {}, kSeriesChunk, options);
      write_attr(s.time.get(), "creepkit_unit", std::string("t_0"));
      std::vector<hsize_t> row;
      if (tensor) row = {3, 3};
      s.value = appendable(f(), base + "/value", H5T_IEEE_F64LE, row, tensor ? kCellChunk : kSeriesChunk,
                                  options);
      if (!unit.empty()) write_attr(s.value.get(), "creepkit_unit", unit);
      it = series.emplace(name, std::move(s)).first;
    }
    if (it->second.tensor != tensor)
      throw std::invalid_argument(file + ": series '" + name + "' holds " + (it->second.tensor ? "3x3" : "scalar") +
                                  " values, got a " + (tensor ? "3x3" : "scalar"));
    return it->second;
  }

  // Frame fr, about to be appended as frame `frames`, is refused with `what`.
  [[noreturn]] void frame_error(const core::Frame& fr, const std::string& what) const {
    throw std::invalid_argument(grains_message(file, "frame " + std::to_string(frames) + " (step " +
                                                         std::to_string(fr.step) + "): " + what));
  }

  // Throws std::invalid_argument unless fr and its observables fit the layout.
  void check_frame(const core::Frame& fr, const std::map<std::string, ObservableValue>& observables) const {
    const auto n = static_cast<std::size_t>(layout.n_grains);
    if (fr.position.size() != n) frame_error(fr, std::to_string(fr.position.size()) + " positions, the file has N = " + std::to_string(n));
    if (fr.id.size() != n) frame_error(fr, std::to_string(fr.id.size()) + " ids, expected N = " + std::to_string(n));
    if (layout.orientation && fr.orientation.size() != n)
      frame_error(fr, std::to_string(fr.orientation.size()) + " orientations, expected N = " + std::to_string(n));
    if (!layout.orientation && fr.has_orientation()) frame_error(fr, "frame has orientations but the layout has none");
    if (layout.image && fr.image.size() != n) frame_error(fr, std::to_string(fr.image.size()) + " image counters, expected N = " + std::to_string(n));
    if (!layout.image && fr.has_image()) frame_error(fr, "frame has image counters but the layout has none");
    if (!layout.contacts && fr.contacts) frame_error(fr, "frame has contacts but the layout has none");
    if (!std::isfinite(fr.time)) frame_error(fr, "time is not finite");
    {
      std::vector<std::int64_t> ids = fr.id;
      std::sort(ids.begin(), ids.end());
      const auto dup = std::adjacent_find(ids.begin(), ids.end());
      if (dup != ids.end()) frame_error(fr, "duplicated grain id " + std::to_string(*dup));
    }
    for (std::size_t i = 0; i < n; ++i)
      if (!fr.position[i].allFinite()) frame_error(fr, "position of grain index " + std::to_string(i) + " is not finite");
    if (observables.size() != obs.size()) frame_error(fr, std::to_string(observables.size()) + " observables given, the layout has " + std::to_string(obs.size()));
    for (const auto& spec : layout.observables) {
      auto it = observables.find(spec.name);
      if (it == observables.end()) frame_error(fr, "observable '" + spec.name + "' missing");
      if (std::holds_alternative<Eigen::Matrix3d>(it->second) != spec.tensor)
        frame_error(fr, "observable '" + spec.name + "' must be " + (spec.tensor ? "a 3x3 tensor" : "a scalar"));
    }
  }

  // Frame fr's contacts at row `row` (their offsets index the pair datasets).
  void write_contacts(const core::Frame& fr, hsize_t row) {
    const auto n = static_cast<std::size_t>(layout.n_grains);
    std::vector<std::int64_t> pairs;
    std::vector<double> vol, force;
    const std::uint8_t stored = fr.contacts ? 1 : 0;
    if (fr.contacts) {
      const auto& cs = *fr.contacts;
      pairs.reserve(2 * cs.size());
      vol.reserve(cs.size());
      force.reserve(3 * cs.size());
      for (std::size_t k = 0; k < cs.size(); ++k) {
        const auto& c = cs[k];
        if (c.i < 0 || c.j < 0 || static_cast<std::size_t>(c.i) >= n || static_cast<std::size_t>(c.j) >= n)
          frame_error(fr, "contact " + std::to_string(k) + " has index (" + std::to_string(c.i) + ", " + std::to_string(c.j) + ") outside [0, N)");
        if (!(fr.id[c.i] < fr.id[c.j]))
          frame_error(fr, "contact " + std::to_string(k) + " has id_i = " + std::to_string(fr.id[c.i]) + " >= id_j = " + std::to_string(fr.id[c.j]) + " (must be id_i < id_j)");
        pairs.push_back(fr.id[c.i]);
        pairs.push_back(fr.id[c.j]);
        vol.push_back(c.volume);
        for (int a = 0; a < 3; ++a) force.push_back(c.force[a]);
      }
    }
    const auto start = static_cast<hsize_t>(contacts_total);
    const auto nc = static_cast<hsize_t>(vol.size());
    write_rows(c_pairs.get(), H5T_NATIVE_INT64, pairs.data(), start, nc);
    write_rows(c_volume.get(), H5T_NATIVE_DOUBLE, vol.data(), start, nc);
    write_rows(c_force.get(), H5T_NATIVE_DOUBLE, force.data(), start, nc);
    contacts_total += static_cast<std::int64_t>(nc);
    write_rows(c_offset.get(), H5T_NATIVE_INT64, &contacts_total, row + 1, 1);
    write_rows(c_stored.get(), H5T_NATIVE_UINT8, &stored, row, 1);
  }
};

H5mdWriter::H5mdWriter(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
H5mdWriter::H5mdWriter(H5mdWriter&&) noexcept = default;
H5mdWriter& H5mdWriter::operator=(H5mdWriter&&) noexcept = default;
H5mdWriter::~H5mdWriter() = default;

H5mdWriter H5mdWriter::create(const std::filesystem::path& path, const H5mdLayout& layout,
                              const nlohmann::json& parameters, const H5mdWriterOptions& options) {
  const std::string file = path.string();
  if (layout.n_grains < 1)
    throw std::invalid_argument(file + ": n_grains = " + std::to_string(layout.n_grains) + ", must be >= 1");
  if (options.deflate < 0 || options.deflate > 9)
    throw std::invalid_argument(file + ": deflate level " + std::to_string(options.deflate) + " outside 0..9");
  if (!parameters.is_object()) throw std::invalid_argument(file + ": parameters must be a JSON object");
  std::set<std::string> names;
  for (const auto& o : layout.observables) {
    if (o.name.empty() || o.name.find('/') != std::string::npos)
      throw std::invalid_argument(file + ": observable name '" + o.name + "' is empty or contains '/'");
    if (!names.insert(o.name).second) throw std::invalid_argument(file + ": observable '" + o.name + "' declared twice");
  }
  auto impl = std::make_unique<Impl>();
  impl->path = path;
  impl->file = file;
  impl->layout = layout;
  impl->options = options;
  // Built under a temporary name and renamed onto `path` once the empty layout is flushed: a process
  // killed while the layout is written (tens of datasets, ~0.2 s, longer on a loaded machine) leaves no
  // half-made file at `path`, only the temporary, which the destructor of AtomicFile removes on errors.
  AtomicFile tmp(path);
  impl->h5 = create_file(tmp.temp_path());
  impl->create_layout(parameters);
  tmp.commit();
  return H5mdWriter(std::move(impl));
}

H5mdWriter H5mdWriter::open_append(const std::filesystem::path& path, const H5mdWriterOptions& options) {
  auto impl = std::make_unique<Impl>();
  impl->path = path;
  impl->file = path.string();
  impl->options = options;
  impl->h5 = open_file_rdwr(path);
  impl->open_layout();
  write_attr(impl->f(), "complete", std::int64_t{0});
  H5Fflush(impl->f(), H5F_SCOPE_GLOBAL);
  return H5mdWriter(std::move(impl));
}

void H5mdWriter::append(const core::Frame& fr, const std::map<std::string, ObservableValue>& observables) {
  Impl& m = *impl_;
  m.check_open();
  const std::string& file = m.file;
  const auto n = static_cast<std::size_t>(m.layout.n_grains);
  m.check_frame(fr, observables);

  const Eigen::Matrix3d& h = fr.cell.h();
  const Eigen::Matrix3d q = fr.cell.rotation_from_triangular();
  const Eigen::Matrix3d h_tri = fr.cell.triangular_gauge().h();
  const auto row = static_cast<hsize_t>(m.frames);

  if (m.layout.contacts) m.write_contacts(fr, row);  // first: their offsets index the pair datasets

  {
    std::vector<double> buf(3 * n);
    for (std::size_t i = 0; i < n; ++i) {
      const Eigen::Vector3d r = rotate(q, fr.position[i], true);
      for (int a = 0; a < 3; ++a) buf[3 * i + a] = r[a];
    }
    write_rows(m.pos_value.get(), H5T_NATIVE_DOUBLE, buf.data(), row, 1);
  }
  write_rows(m.id_value.get(), H5T_NATIVE_INT64, fr.id.data(), row, 1);
  if (m.layout.orientation) {
    std::vector<double> buf(4 * n);
    for (std::size_t i = 0; i < n; ++i) {
      const Eigen::Quaterniond qt = rotate(q, fr.orientation[i], true);
      buf[4 * i + 0] = qt.w();
      buf[4 * i + 1] = qt.x();
      buf[4 * i + 2] = qt.y();
      buf[4 * i + 3] = qt.z();
    }
    write_rows(m.orient_value.get(), H5T_NATIVE_DOUBLE, buf.data(), row, 1);
  }
  if (m.layout.image) {
    std::vector<std::int32_t> buf(3 * n);
    for (std::size_t i = 0; i < n; ++i)
      for (int a = 0; a < 3; ++a) buf[3 * i + a] = fr.image[i][a];
    write_rows(m.image_value.get(), H5T_NATIVE_INT32, buf.data(), row, 1);
  }
  auto write_matrix = [&](hid_t d, const Eigen::Matrix3d& a) {
    double buf[9];
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) buf[3 * r + c] = a(r, c);
    write_rows(d, H5T_NATIVE_DOUBLE, buf, row, 1);
  };
  write_matrix(m.edges_value.get(), h_tri.transpose());
  write_matrix(m.frame_h.get(), h);
  write_matrix(m.frame_rot.get(), q);
  write_rows(m.frame_kind.get(), H5T_NATIVE_UINT8, &fr.kind, row, 1);
  for (const auto& spec : m.layout.observables) {
    const ObservableValue& v = observables.at(spec.name);
    if (spec.tensor) {
      const Eigen::Matrix3d t = std::get<Eigen::Matrix3d>(v);
      const Eigen::Matrix3d t_tri = q.transpose() * t * q;
      write_matrix(m.obs.at(spec.name).get(), t_tri);
    } else {
      const double x = std::get<double>(v);
      write_rows(m.obs.at(spec.name).get(), H5T_NATIVE_DOUBLE, &x, row, 1);
    }
  }
  write_rows(m.pos_time.get(), H5T_NATIVE_DOUBLE, &fr.time, row, 1);
  write_rows(m.pos_step.get(), H5T_NATIVE_INT64, &fr.step, row, 1);
  ++m.frames;
  if (H5Fflush(m.f(), H5F_SCOPE_GLOBAL) < 0) throw std::runtime_error(file + ": H5Fflush failed");
}

void H5mdWriter::append_macro(std::int64_t step, double time, const core::Cell& cell) {
  Impl& m = *impl_;
  m.check_open();
  if (!m.macro_step.valid()) {
    const std::string b = kMacro;
    m.macro_step = appendable(m.f(), b + "/step", H5T_STD_I64LE, {}, kSeriesChunk, m.options);
    m.macro_time = appendable(m.f(), b + "/time", H5T_IEEE_F64LE, {}, kSeriesChunk, m.options);
    write_attr(m.macro_time.get(), "creepkit_unit", std::string("t_0"));
    m.macro_h = appendable(m.f(), b + "/h", H5T_IEEE_F64LE, {3, 3}, kCellChunk, m.options);
    write_attr(m.macro_h.get(), "creepkit_unit", std::string("d_p"));
    write_attr(m.macro_h.get(), "creepkit_convention", std::string("h[k][row][col], columns = lattice vectors, simulation frame"));
  }
  double buf[9];
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) buf[3 * r + c] = cell.h()(r, c);
  write_rows(m.macro_h.get(), H5T_NATIVE_DOUBLE, buf, m.macro_rows, 1);
  write_rows(m.macro_time.get(), H5T_NATIVE_DOUBLE, &time, m.macro_rows, 1);
  write_rows(m.macro_step.get(), H5T_NATIVE_INT64, &step, m.macro_rows, 1);
  ++m.macro_rows;
}

void H5mdWriter::append_series(const std::string& name, const std::string& unit, std::int64_t step, double time,
                               double value) {
  impl_->check_open();
  Impl::Series& s = impl_->require_series(name, unit, false);
  write_rows(s.value.get(), H5T_NATIVE_DOUBLE, &value, s.rows, 1);
  write_rows(s.time.get(), H5T_NATIVE_DOUBLE, &time, s.rows, 1);
  write_rows(s.step.get(), H5T_NATIVE_INT64, &step, s.rows, 1);
  ++s.rows;
}

void H5mdWriter::append_series(const std::string& name, const std::string& unit, std::int64_t step, double time,
                               const Eigen::Matrix3d& value) {
  impl_->check_open();
  Impl::Series& s = impl_->require_series(name, unit, true);
  double buf[9];
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) buf[3 * r + c] = value(r, c);
  write_rows(s.value.get(), H5T_NATIVE_DOUBLE, buf, s.rows, 1);
  write_rows(s.time.get(), H5T_NATIVE_DOUBLE, &time, s.rows, 1);
  write_rows(s.step.get(), H5T_NATIVE_INT64, &step, s.rows, 1);
  ++s.rows;
}

void H5mdWriter::truncate_to_frames(std::int64_t n_frames) {
  impl_->check_open();
  if (n_frames < 0 || n_frames > impl_->frames)
    throw std::invalid_argument(impl_->file + ": cannot truncate to " + std::to_string(n_frames) +
                                " frames, the file has " + std::to_string(impl_->frames));
  impl_->truncate(n_frames);
}

std::int64_t H5mdWriter::n_frames() const { return impl_->frames; }
const H5mdLayout& H5mdWriter::layout() const { return impl_->layout; }
const std::filesystem::path& H5mdWriter::path() const { return impl_->path; }

void H5mdWriter::flush() {
  impl_->check_open();
  if (H5Fflush(impl_->f(), H5F_SCOPE_GLOBAL) < 0) throw std::runtime_error(impl_->file + ": H5Fflush failed");
}

void H5mdWriter::close() {
  if (!impl_ || impl_->closed) return;
  Impl& m = *impl_;
  write_attr(m.f(), "complete", std::int64_t{1});
  if (H5Fflush(m.f(), H5F_SCOPE_GLOBAL) < 0) throw std::runtime_error(m.file + ": H5Fflush failed");
  m.obs.clear();
  m.series.clear();
  for (H5Id* h : {&m.pos_value, &m.pos_step, &m.pos_time, &m.orient_value, &m.image_value, &m.id_value,
                  &m.edges_value, &m.frame_h, &m.frame_rot, &m.frame_kind, &m.c_offset, &m.c_stored, &m.c_pairs,
                  &m.c_volume, &m.c_force, &m.macro_step, &m.macro_time, &m.macro_h})
    h->reset();
  m.h5.reset();
  m.closed = true;
}

}  // namespace creepkit::io
