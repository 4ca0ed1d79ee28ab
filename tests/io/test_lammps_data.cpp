// io::read_lammps_data and io::state_from_lammps_data on synthetic data files in the layouts LAMMPS'
// write_data and creepkit-export write: a tilted box with an origin away from 0, image flags, atoms out of
// id order, 17-digit numbers. The expected state is built independently: the symmetric cell is
// sqrtm(h_Lᵀ h_L) through its eigen-decomposition, the rotation R = h_sym h_L⁻¹, the lattice coordinates
// h_L⁻¹ (x − origin) + n. Bad files are refused with one line naming the file and the field.
#include "creepkit/io/lammps_data.hpp"
#include "support/files.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <cstdio>
#include <random>
#include <string>

namespace fs = std::filesystem;
using namespace creepkit;
using Eigen::Matrix3d;
using Eigen::Quaterniond;
using Eigen::Vector3d;

namespace lammps_data_test {  // named: the test sources share one unit in a unity build

constexpr int kN = 7;

struct Synthetic {
  Matrix3d h_l;
  Vector3d origin{-1.25, 0.5, 2.0};
  std::vector<Vector3d> s;               // lattice coordinates in [0, 1)
  std::vector<Eigen::Vector3i> image;
  std::vector<Quaterniond> q;
};

Synthetic make_synthetic() {
  Synthetic c;
  c.h_l << 4.5, 0.9, -1.1, 0.0, 4.1, 0.7, 0.0, 0.0, 4.8;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> g(0.0, 1.0);
  for (int i = 0; i < kN; ++i) {
    c.s.emplace_back(u(rng), u(rng), u(rng));
    c.image.emplace_back(i % 3 - 1, (2 * i) % 5 - 2, i % 2);
    const double w = g(rng), x = g(rng), y = g(rng), z = g(rng);
    c.q.push_back(Quaterniond(w, x, y, z).normalized());
  }
  return c;
}

std::string num(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

enum class Layout { kExport, kWriteDataFix, kEllipsoid, kHybrid };

/// The data file; atom i has LAMMPS id 10 + 3 (kN − i) (descending in the file).
std::string data_text(const Synthetic& c, Layout layout) {
  const Matrix3d& h = c.h_l;
  std::string t = "LAMMPS data file via write_data, version 29 Sep 2021, timestep = 0\n\n";
  t += std::to_string(kN) + " atoms\n1 atom types\n";
  if (layout == Layout::kEllipsoid) t += std::to_string(kN) + " ellipsoids\n";
  t += "\n" + num(c.origin[0]) + " " + num(c.origin[0] + h(0, 0)) + " xlo xhi\n";
  t += num(c.origin[1]) + " " + num(c.origin[1] + h(1, 1)) + " ylo yhi\n";
  t += num(c.origin[2]) + " " + num(c.origin[2] + h(2, 2)) + " zlo zhi\n";
  t += num(h(0, 1)) + " " + num(h(0, 2)) + " " + num(h(1, 2)) + " xy xz yz\n\n";
  const char* style = layout == Layout::kEllipsoid ? "ellipsoid" : layout == Layout::kHybrid ? "hybrid" : "sphere";
  t += std::string("Atoms # ") + style + "\n\n";
  for (int i = 0; i < kN; ++i) {
    const Vector3d x = c.origin + h * c.s[i];
    const std::string pos = num(x[0]) + " " + num(x[1]) + " " + num(x[2]);
    t += std::to_string(10 + 3 * (kN - i)) + " 1 ";
    if (layout == Layout::kEllipsoid) t += "1 1.5 " + pos;
    else if (layout == Layout::kHybrid) t += pos + " 1 1.5 1";  // hybrid sphere ellipsoid: diameter density ellipsoidflag
    else t += "1 1.6539866862653764 " + pos;
    for (int a = 0; a < 3; ++a) t += " " + std::to_string(c.image[i][a]);
    t += "\n";
  }
  t += "\nVelocities\n\n";
  for (int i = 0; i < kN; ++i) t += std::to_string(10 + 3 * (kN - i)) + " 0 0 0 0 0 0\n";
  const char* header = layout == Layout::kExport        ? "Quaternions"
                       : layout == Layout::kWriteDataFix ? "q # d_quat"
                                                         : "Ellipsoids";
  t += std::string("\n") + header + "\n\n";
  for (int i = kN - 1; i >= 0; --i) {
    t += std::to_string(10 + 3 * (kN - i));
    if (layout == Layout::kEllipsoid || layout == Layout::kHybrid) t += " 1 1 1";
    for (double v : {c.q[i].w(), c.q[i].x(), c.q[i].y(), c.q[i].z()}) t += " " + num(v);
    t += "\n";
  }
  return t;
}

fs::path write(const std::string& name, const std::string& text) {
  const fs::path p = test::scratch_dir("lammps-data") / name;
  std::FILE* f = std::fopen(p.c_str(), "w");
  std::fwrite(text.data(), 1, text.size(), f);
  std::fclose(f);
  return p;
}

void expect_state(const Synthetic& c, const io::LammpsImport& im) {
  // Independent symmetric square root of g = h_Lᵀ h_L.
  const Eigen::SelfAdjointEigenSolver<Matrix3d> es(c.h_l.transpose() * c.h_l);
  const Matrix3d h_sym = es.eigenvectors() * es.eigenvalues().cwiseSqrt().asDiagonal() * es.eigenvectors().transpose();
  const Matrix3d r = h_sym * c.h_l.inverse();
  EXPECT_LT((im.state.cell.h() - h_sym).norm(), 1e-14 * h_sym.norm());
  EXPECT_LT((im.rotation - r).norm(), 1e-14);
  EXPECT_NEAR(im.rotation.determinant(), 1.0, 1e-14);
  ASSERT_EQ(im.state.size(), static_cast<std::size_t>(kN));
  for (int k = 0; k < kN; ++k) {
    const int i = kN - 1 - k;  // ascending LAMMPS id = descending i
    const Vector3d su = c.s[i] + c.image[i].cast<double>();
    EXPECT_LT((im.state.s_unwrapped[k] - su).norm(), 1e-14) << k;
    const Quaterniond expected = Quaterniond(r) * c.q[i];
    const double d = std::min((im.state.q[k].coeffs() - expected.coeffs()).norm(),
                              (im.state.q[k].coeffs() + expected.coeffs()).norm());
    EXPECT_LT(d, 1e-14) << k;
  }
}

TEST(LammpsData, ReadsTheLayoutsOfCreepkitExportAndWriteDataIntoTheSymmetricGauge) {
  const Synthetic c = make_synthetic();
  struct Case {
    Layout layout;
    const char* file;
    const char* style;
    const char* section;
  };
  for (const Case& k : {Case{Layout::kExport, "export.data", "", "Quaternions"},
                        Case{Layout::kWriteDataFix, "fix.data", "", "q"},
                        Case{Layout::kEllipsoid, "ellipsoid.data", "", "Ellipsoids"},
                        Case{Layout::kHybrid, "hybrid.data", "hybrid sphere ellipsoid", "Ellipsoids"}}) {
    SCOPED_TRACE(k.file);
    io::LammpsDataOptions o;
    o.atom_style = k.style;
    const io::LammpsData d = io::read_lammps_data(write(k.file, data_text(c, k.layout)), o);
    EXPECT_EQ(d.orientation_section, k.section);
    EXPECT_TRUE(d.has_image);
    EXPECT_EQ(d.id.front(), 13);
    EXPECT_EQ((d.origin - c.origin).norm(), 0.0);
    EXPECT_EQ(d.diameter.size(), k.layout == Layout::kEllipsoid ? 0u : static_cast<std::size_t>(kN));
    expect_state(c, io::state_from_lammps_data(d));
  }
}

void expect_refused(const std::string& name, const std::string& text, const std::string& message,
                    const io::LammpsDataOptions& o = {}) {
  const fs::path p = write(name, text);
  try {
    io::read_lammps_data(p, o);
    ADD_FAILURE() << name << " was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), testing::StartsWith(p.string() + ": ")) << name;
    EXPECT_THAT(e.what(), testing::HasSubstr(message)) << name;
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << name;
  }
}

std::string replace(std::string t, const std::string& from, const std::string& to) {
  const std::size_t at = t.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return t.replace(at, from.size(), to);
}

TEST(LammpsData, RefusesBadFilesWithOneLineNamingTheField) {
  const Synthetic c = make_synthetic();
  const std::string good = data_text(c, Layout::kExport);
  const std::size_t quat = good.find("\nQuaternions");
  expect_refused("noquat.data", good.substr(0, quat), "Quaternions: no orientations");
  const std::size_t second_atom = good.find('\n', good.find("Atoms # sphere\n\n") + 17);
  expect_refused("truncated.data", good.substr(0, second_atom + 1), "Atoms: 1 rows, the header says 7 atoms");
  expect_refused("shortquat.data", good.substr(0, good.rfind('\n', good.size() - 2) + 1), "has no row in the section");
  const Vector3d x0 = c.origin + c.h_l * c.s[0];
  expect_refused("nan.data", replace(good, " " + num(x0[0]) + " ", " nan "), "x 'nan' is not a finite number");
  const std::string box_line = num(c.origin[0]) + " " + num(c.origin[0] + c.h_l(0, 0)) + " xlo xhi";
  expect_refused("negbox.data", replace(good, box_line, num(c.origin[0]) + " " + num(c.origin[0] - 1.0) + " xlo xhi"),
                 "xlo xhi " + num(c.origin[0]) + " " + num(c.origin[0] - 1.0) + ": the box length is not positive");
  expect_refused("nobox.data", replace(good, box_line, ""), "header: no 'xlo xhi' line");
  expect_refused("unitq.data", replace(good, "\nQuaternions\n\n13 ", "\nQuaternions\n\n13 0 0 0 0 #"),
                 "is not a unit quaternion");
  expect_refused("hybrid.data", data_text(c, Layout::kHybrid), "without its sub-styles");
  expect_refused("columns.data", replace(good, "Atoms # sphere", "Atoms # atomic"), "columns, atom style 'atomic'");
}

}  // namespace lammps_data_test
