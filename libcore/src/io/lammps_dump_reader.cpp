// LAMMPS `dump custom` text reader (docs/file-format.md): indexed once by byte offset, frames parsed on demand.
#include "image_journal.hpp"
#include "reader_factories.hpp"
#include "path_exists.hpp"

#include "creepkit/core/excerpt.hpp"
#include "creepkit/core/foreign_box.hpp"
#include "creepkit/core/unwrap.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <numeric>
#include <stdexcept>

namespace creepkit::io::detail {

namespace {

std::vector<std::string_view> split(std::string_view s) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && (s[i] == ' ' || s[i] == '\t' || s[i] == '\r')) ++i;
    std::size_t j = i;
    while (j < s.size() && s[j] != ' ' && s[j] != '\t' && s[j] != '\r') ++j;
    if (j > i) out.push_back(s.substr(i, j - i));
    i = j;
  }
  return out;
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

bool to_double(std::string_view t, double& v) {
  if (!t.empty() && t.front() == '+') t.remove_prefix(1);
  const auto r = std::from_chars(t.data(), t.data() + t.size(), v);
  return r.ec == std::errc() && r.ptr == t.data() + t.size();
}

bool to_int(std::string_view t, std::int64_t& v) {
  if (!t.empty() && t.front() == '+') t.remove_prefix(1);
  const auto r = std::from_chars(t.data(), t.data() + t.size(), v);
  return r.ec == std::errc() && r.ptr == t.data() + t.size();
}

/// Significant digits printed in a decimal token ("0.0273004" → 6, "1.5e-03" → 2).
int significant_digits(std::string_view t) {
  const std::size_t e = t.find_first_of("eE");
  if (e != std::string_view::npos) t = t.substr(0, e);
  std::string d;
  for (char c : t)
    if (c >= '0' && c <= '9') d += c;
  const std::size_t nz = d.find_first_not_of('0');
  return nz == std::string::npos ? 0 : static_cast<int>(d.size() - nz);
}

enum class PosMode { kWrapped, kUnwrapped, kScaled, kScaledUnwrapped };

struct FrameIndex {
  std::int64_t step = 0;
  double time = std::numeric_limits<double>::quiet_NaN();
  core::Cell cell;
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  std::streamoff atoms_offset = 0;
  std::streamoff atoms_end = 0;
  std::int64_t atoms_line = 0;  // 1-based line number of the first atom line
};

struct Parsed {
  std::vector<std::int64_t> id;
  std::vector<Eigen::Vector3d> pos;  // relative to the origin, times length_scale
  std::vector<Eigen::Quaterniond> q;
  std::vector<Eigen::Vector3i> img;  // from ix iy iz
  std::vector<std::size_t> row;      // file row (0-based within the frame) of sorted grain i
  int max_digits = 0;
};

class LammpsDumpReader final : public TrajectoryReader {
 public:
  LammpsDumpReader(const std::filesystem::path& path, const ReaderOptions& opt) : path_(path), file_(path.string()), opt_(opt) {
    if (!path_exists(path)) throw std::runtime_error(file_ + ": no such file");
    in_.open(path, std::ios::binary);
    if (!in_) throw std::runtime_error(file_ + ": cannot open for reading");
    index();
  }

  std::int64_t n_frames() const override { return static_cast<std::int64_t>(frames_.size()); }
  std::int64_t n_grains() const override { return n_; }
  const std::vector<double>& times() const override { return times_; }
  const std::vector<std::int64_t>& steps() const override { return steps_; }
  const std::vector<std::uint8_t>& kinds() const override { return kinds_; }
  std::optional<nlohmann::json> parameters() const override { return std::nullopt; }
  const std::vector<std::string>& warnings() const override { return warnings_; }
  const std::filesystem::path& path() const override { return path_; }
  bool unwrapped_by_minimum_image() const override { return unwrap_ && frames_.size() > 1; }

  core::Frame read_frame(std::int64_t k) override {
    if (k < 0 || k >= n_frames())
      throw std::out_of_range(file_ + ": frame " + std::to_string(k) + " outside [0, " + std::to_string(n_frames()) + ")");
    Parsed p = parse(static_cast<std::size_t>(k));
    const FrameIndex& fi = frames_[static_cast<std::size_t>(k)];
    core::Frame fr;
    fr.step = fi.step;
    fr.time = times_[static_cast<std::size_t>(k)];
    fr.cell = fi.cell;
    fr.id = std::move(p.id);
    fr.position = std::move(p.pos);
    fr.orientation = std::move(p.q);
    if (!p.img.empty()) {
      fr.image = std::move(p.img);
    } else if (unwrap_) {
      fr.image = journal_.images_at(k, static_cast<std::size_t>(n_));
    }
    return fr;
  }

 private:
  [[noreturn]] void fail(std::int64_t line, const std::string& what) const {
    throw std::runtime_error(file_ + ": line " + std::to_string(line) + ": " + what);
  }
  void index();
  /// The cell of a BOX BOUNDS section (b: its three lines, [lo, hi, tilt]; box_line: its first line), and the
  /// box origin.
  core::Cell cell_from_box_bounds(const double (&b)[3][3], std::int64_t box_line, Eigen::Vector3d& origin) const;
  /// Skips the natoms atom lines of the frame at `step` after line `lineno` (advanced); returns their bytes.
  std::streamoff skip_atom_lines(std::int64_t natoms, std::int64_t step, std::int64_t& lineno);
  /// Appends a frame's index (ITEM: ATOMS at item_line), with a warning if its step goes back.
  void add_frame(const FrameIndex& fi, std::int64_t item_line) {
    if (!frames_.empty() && fi.step < frames_.back().step)
      warnings_.push_back(file_ + ": line " + std::to_string(item_line) + ": TIMESTEP " + std::to_string(fi.step) +
                          " is before the previous frame's " + std::to_string(frames_.back().step));
    frames_.push_back(fi);
  }
  /// After the last frame: the steps, times and kinds of the frames, the first frame's precision, unwrapping.
  void finish_index();
  void setup_columns(const std::vector<std::string_view>& cols, std::int64_t line);
  Parsed parse(std::size_t k);
  void compute_unwrap();

  std::filesystem::path path_;
  std::string file_;
  ReaderOptions opt_;
  std::ifstream in_;
  std::vector<FrameIndex> frames_;
  std::vector<double> times_;
  std::vector<std::int64_t> steps_;
  std::vector<std::uint8_t> kinds_;
  std::vector<std::string> warnings_;
  std::int64_t n_ = 0;
  std::string columns_;  // the ATOMS line of the first frame
  std::size_t ncol_ = 0;
  int c_id_ = -1;
  int c_pos_[3] = {-1, -1, -1};
  int c_img_[3] = {-1, -1, -1};
  int c_q_[4] = {-1, -1, -1, -1};
  PosMode mode_ = PosMode::kWrapped;
  bool unwrap_ = false;
  ImageJournal journal_;
};

void LammpsDumpReader::setup_columns(const std::vector<std::string_view>& cols, std::int64_t line) {
  std::map<std::string, int, std::less<>> at;
  for (std::size_t c = 0; c < cols.size(); ++c) {
    if (!at.emplace(std::string(cols[c]), static_cast<int>(c)).second)
      fail(line, "column '" + core::excerpt(cols[c]) + "' appears twice in ITEM: ATOMS");
  }
  ncol_ = cols.size();
  auto find = [&](const std::string& name) {
    auto it = at.find(name);
    return it == at.end() ? -1 : it->second;
  };
  auto set3 = [&](const char* a, const char* b, const char* c, int* out) {
    out[0] = find(a);
    out[1] = find(b);
    out[2] = find(c);
    return out[0] >= 0 && out[1] >= 0 && out[2] >= 0;
  };
  c_id_ = find("id");
  if (set3("xu", "yu", "zu", c_pos_)) mode_ = PosMode::kUnwrapped;
  else if (set3("x", "y", "z", c_pos_)) mode_ = PosMode::kWrapped;
  else if (set3("xs", "ys", "zs", c_pos_)) mode_ = PosMode::kScaled;
  else if (set3("xsu", "ysu", "zsu", c_pos_)) mode_ = PosMode::kScaledUnwrapped;
  else fail(line, "ITEM: ATOMS has no position columns (x y z, xu yu zu, xs ys zs or xsu ysu zsu)");
  const bool wrapped = mode_ == PosMode::kWrapped || mode_ == PosMode::kScaled;
  if (!set3("ix", "iy", "iz", c_img_) || !wrapped) c_img_[0] = c_img_[1] = c_img_[2] = -1;
  unwrap_ = wrapped && c_img_[0] < 0;

  std::vector<std::string> qn;
  if (!opt_.quat_columns.empty()) {
    if (opt_.quat_columns.size() != 4)
      throw std::invalid_argument(file_ + ": quat_columns needs 4 names (w x y z), got " + std::to_string(opt_.quat_columns.size()));
    qn = opt_.quat_columns;
    for (const auto& n : qn)
      if (find(n) < 0) fail(line, "quaternion column '" + core::excerpt(n) + "' is not in ITEM: ATOMS");
  } else if (find("quatw") >= 0 && find("quati") >= 0 && find("quatj") >= 0 && find("quatk") >= 0) {
    qn = {"quatw", "quati", "quatj", "quatk"};
  } else if (find("d2_quat[1]") >= 0 && find("d2_quat[2]") >= 0 && find("d2_quat[3]") >= 0 && find("d2_quat[4]") >= 0) {
    qn = {"d2_quat[1]", "d2_quat[2]", "d2_quat[3]", "d2_quat[4]"};  // pair_style creepkit/overlap's array
  } else {
    std::vector<std::string> cand;
    for (const auto& [name, c] : at) {
      if (name.size() > 5 && name.compare(0, 2, "c_") == 0 && name.compare(name.size() - 3, 3, "[1]") == 0) {
        const std::string base = name.substr(0, name.size() - 3);
        if (find(base + "[2]") >= 0 && find(base + "[3]") >= 0 && find(base + "[4]") >= 0) cand.push_back(base);
      }
    }
    if (cand.size() == 1) qn = {cand[0] + "[1]", cand[0] + "[2]", cand[0] + "[3]", cand[0] + "[4]"};
    else if (cand.size() > 1)
      warnings_.push_back(file_ + ": several computes could be quaternions (" + core::excerpt(cand[0]) + ", " + core::excerpt(cand[1]) +
                          ", ...): none read; name the columns with quat_columns");
  }
  for (std::size_t a = 0; a < qn.size(); ++a) c_q_[a] = find(qn[a]);
}

void LammpsDumpReader::index() {
  std::string line;
  std::int64_t lineno = 0;
  std::streamoff offset = 0;
  auto next = [&]() -> bool {
    if (!std::getline(in_, line)) return false;
    ++lineno;
    offset += static_cast<std::streamoff>(line.size()) + 1;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    return true;
  };
  auto value_line = [&](const char* item) {
    if (!next()) fail(lineno + 1, std::string("truncated dump: end of file after ITEM: ") + item);
  };
  std::int64_t step = 0, natoms = 0;  // natoms = 0: not seen
  bool have_step = false;
  double time = std::numeric_limits<double>::quiet_NaN();
  bool have_box = false;
  core::Cell cell;
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  std::int64_t box_line = 0;
  bool pending = next();
  while (pending) {
    const std::string_view l = trim(line);
    if (l.empty()) {
      pending = next();
      continue;
    }
    if (l.substr(0, 5) != "ITEM:") fail(lineno, "expected an ITEM: line, got '" + core::excerpt(l) + "'");
    const std::string_view item = trim(l.substr(5));
    const std::int64_t item_line = lineno;
    if (item == "TIMESTEP") {
      value_line("TIMESTEP");
      std::int64_t s = 0;
      if (!to_int(trim(line), s)) fail(lineno, "TIMESTEP '" + core::excerpt(trim(line)) + "' is not an integer");
      step = s;
      have_step = true;
      pending = next();
    } else if (item == "TIME") {
      value_line("TIME");
      if (!to_double(trim(line), time) || !std::isfinite(time)) fail(lineno, "TIME '" + core::excerpt(trim(line)) + "' is not a finite number");
      pending = next();
    } else if (item == "NUMBER OF ATOMS") {
      value_line("NUMBER OF ATOMS");
      std::int64_t n = 0;
      if (!to_int(trim(line), n) || n < 1) fail(lineno, "NUMBER OF ATOMS '" + core::excerpt(trim(line)) + "' is not a positive integer");
      if (n_ > 0 && n != n_)
        fail(lineno, "NUMBER OF ATOMS = " + std::to_string(n) + ", but the first frame has " + std::to_string(n_) +
                         " (N must not change between frames)");
      natoms = n;
      pending = next();
    } else if (item.substr(0, 10) == "BOX BOUNDS") {
      const std::vector<std::string_view> tok = split(item.substr(10));
      const bool tri = std::find(tok.begin(), tok.end(), "xy") != tok.end();
      for (const auto& t : tok)
        if (t.size() == 2 && t != "pp" && t != "xy" && t != "xz" && t != "yz")
          warnings_.push_back(file_ + ": line " + std::to_string(lineno) + ": boundary '" + core::excerpt(t) +
                              "' is not periodic; the box is treated as periodic");
      double b[3][3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
      for (int a = 0; a < 3; ++a) {
        value_line("BOX BOUNDS");
        const std::vector<std::string_view> v = split(line);
        const std::size_t want = tri ? 3 : 2;
        if (v.size() != want)
          fail(lineno, "BOX BOUNDS line has " + std::to_string(v.size()) + " numbers, expected " + std::to_string(want));
        for (std::size_t c = 0; c < want; ++c)
          if (!to_double(v[c], b[a][c]) || !std::isfinite(b[a][c]))
            fail(lineno, "BOX BOUNDS value '" + core::excerpt(v[c]) + "' is not a finite number");
      }
      box_line = lineno - 2;
      cell = cell_from_box_bounds(b, box_line, origin);
      have_box = true;
      pending = next();
    } else if (item.substr(0, 5) == "ATOMS") {
      if (!have_step) fail(item_line, "ITEM: ATOMS without a preceding ITEM: TIMESTEP");
      if (natoms == 0) fail(item_line, "ITEM: ATOMS without a preceding ITEM: NUMBER OF ATOMS");
      if (!have_box) fail(item_line, "ITEM: ATOMS without a preceding ITEM: BOX BOUNDS");
      const std::string cols(trim(item.substr(5)));
      if (frames_.empty()) {
        columns_ = cols;
        setup_columns(split(cols), item_line);
        n_ = natoms;
      } else if (cols != columns_) {
        fail(item_line, "ITEM: ATOMS columns '" + core::excerpt(cols) + "' differ from the first frame's '" + core::excerpt(columns_) + "'");
      }
      FrameIndex fi;
      fi.step = step;
      fi.time = time;
      fi.cell = cell;
      fi.origin = origin;
      fi.atoms_offset = offset;
      fi.atoms_line = lineno + 1;
      offset += skip_atom_lines(natoms, step, lineno);
      fi.atoms_end = offset;
      add_frame(fi, item_line);
      have_step = false;
      natoms = 0;
      have_box = false;
      time = std::numeric_limits<double>::quiet_NaN();
      in_.clear();
      pending = next();
    } else {
      // UNITS and any other section: skip to the next ITEM: line.
      const bool units = item == "UNITS";
      pending = next();
      while (pending && trim(line).substr(0, 5) != "ITEM:") {
        if (units && !trim(line).empty() && frames_.empty())
          warnings_.push_back(file_ + ": dump declares units '" + core::excerpt(trim(line)) +
                              "'; lengths are used as stored times length_scale");
        pending = next();
      }
    }
  }
  if (have_step || natoms > 0 || have_box)
    fail(lineno, "truncated dump: the last frame ends before its ITEM: ATOMS section");
  if (frames_.empty()) fail(lineno, "no frame (no ITEM: ATOMS section) in the dump");

  finish_index();
}

core::Cell LammpsDumpReader::cell_from_box_bounds(const double (&b)[3][3], std::int64_t box_line,
                                                  Eigen::Vector3d& origin) const {
  Eigen::Matrix<double, 3, 2> bounds;
  bounds << b[0][0], b[0][1], b[1][0], b[1][1], b[2][0], b[2][1];
  try {
    const core::LammpsBox box =
        core::lammps_box_from_bounds(bounds, Eigen::Vector3d(b[0][2], b[1][2], b[2][2]), opt_.length_scale);
    origin = box.origin;
    return box.cell;
  } catch (const std::invalid_argument& e) {
    fail(box_line, std::string("BOX BOUNDS: ") + e.what());
  }
}

std::streamoff LammpsDumpReader::skip_atom_lines(std::int64_t natoms, std::int64_t step, std::int64_t& lineno) {
  std::streamoff bytes = 0;
  for (std::int64_t a = 0; a < natoms; ++a) {
    in_.ignore(std::numeric_limits<std::streamsize>::max(), '\n');
    const std::streamsize got = in_.gcount();
    if (got == 0)
      fail(lineno + 1, "truncated dump: frame at step " + std::to_string(step) + " has " + std::to_string(a) +
                           " of " + std::to_string(natoms) + " atom lines");
    bytes += got;
    ++lineno;
  }
  return bytes;
}

void LammpsDumpReader::finish_index() {
  bool all_time = true;
  for (const auto& f : frames_) all_time = all_time && std::isfinite(f.time);
  if (!(opt_.time_per_step > 0) && !all_time)
    warnings_.push_back(file_ + ": no ITEM: TIME in every frame and no time_per_step: time = step");
  for (const auto& f : frames_) {
    steps_.push_back(f.step);
    if (opt_.time_per_step > 0) times_.push_back(static_cast<double>(f.step) * opt_.time_per_step);
    else times_.push_back(all_time ? f.time : static_cast<double>(f.step));
  }
  kinds_.assign(frames_.size(), core::kFrameNone);

  in_.clear();
  Parsed first = parse(0);
  if (first.max_digits < 8)
    warnings_.push_back(file_ + ": coordinates carry at most " + std::to_string(first.max_digits) +
                        " significant digits (< 8): creep displacements may be lost; write the dump with "
                        "dump_modify format float %.15g");
  if (unwrap_) compute_unwrap();
  if (unwrapped_by_minimum_image()) {
    warnings_.push_back(file_ + ": no image counters (ix iy iz): wrapped positions unwrapped between consecutive "
                        "frames by the minimum image (" + std::to_string(journal_.changes()) + " boundary crossings)");
  }
}

Parsed LammpsDumpReader::parse(std::size_t k) {
  const FrameIndex& fi = frames_[k];
  const auto n = static_cast<std::size_t>(n_);
  std::string buf(static_cast<std::size_t>(fi.atoms_end - fi.atoms_offset), '\0');
  in_.clear();
  in_.seekg(fi.atoms_offset);
  in_.read(buf.data(), static_cast<std::streamsize>(buf.size()));
  if (in_.gcount() != static_cast<std::streamsize>(buf.size())) {
    in_.clear();
    fail(fi.atoms_line, "cannot read the atom lines of frame " + std::to_string(k) + " (file changed?)");
  }
  Parsed p;
  std::vector<std::int64_t> id(n);
  std::vector<Eigen::Vector3d> pos(n);
  std::vector<Eigen::Quaterniond> q(c_q_[0] >= 0 ? n : 0);
  std::vector<Eigen::Vector3i> img(c_img_[0] >= 0 ? n : 0);
  std::vector<double> vals(ncol_);
  std::vector<std::string_view> tok;
  tok.reserve(ncol_);
  std::size_t pos0 = 0;
  const bool scaled = mode_ == PosMode::kScaled || mode_ == PosMode::kScaledUnwrapped;
  const Eigen::Matrix3d& h = fi.cell.h();
  const double ls = opt_.length_scale;
  for (std::size_t r = 0; r < n; ++r) {
    const std::int64_t lineno = fi.atoms_line + static_cast<std::int64_t>(r);
    std::size_t end = buf.find('\n', pos0);
    if (end == std::string::npos) end = buf.size();
    const std::string_view l(buf.data() + pos0, end - pos0);
    pos0 = end + 1;
    tok.clear();
    std::size_t i = 0;
    while (i < l.size()) {
      while (i < l.size() && (l[i] == ' ' || l[i] == '\t' || l[i] == '\r')) ++i;
      std::size_t j = i;
      while (j < l.size() && l[j] != ' ' && l[j] != '\t' && l[j] != '\r') ++j;
      if (j > i) tok.push_back(l.substr(i, j - i));
      i = j;
    }
    if (tok.size() != ncol_)
      fail(lineno, "atom line has " + std::to_string(tok.size()) + " columns, ITEM: ATOMS has " + std::to_string(ncol_) +
                       (tok.empty() ? "" : " (truncated dump?)"));
    auto num = [&](int c) {
      double v = 0;
      if (!to_double(tok[static_cast<std::size_t>(c)], v))
        fail(lineno, "column " + std::to_string(c + 1) + " '" + core::excerpt(tok[static_cast<std::size_t>(c)]) + "' is not a number");
      if (!std::isfinite(v)) fail(lineno, "column " + std::to_string(c + 1) + " is not finite (" + core::excerpt(tok[static_cast<std::size_t>(c)]) + ")");
      return v;
    };
    if (c_id_ >= 0) {
      if (!to_int(tok[static_cast<std::size_t>(c_id_)], id[r]))
        fail(lineno, "id '" + core::excerpt(tok[static_cast<std::size_t>(c_id_)]) + "' is not an integer");
    } else {
      id[r] = static_cast<std::int64_t>(r) + 1;
    }
    Eigen::Vector3d x(num(c_pos_[0]), num(c_pos_[1]), num(c_pos_[2]));
    if (k == 0)
      for (int a = 0; a < 3; ++a) p.max_digits = std::max(p.max_digits, significant_digits(tok[static_cast<std::size_t>(c_pos_[a])]));
    if (scaled) pos[r] = h * x;
    else pos[r] = ls * (x - fi.origin);
    if (!pos[r].allFinite()) fail(lineno, "position overflows to a non-finite value (a coordinate too large for the box)");
    if (!q.empty()) {
      Eigen::Quaterniond qi(num(c_q_[0]), num(c_q_[1]), num(c_q_[2]), num(c_q_[3]));
      const double norm = qi.norm();
      if (std::abs(norm - 1.0) > 1e-3)
        fail(lineno, "quaternion norm " + std::to_string(norm) + " is not 1 (wrong quaternion columns? set quat_columns)");
      qi.normalize();
      q[r] = qi;
    }
    if (!img.empty()) {
      for (int a = 0; a < 3; ++a) {
        std::int64_t v = 0;
        if (!to_int(tok[static_cast<std::size_t>(c_img_[a])], v) || v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max())
          fail(lineno, "image counter '" + core::excerpt(tok[static_cast<std::size_t>(c_img_[a])]) + "' is not an integer");
        img[r][a] = static_cast<int>(v);
      }
    }
  }
  p.row.resize(n);
  std::iota(p.row.begin(), p.row.end(), std::size_t{0});
  if (!std::is_sorted(id.begin(), id.end()))
    std::stable_sort(p.row.begin(), p.row.end(), [&](std::size_t a, std::size_t b) { return id[a] < id[b]; });
  p.id.resize(n);
  p.pos.resize(n);
  p.q.resize(q.size());
  p.img.resize(img.size());
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t r = p.row[i];
    p.id[i] = id[r];
    p.pos[i] = pos[r];
    if (!q.empty()) p.q[i] = q[r];
    if (!img.empty()) p.img[i] = img[r];
    if (i > 0 && p.id[i] == p.id[i - 1])
      fail(fi.atoms_line + static_cast<std::int64_t>(r), "duplicated id " + std::to_string(p.id[i]) + " in frame " + std::to_string(k));
  }
  return p;
}

// Image counters of every frame by core::unwrap_images() between consecutive frames, computed once at
// open: each frame is parsed once more, and only the boundary crossings are kept (ImageJournal).
void LammpsDumpReader::compute_unwrap() {
  const auto n = static_cast<std::size_t>(n_);
  std::vector<Eigen::Vector3d> s_prev;
  std::vector<Eigen::Vector3i> image_prev(n, Eigen::Vector3i::Zero());
  std::vector<std::int64_t> id_prev;
  for (std::size_t k = 0; k < frames_.size(); ++k) {
    Parsed p = parse(k);
    const core::Cell& cell = frames_[k].cell;
    std::vector<Eigen::Vector3d> s(n);
    for (std::size_t i = 0; i < n; ++i) s[i] = cell.to_lattice(p.pos[i]);
    if (k > 0) {
      if (p.id != id_prev) fail(frames_[k].atoms_line, "the grain ids differ from the previous frame's: cannot unwrap");
      core::UnwrapResult u = core::unwrap_images(s_prev, image_prev, s, cell);
      if (u.failure) {
        const std::size_t i = u.failure->grain;
        fail(frames_[k].atoms_line + static_cast<std::int64_t>(p.row[i]),
             "frame " + std::to_string(k) + ", grain id " + std::to_string(p.id[i]) + " " + u.failure->problem +
                 ": cannot unwrap without image counters (dump ix iy iz, or xu yu zu)");
      }
      journal_.record(static_cast<std::int64_t>(k), image_prev, u.image);
      image_prev = std::move(u.image);
    }
    s_prev = std::move(s);
    id_prev = std::move(p.id);
  }
}

}  // namespace

std::unique_ptr<TrajectoryReader> open_lammps_dump(const std::filesystem::path& path, const ReaderOptions& options) {
  return std::make_unique<LammpsDumpReader>(path, options);
}

}  // namespace creepkit::io::detail
