// LAMMPS data files → LammpsData (lammps_data.hpp): the header, the Atoms section by atom style, and the
// section of the orientations.
#include "creepkit/io/lammps_data.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string_view>

namespace creepkit::io {

namespace {
namespace data_text {  // named: the io sources share one unit in a unity build

struct Row {
  std::int64_t line = 0;  // 1-based
  std::vector<std::string_view> tokens;
};

struct Section {
  std::int64_t line = 0;  // of the header line
  std::string comment;    // after '#', trimmed
  std::vector<Row> rows;
};

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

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

std::optional<double> number(std::string_view t) {
  if (!t.empty() && t.front() == '+') t.remove_prefix(1);
  double v = 0.0;
  const auto r = std::from_chars(t.data(), t.data() + t.size(), v);
  if (r.ec != std::errc() || r.ptr != t.data() + t.size()) return std::nullopt;
  return v;
}

std::optional<std::int64_t> integer(std::string_view t) {
  if (!t.empty() && t.front() == '+') t.remove_prefix(1);
  std::int64_t v = 0;
  const auto r = std::from_chars(t.data(), t.data() + t.size(), v);
  if (r.ec != std::errc() || r.ptr != t.data() + t.size()) return std::nullopt;
  return v;
}

/// The file as its header values and its sections (name → rows), split at '#'.
class DataText {
 public:
  DataText(const std::filesystem::path& path, const std::string& text) : path_(path.string()), text_(text) {
    std::size_t pos = 0;
    std::int64_t line_no = 0;
    Section* current = nullptr;
    bool first = true;
    while (pos < text_.size()) {
      std::size_t end = text_.find('\n', pos);
      if (end == std::string::npos) end = text_.size();
      const std::string_view line(text_.data() + pos, end - pos);
      pos = end + 1;
      ++line_no;
      if (first) {  // the title
        title = std::string(trim(line));
        first = false;
        continue;
      }
      const std::size_t hash = line.find('#');
      const std::string_view body = trim(line.substr(0, hash));
      if (body.empty()) continue;
      std::vector<std::string_view> tokens = split(body);
      if (!number(tokens.front())) {  // a section keyword
        const std::string name(body);
        if (sections_.count(name)) fail("line " + std::to_string(line_no), "section '" + name + "' appears twice");
        Section& s = sections_[name];
        s.line = line_no;
        if (hash != std::string_view::npos) s.comment = std::string(trim(line.substr(hash + 1)));
        current = &s;
      } else if (current) {
        current->rows.push_back({line_no, std::move(tokens)});
      } else {
        header_.push_back({line_no, std::move(tokens)});
      }
    }
    if (first) fail("line 1", "empty file");
  }

  [[noreturn]] void fail(const std::string& where, const std::string& what) const {
    throw std::runtime_error(path_ + ": " + where + ": " + what);
  }

  double finite(const Row& r, std::size_t k, const std::string& where, const std::string& column) const {
    const std::optional<double> v = number(r.tokens[k]);
    if (!v || !std::isfinite(*v))
      fail(where + " line " + std::to_string(r.line),
           column + " '" + std::string(r.tokens[k]) + "' is not a finite number");
    return *v;
  }

  std::int64_t whole(const Row& r, std::size_t k, const std::string& where, const std::string& column) const {
    const std::optional<std::int64_t> v = integer(r.tokens[k]);
    if (!v) fail(where + " line " + std::to_string(r.line), column + " '" + std::string(r.tokens[k]) + "' is not an integer");
    return *v;
  }

  /// The header line whose keyword tokens (after `values` numbers) are `keyword`, e.g. {"xlo", "xhi"}.
  const Row* header(const std::vector<std::string_view>& keyword, std::size_t values) const {
    for (const Row& r : header_)
      if (r.tokens.size() == values + keyword.size() &&
          std::equal(keyword.begin(), keyword.end(), r.tokens.begin() + static_cast<std::ptrdiff_t>(values)))
        return &r;
    return nullptr;
  }

  const Section* section(const std::string& name) const {
    const auto it = sections_.find(name);
    return it == sections_.end() ? nullptr : &it->second;
  }
  const std::map<std::string, Section>& sections() const { return sections_; }

  std::string title;

 private:
  std::string path_;
  const std::string& text_;
  std::vector<Row> header_;
  std::map<std::string, Section> sections_;
};

/// The columns of one Atoms row for an atom style (LAMMPS 2022-01 read_data; hybrid: each name once).
std::vector<std::string> atom_columns(const std::string& style, const DataText& t) {
  const std::map<std::string, std::vector<std::string>> extra = {
      {"sphere", {"diameter", "density"}}, {"ellipsoid", {"ellipsoidflag", "density"}}, {"atomic", {}}};
  std::istringstream words(style);
  std::string first;
  words >> first;
  if (first != "hybrid") {
    if (first == "sphere") return {"id", "type", "diameter", "density", "x", "y", "z"};
    if (first == "ellipsoid") return {"id", "type", "ellipsoidflag", "density", "x", "y", "z"};
    if (first == "atomic") return {"id", "type", "x", "y", "z"};
    t.fail("Atoms", "atom style '" + style + "' is not sphere, ellipsoid, atomic or hybrid with those");
  }
  std::vector<std::string> cols = {"id", "type", "x", "y", "z"};
  std::string sub;
  int n_sub = 0;
  while (words >> sub) {
    const auto it = extra.find(sub);
    if (it == extra.end())
      t.fail("Atoms", "hybrid sub-style '" + sub + "' is not sphere, ellipsoid or atomic");
    for (const std::string& c : it->second)
      if (std::find(cols.begin(), cols.end(), c) == cols.end()) cols.push_back(c);
    ++n_sub;
  }
  if (n_sub == 0)
    t.fail("Atoms", "atom style 'hybrid' without its sub-styles: write_data does not record them; give them "
                    "(e.g. --atom-style \"hybrid sphere ellipsoid\")");
  return cols;
}

Eigen::Matrix3d read_box(const DataText& t, Eigen::Vector3d& origin) {
  double len[3] = {0, 0, 0};
  const char* lo[3] = {"xlo", "ylo", "zlo"};
  const char* hi[3] = {"xhi", "yhi", "zhi"};
  for (int a = 0; a < 3; ++a) {
    const std::string key = std::string(lo[a]) + " " + hi[a];
    const Row* r = t.header({lo[a], hi[a]}, 2);
    if (!r) t.fail("header", "no '" + key + "' line");
    const double l = t.finite(*r, 0, "header", lo[a]), h = t.finite(*r, 1, "header", hi[a]);
    if (!(h > l))
      t.fail("header line " + std::to_string(r->line),
             key + " " + std::string(r->tokens[0]) + " " + std::string(r->tokens[1]) + ": the box length is not positive");
    origin[a] = l;
    len[a] = h - l;
  }
  double tilt[3] = {0, 0, 0};
  if (const Row* r = t.header({"xy", "xz", "yz"}, 3))
    for (int k = 0; k < 3; ++k) tilt[k] = t.finite(*r, static_cast<std::size_t>(k), "header", k == 0 ? "xy" : k == 1 ? "xz" : "yz");
  Eigen::Matrix3d h;
  h << len[0], tilt[0], tilt[1], 0.0, len[1], tilt[2], 0.0, 0.0, len[2];
  return h;
}

std::int64_t atom_count(const DataText& t) {
  const Row* r = t.header({"atoms"}, 1);
  if (!r) t.fail("header", "no 'atoms' line");
  const std::int64_t n = t.whole(*r, 0, "header", "atoms");
  if (n <= 0) t.fail("header line " + std::to_string(r->line), "atoms = " + std::to_string(n) + " is not positive");
  return n;
}

void read_atoms(const DataText& t, const LammpsDataOptions& options, LammpsData& d) {
  const Section* s = t.section("Atoms");
  if (!s) t.fail("Atoms", "no Atoms section");
  d.atom_style = options.atom_style.empty() ? s->comment : options.atom_style;
  if (d.atom_style.empty())
    t.fail("Atoms", "the section header names no atom style ('Atoms # sphere'); give it (--atom-style)");
  const std::vector<std::string> cols = atom_columns(d.atom_style, t);
  const auto col = [&](const std::string& name) {
    return static_cast<std::size_t>(std::find(cols.begin(), cols.end(), name) - cols.begin());
  };
  const std::int64_t n = atom_count(t);
  if (static_cast<std::int64_t>(s->rows.size()) != n)
    t.fail("Atoms", std::to_string(s->rows.size()) + " rows, the header says " + std::to_string(n) +
                        " atoms (a truncated file?)");
  const std::size_t base = cols.size();
  const std::size_t width = s->rows.front().tokens.size();
  if (width != base && width != base + 3)
    t.fail("Atoms line " + std::to_string(s->rows.front().line),
           std::to_string(width) + " columns, atom style '" + d.atom_style + "' has " + std::to_string(base) +
               " (or " + std::to_string(base + 3) + " with image flags)");
  d.has_image = width == base + 3;
  std::vector<std::size_t> order(s->rows.size());
  std::vector<std::int64_t> ids;
  for (const Row& r : s->rows) {
    if (r.tokens.size() != width)
      t.fail("Atoms line " + std::to_string(r.line),
             std::to_string(r.tokens.size()) + " columns, the first row has " + std::to_string(width));
    ids.push_back(t.whole(r, 0, "Atoms", "id"));
  }
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return ids[a] < ids[b]; });
  const bool sphere = std::find(cols.begin(), cols.end(), "diameter") != cols.end();
  for (std::size_t k : order) {
    const Row& r = s->rows[k];
    if (!d.id.empty() && d.id.back() == ids[k])
      t.fail("Atoms line " + std::to_string(r.line), "atom id " + std::to_string(ids[k]) + " appears twice");
    d.id.push_back(ids[k]);
    Eigen::Vector3d x;
    for (int a = 0; a < 3; ++a) x[a] = t.finite(r, col("x") + static_cast<std::size_t>(a), "Atoms", std::string(1, static_cast<char>('x' + a)));
    d.position.push_back(x);
    Eigen::Vector3i im = Eigen::Vector3i::Zero();
    if (d.has_image)
      for (int a = 0; a < 3; ++a) {
        const std::int64_t v = t.whole(r, base + static_cast<std::size_t>(a), "Atoms", "image flag");
        if (v < -(1LL << 30) || v > (1LL << 30))
          t.fail("Atoms line " + std::to_string(r.line), "image flag " + std::to_string(v) + " is out of range");
        im[a] = static_cast<int>(v);
      }
    d.image.push_back(im);
    if (sphere) d.diameter.push_back(t.finite(r, col("diameter"), "Atoms", "diameter"));
  }
}

/// The name of the section with the orientations and the column of w in its rows.
std::pair<std::string, std::size_t> orientation_source(const DataText& t, const LammpsDataOptions& options) {
  const auto layout = [&](const std::string& name) -> std::pair<std::string, std::size_t> {
    return {name, name == "Ellipsoids" ? 4 : 1};
  };
  if (!options.orientation_section.empty()) {
    if (!t.section(options.orientation_section))
      t.fail(options.orientation_section, "no section '" + options.orientation_section + "' in the file");
    return layout(options.orientation_section);
  }
  if (t.section("Quaternions")) return layout("Quaternions");
  for (const auto& [name, s] : t.sections())
    if (split(s.comment) == std::vector<std::string_view>{"d2_quat"} ||
        split(s.comment) == std::vector<std::string_view>{"d_quat"})  // what LAMMPS 2022-01 writes for d2_quat
      return layout(name);
  if (t.section("Ellipsoids")) return layout("Ellipsoids");
  t.fail("Quaternions", "no orientations: no Quaternions section, no section of a fix property/atom d2_quat "
                        "('<fix-ID> # d_quat') and no Ellipsoids section");
}

void read_orientations(const DataText& t, const LammpsDataOptions& options, LammpsData& d) {
  const auto [name, w] = orientation_source(t, options);
  d.orientation_section = name;
  const Section& s = *t.section(name);
  const std::size_t width = w + 4;
  std::vector<std::optional<Eigen::Quaterniond>> q(d.id.size());
  for (const Row& r : s.rows) {
    const std::string where = name + " line " + std::to_string(r.line);
    if (r.tokens.size() != width)
      t.fail(where, std::to_string(r.tokens.size()) + " columns, not " + std::to_string(width) +
                        (w == 1 ? " (id w x y z)" : " (id shapex shapey shapez quatw quati quatj quatk)"));
    const std::int64_t id = t.whole(r, 0, name, "id");
    const auto it = std::lower_bound(d.id.begin(), d.id.end(), id);
    if (it == d.id.end() || *it != id) t.fail(where, "atom id " + std::to_string(id) + " is not in the Atoms section");
    const auto k = static_cast<std::size_t>(it - d.id.begin());
    if (q[k]) t.fail(where, "atom id " + std::to_string(id) + " appears twice");
    double c[4];
    for (std::size_t m = 0; m < 4; ++m) c[m] = t.finite(r, w + m, name, "quaternion component");
    const Eigen::Quaterniond qq(c[0], c[1], c[2], c[3]);
    if (!(std::abs(qq.norm() - 1.0) <= 1e-5))
      t.fail(where, "atom id " + std::to_string(id) + ": quaternion (" + std::string(r.tokens[w]) + " " +
                        std::string(r.tokens[w + 1]) + " " + std::string(r.tokens[w + 2]) + " " +
                        std::string(r.tokens[w + 3]) + ") is not a unit quaternion");
    q[k] = qq.normalized();
  }
  for (std::size_t k = 0; k < q.size(); ++k) {
    if (!q[k]) t.fail(name, "atom id " + std::to_string(d.id[k]) + " has no row in the section (a truncated file?)");
    d.orientation.push_back(*q[k]);
  }
}

}  // namespace data_text
}  // namespace

LammpsData read_lammps_data(const std::filesystem::path& path, const LammpsDataOptions& options) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path.string() + ": cannot open");
  std::ostringstream buf;
  buf << in.rdbuf();
  if (in.bad()) throw std::runtime_error(path.string() + ": read failed");
  using namespace data_text;
  const std::string text = buf.str();
  const DataText t(path, text);
  LammpsData d;
  d.title = t.title;
  const Eigen::Matrix3d h = read_box(t, d.origin);
  try {
    d.box = core::Cell::from_h(h);
  } catch (const std::invalid_argument& e) {
    t.fail("header", std::string("box: ") + e.what());
  }
  read_atoms(t, options, d);
  read_orientations(t, options, d);
  return d;
}

}  // namespace creepkit::io
