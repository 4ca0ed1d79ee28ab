// compare_with_engine: checks what creepkit-lmp computed with `pair_style creepkit/overlap` on a packing
// against creepkit's built-in evaluation (evaluate_configuration) of the same packing, rotated into LAMMPS'
// triangular frame by Qᵀ (h = Q h_tri, docs/model.md §1.4). Exit status 0 when every check holds.
//
//   compare_with_engine PACKING.h5 GRAINS.dump PAIRS.dump VALUES.txt TOLERANCE [SHAPE]
//
// The contact model is the packing's (/parameters); with SHAPE, its grains are taken as that preset shape
// of in-sphere diameter 1 with V_p = its volume instead (the same positions and orientations: another
// configuration of overlapping grains, for the general kernel).
// GRAINS.dump: dump custom `id fx fy fz tqx tqy tqz c_pea` (per-atom energy). PAIRS.dump: dump local of
// compute property/local patom1 patom2 and compute pair/local p1..p10 (F_{i←j}, M_{i←j}, M_{j←i}, V).
// VALUES.txt: `energy U` and `pressure Pxx Pyy Pzz Pxy Pxz Pyz` (compute pressure NULL virial).
//
// Checks, each relative, at TOLERANCE:
//  * per contact (V > 0; the same set of pairs on both sides, none twice): |ΔF_{i←j}| / |F_{i←j}|,
//    |ΔM_{i←j}| / |M_{i←j}|, |ΔM_{j←i}| / |M_{j←i}|, |ΔV| / V;
//  * per grain: |ΔF_i| / Σ_j |F_{i←j}| and |ΔM_i| / Σ_j |M_{i←j}| (the scale of the sum's round-off: the
//    contact forces of a grain nearly cancel at equilibrium), |ΔE_i| / E_i with E_i = Σ_j U_ij / 2; a grain
//    without contacts must have exactly zero force, torque and energy;
//  * total energy |ΔU| / U; pressure tensor max_ab |ΔP_ab| / max_ab |σ_int,ab| with σ_int in LAMMPS' frame.
#include "creepkit/core/contact/evaluate.hpp"
#include "creepkit/core/state.hpp"
#include "creepkit/io/packing_parameters.hpp"
#include "creepkit/io/trajectory_reader.hpp"

#include <Eigen/Core>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

namespace ck = creepkit::core;
using Vec = Eigen::Vector3d;

/// Rows of numbers after the line that starts with `item` (a LAMMPS dump of one snapshot).
std::vector<std::vector<double>> read_rows(const std::string& path, const std::string& item, std::size_t columns) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open");
  std::string line;
  while (std::getline(in, line) && line.rfind(item, 0) != 0) {
  }
  if (!in) throw std::runtime_error(path + ": no line '" + item + "'");
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line) && line.rfind("ITEM:", 0) != 0) {
    std::istringstream ls(line);
    std::vector<double> row;
    double v = 0.0;
    while (ls >> v) row.push_back(v);
    if (row.size() != columns)
      throw std::runtime_error(path + ": row '" + line + "' has " + std::to_string(row.size()) + " numbers, not " +
                               std::to_string(columns));
    rows.push_back(row);
  }
  return rows;
}

struct Values {
  double energy = 0.0;
  double pressure[6] = {};  // xx yy zz xy xz yz
};

Values read_values(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open");
  Values v;
  std::string key;
  bool have_e = false, have_p = false;
  while (in >> key) {
    if (key == "energy") have_e = static_cast<bool>(in >> v.energy);
    else if (key == "pressure") have_p = static_cast<bool>(in >> v.pressure[0] >> v.pressure[1] >> v.pressure[2] >>
                                                           v.pressure[3] >> v.pressure[4] >> v.pressure[5]);
  }
  if (!have_e || !have_p) throw std::runtime_error(path + ": needs 'energy U' and 'pressure xx yy zz xy xz yz'");
  return v;
}

/// Largest relative error seen by each check, and whether all stayed within the tolerance.
struct Report {
  double tolerance = 0.0;
  std::map<std::string, std::pair<double, std::string>> worst;  // largest relative error and where
  bool ok = true;
  void add(const std::string& what, double error, double scale, const std::string& where) {
    const double rel = scale > 0.0 ? error / scale : (error == 0.0 ? 0.0 : std::numeric_limits<double>::infinity());
    auto& w = worst[what];
    if (!(rel <= w.first)) {
      char buf[32];
      std::snprintf(buf, sizeof buf, "%.3e", scale);
      w = {rel, where + ", scale " + buf};
    }
    if (!(rel <= tolerance)) ok = false;
  }
};

struct Reference {
  ck::Evaluation ev;
  std::vector<std::int64_t> id;  // grain ids; LAMMPS ID = id + 1
  Eigen::Matrix3d qt;            // Qᵀ: simulation frame → LAMMPS frame
};

Reference evaluate_packing(const std::string& path, const std::string& shape) {
  auto reader = creepkit::io::open_trajectory(path);
  const ck::Frame frame = reader->read_frame(reader->n_frames() - 1);
  const ck::State state = ck::state_from_frame(frame);
  const auto params = reader->parameters();
  if (!params) throw std::runtime_error(path + ": no /parameters (contact model)");
  ck::ContactModel model = creepkit::io::packing_parameters_from_json(*params).model;
  if (!shape.empty()) {
    model.shapes = {ck::make_shape(shape, 1.0)};
    model.law.normalising_volume = model.shapes.front().volume();
  }
  Reference r;
  r.ev = ck::evaluate_configuration(state, model);
  if (!r.ev.ok()) throw std::runtime_error(path + ": the built-in evaluation flagged grains or pairs");
  r.id = frame.id;
  r.qt = state.cell.rotation_from_triangular().transpose();
  return r;
}

void compare_contacts(const Reference& ref, const std::string& pairs_path, Report& report) {
  std::map<std::int64_t, std::size_t> index_of_tag;
  for (std::size_t i = 0; i < ref.id.size(); ++i) index_of_tag[ref.id[i] + 1] = i;
  std::map<std::pair<std::size_t, std::size_t>, const ck::ContactRecord*> expected;
  for (const ck::ContactRecord& c : ref.ev.contacts)
    expected[{static_cast<std::size_t>(c.i), static_cast<std::size_t>(c.j)}] = &c;
  std::size_t matched = 0;
  for (const auto& row : read_rows(pairs_path, "ITEM: ENTRIES", 12)) {
    if (!(row[11] > 0.0)) continue;  // within the cut-off, not overlapping
    std::size_t a = index_of_tag.at(static_cast<std::int64_t>(row[0]));
    std::size_t b = index_of_tag.at(static_cast<std::int64_t>(row[1]));
    Vec f(row[2], row[3], row[4]), ma(row[5], row[6], row[7]), mb(row[8], row[9], row[10]);
    if (a > b) {  // the engine stores i < j: F_{i←j} = −F_{j←i}, moments swap
      std::swap(a, b);
      f = -f;
      std::swap(ma, mb);
    }
    const auto it = expected.find({a, b});
    if (it == expected.end() || it->second == nullptr)
      throw std::runtime_error(pairs_path + ": contact of grains " + std::to_string(a) + ", " + std::to_string(b) +
                               (it == expected.end() ? " is not a contact of the engine" : " listed twice"));
    const ck::ContactRecord& c = *it->second;
    it->second = nullptr;
    ++matched;
    const std::string where = "grains " + std::to_string(a) + "-" + std::to_string(b);
    report.add("contact force", (f - ref.qt * c.force).norm(), c.force.norm(), where);
    report.add("contact moment", (ma - ref.qt * c.moment_i).norm(), c.moment_i.norm(), where);
    report.add("contact moment", (mb - ref.qt * c.moment_j).norm(), c.moment_j.norm(), where);
    report.add("contact volume", std::abs(row[11] - c.volume), c.volume, where);
  }
  if (matched != ref.ev.contacts.size())
    throw std::runtime_error(pairs_path + ": " + std::to_string(matched) + " contacts, the engine has " +
                             std::to_string(ref.ev.contacts.size()));
  std::printf("contacts         %zu\n", matched);
}

void compare_grains(const Reference& ref, const std::string& grains_path, Report& report) {
  const std::size_t n = ref.id.size();
  std::vector<double> force_scale(n, 0.0), moment_scale(n, 0.0), energy(n, 0.0);
  for (const ck::ContactRecord& c : ref.ev.contacts) {
    const auto i = static_cast<std::size_t>(c.i), j = static_cast<std::size_t>(c.j);
    force_scale[i] += c.force.norm();
    force_scale[j] += c.force.norm();
    moment_scale[i] += c.moment_i.norm();
    moment_scale[j] += c.moment_j.norm();
    energy[i] += 0.5 * c.energy;
    energy[j] += 0.5 * c.energy;
  }
  const auto rows = read_rows(grains_path, "ITEM: ATOMS", 8);
  if (rows.size() != n) throw std::runtime_error(grains_path + ": " + std::to_string(rows.size()) + " atoms, not " + std::to_string(n));
  std::map<std::int64_t, std::size_t> index_of_tag;
  for (std::size_t i = 0; i < n; ++i) index_of_tag[ref.id[i] + 1] = i;
  for (const auto& row : rows) {
    const std::size_t i = index_of_tag.at(static_cast<std::int64_t>(row[0]));
    const Vec f(row[1], row[2], row[3]), m(row[4], row[5], row[6]);
    const std::string where = "grain " + std::to_string(i);
    report.add("grain force", (f - ref.qt * ref.ev.force[i]).norm(), force_scale[i], where);
    report.add("grain torque", (m - ref.qt * ref.ev.moment[i]).norm(), moment_scale[i], where);
    report.add("grain energy", std::abs(row[7] - energy[i]), energy[i], where);
  }
}

void compare_totals(const Reference& ref, const Values& v, Report& report) {
  report.add("total energy", std::abs(v.energy - ref.ev.energy), ref.ev.energy, "U");
  const Eigen::Matrix3d s = ref.qt * ref.ev.sigma_int * ref.qt.transpose();
  const double lmp[6] = {v.pressure[0], v.pressure[1], v.pressure[2], v.pressure[3], v.pressure[4], v.pressure[5]};
  const double eng[6] = {s(0, 0), s(1, 1), s(2, 2), s(0, 1), s(0, 2), s(1, 2)};
  double err = 0.0;
  for (int k = 0; k < 6; ++k) err = std::max(err, std::abs(lmp[k] - eng[k]));
  report.add("pressure tensor", err, s.cwiseAbs().maxCoeff(), "max_ab");
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 6 && argc != 7) {
    std::cerr << "usage: compare_with_engine PACKING.h5 GRAINS.dump PAIRS.dump VALUES.txt TOLERANCE [SHAPE]\n";
    return 2;
  }
  try {
    Report report;
    report.tolerance = std::stod(argv[5]);
    const Reference ref = evaluate_packing(argv[1], argc == 7 ? argv[6] : "");
    compare_contacts(ref, argv[3], report);
    compare_grains(ref, argv[2], report);
    compare_totals(ref, read_values(argv[4]), report);
    for (const auto& [what, w] : report.worst)
      std::printf("%-16s %.3e  (%s)\n", what.c_str(), w.first, w.second.c_str());
    std::printf("%s (tolerance %.1e)\n", report.ok ? "agree" : "DISAGREE", report.tolerance);
    return report.ok ? 0 : 1;
  } catch (const std::exception& e) {
    std::cerr << "compare_with_engine: " << e.what() << "\n";
    return 1;
  }
}
