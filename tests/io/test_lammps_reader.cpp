// LAMMPS text dumps: the shared triclinic sample and the variants in tests/data/foreign (see README.md
// there) read to the box and positions LAMMPS's own definitions give. Expected values are computed here
// by an independent, deliberately naive parser (istringstream), not by the reader.
#include "creepkit/io/trajectory_reader.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <sstream>

namespace ck = creepkit;
using testing::HasSubstr;

namespace {

const std::string kDir = std::string(CREEPKIT_TEST_DATA_DIR) + "/foreign/";

struct RawFrame {
  long step = 0;
  double bounds[3][3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
  bool tri = false;
  std::vector<std::string> cols;
  std::vector<std::map<std::string, double>> atoms;  // file order
};

std::vector<RawFrame> naive_parse(const std::string& file) {
  std::ifstream in(file);
  std::vector<RawFrame> out;
  std::string line;
  RawFrame cur;
  int natoms = 0;
  while (std::getline(in, line)) {
    if (line == "ITEM: TIMESTEP") {
      std::getline(in, line);
      cur = RawFrame();
      cur.step = std::stol(line);
    } else if (line == "ITEM: NUMBER OF ATOMS") {
      std::getline(in, line);
      natoms = std::stoi(line);
    } else if (line.rfind("ITEM: BOX BOUNDS", 0) == 0) {
      cur.tri = line.find("xy") != std::string::npos;
      for (auto& b : cur.bounds) {
        std::getline(in, line);
        std::istringstream ss(line);
        ss >> b[0] >> b[1];
        if (cur.tri) ss >> b[2];
      }
    } else if (line.rfind("ITEM: ATOMS", 0) == 0) {
      std::istringstream hs(line.substr(11));
      std::string c;
      while (hs >> c) cur.cols.push_back(c);
      for (int a = 0; a < natoms; ++a) {
        std::getline(in, line);
        std::istringstream ss(line);
        std::map<std::string, double> m;
        for (const auto& col : cur.cols) ss >> m[col];
        cur.atoms.push_back(m);
      }
      out.push_back(cur);
    }
  }
  return out;
}

/// LAMMPS manual, "Triclinic (non-orthogonal) simulation boxes": the dump bounds are the bounding box.
struct Box {
  double lo[3], l[3], xy, xz, yz;
};
Box lammps_box(const RawFrame& f) {
  Box b{};
  b.xy = f.tri ? f.bounds[0][2] : 0;
  b.xz = f.tri ? f.bounds[1][2] : 0;
  b.yz = f.tri ? f.bounds[2][2] : 0;
  double xmin = 0, xmax = 0;
  for (double t : {b.xy, b.xz, b.xy + b.xz}) {
    if (t < xmin) xmin = t;
    if (t > xmax) xmax = t;
  }
  b.lo[0] = f.bounds[0][0] - xmin;
  b.l[0] = (f.bounds[0][1] - xmax) - b.lo[0];
  b.lo[1] = f.bounds[1][0] - (b.yz < 0 ? b.yz : 0);
  b.l[1] = (f.bounds[1][1] - (b.yz > 0 ? b.yz : 0)) - b.lo[1];
  b.lo[2] = f.bounds[2][0];
  b.l[2] = f.bounds[2][1] - f.bounds[2][0];
  return b;
}

const std::map<std::string, double>& atom_with_id(const RawFrame& f, long id) {
  for (const auto& a : f.atoms)
    if (static_cast<long>(a.at("id")) == id) return a;
  throw std::runtime_error("no id");
}

bool has_warning(const ck::io::TrajectoryReader& r, const std::string& s) {
  for (const auto& w : r.warnings())
    if (w.find(s) != std::string::npos) return true;
  return false;
}

}  // namespace

TEST(LammpsTriclinicSample, BoxIsTheCellLammpsDefines) {
  auto r = ck::io::open_trajectory(kDir + "lammps_triclinic.dump");
  ASSERT_EQ(r->n_frames(), 3);
  ASSERT_EQ(r->n_grains(), 8);
  EXPECT_EQ(r->steps(), (std::vector<std::int64_t>{0, 10, 20}));
  const auto raw = naive_parse(kDir + "lammps_triclinic.dump");
  ASSERT_EQ(raw.size(), 3u);
  const auto f0 = r->read_frame(0);
  const Eigen::Matrix3d& h = f0.cell.h();
  // the box of this dump as MDAnalysis reads it (its triclinic_dimensions of frame 0)
  EXPECT_NEAR(h(0, 0), 2.98760, 1e-5);
  EXPECT_NEAR(h(1, 1), 2.98760, 1e-5);
  EXPECT_NEAR(h(2, 2), 2.98760, 1e-5);
  EXPECT_NEAR(h(0, 1), 0.59752, 1e-5);
  EXPECT_NEAR(h(0, 2), 0.44814, 1e-5);
  EXPECT_NEAR(h(1, 2), 0.29876, 1e-5);
  for (int k = 0; k < 3; ++k) {
    const auto f = r->read_frame(k);
    const Box b = lammps_box(raw[k]);
    Eigen::Matrix3d want;
    want << b.l[0], b.xy, b.xz, 0, b.l[1], b.yz, 0, 0, b.l[2];
    EXPECT_LE((f.cell.h() - want).cwiseAbs().maxCoeff(), 1e-14) << "frame " << k;
  }
}

TEST(LammpsTriclinicSample, PositionsQuaternionsAndWarnings) {
  auto r = ck::io::open_trajectory(kDir + "lammps_triclinic.dump", ck::io::TrajectoryFormat::kLammps);
  const auto raw = naive_parse(kDir + "lammps_triclinic.dump");
  const auto f1 = r->read_frame(1);
  const Box b = lammps_box(raw[1]);
  ASSERT_EQ(f1.id, (std::vector<std::int64_t>{1, 2, 3, 4, 5, 6, 7, 8}));
  for (std::size_t i = 0; i < 8; ++i) {
    const auto& a = atom_with_id(raw[1], f1.id[i]);
    EXPECT_NEAR(f1.position[i].x(), a.at("x") - b.lo[0], 1e-15);
    EXPECT_NEAR(f1.position[i].y(), a.at("y") - b.lo[1], 1e-15);
    EXPECT_NEAR(f1.position[i].z(), a.at("z") - b.lo[2], 1e-15);
    Eigen::Vector4d q(a.at("c_q[1]"), a.at("c_q[2]"), a.at("c_q[3]"), a.at("c_q[4]"));
    q.normalize();
    ASSERT_TRUE(f1.has_orientation());
    EXPECT_NEAR(f1.orientation[i].w(), q[0], 1e-15);
    EXPECT_NEAR(f1.orientation[i].x(), q[1], 1e-15);
    EXPECT_NEAR(f1.orientation[i].y(), q[2], 1e-15);
    EXPECT_NEAR(f1.orientation[i].z(), q[3], 1e-15);
  }
  EXPECT_NEAR(f1.position[0].y(), -0.0387893, 1e-12);  // slightly outside the box, as LAMMPS leaves it
  // no image counters: unwrapped by minimum image; nothing crosses in this sample
  ASSERT_TRUE(f1.has_image());
  for (const auto& n : f1.image) EXPECT_EQ(n, Eigen::Vector3i::Zero());
  EXPECT_TRUE(has_warning(*r, "significant digits"));
  EXPECT_TRUE(has_warning(*r, "time = step"));
  EXPECT_EQ(r->times(), (std::vector<double>{0, 10, 20}));
  EXPECT_FALSE(r->parameters().has_value());
}

TEST(LammpsQuatwVariant, QuatwColumnsAndItemTimeAreRead) {
  auto a = ck::io::open_trajectory(kDir + "lammps_triclinic.dump");
  auto b = ck::io::open_trajectory(kDir + "lammps_triclinic_quatw_time.dump");
  ASSERT_EQ(b->n_frames(), 3);
  EXPECT_EQ(b->times(), (std::vector<double>{0, 0.05, 0.1}));
  EXPECT_FALSE(has_warning(*b, "time = step"));
  for (int k = 0; k < 3; ++k) {
    const auto fa = a->read_frame(k), fb = b->read_frame(k);
    ASSERT_TRUE(fb.has_orientation());
    for (std::size_t i = 0; i < fa.size(); ++i) EXPECT_TRUE(fa.orientation[i].coeffs() == fb.orientation[i].coeffs());
  }
}

TEST(LammpsQuatColumnsOption, NamedColumnsOverrideAutoDetection) {
  ck::io::ReaderOptions opt;
  opt.quat_columns = {"c_q[1]", "c_q[3]", "c_q[2]", "c_q[4]"};  // deliberately permuted
  auto r = ck::io::open_trajectory(kDir + "lammps_triclinic.dump", ck::io::TrajectoryFormat::kAuto, opt);
  const auto raw = naive_parse(kDir + "lammps_triclinic.dump");
  const auto f = r->read_frame(0);
  const auto& a = atom_with_id(raw[0], 3);
  Eigen::Vector4d q(a.at("c_q[1]"), a.at("c_q[3]"), a.at("c_q[2]"), a.at("c_q[4]"));
  q.normalize();
  EXPECT_NEAR(f.orientation[2].x(), q[1], 1e-15);
  EXPECT_NEAR(f.orientation[2].y(), q[2], 1e-15);
}

TEST(LammpsOrthogonal, UnsortedIdsWithImagesAndItemTimeMatchTheUnwrappedDump) {
  auto w = ck::io::open_trajectory(kDir + "lammps_ortho_wrapped.dump");
  auto u = ck::io::open_trajectory(kDir + "lammps_ortho_unwrapped.dump");
  const auto raw = naive_parse(kDir + "lammps_ortho_wrapped.dump");
  ASSERT_EQ(w->n_frames(), 11);
  ASSERT_EQ(u->n_frames(), 11);
  ASSERT_EQ(w->n_grains(), 32);
  EXPECT_NEAR(w->times()[3], 0.3, 1e-12);  // ITEM: TIME, dt = 0.005, every 20 steps
  EXPECT_EQ(u->times()[3], 60.0);          // no ITEM: TIME: time = step
  EXPECT_FALSE(has_warning(*w, "significant digits"));
  EXPECT_TRUE(has_warning(*w, "units 'lj'"));
  ASSERT_NE(static_cast<long>(raw[0].atoms[0].at("id")), 1) << "the sample should be unsorted";
  int crossings = 0;
  for (int k = 0; k < 11; ++k) {
    const auto fw = w->read_frame(k), fu = u->read_frame(k);
    const Box b = lammps_box(raw[k]);
    EXPECT_DOUBLE_EQ(fw.cell.h()(0, 0), 4.0);
    EXPECT_DOUBLE_EQ(fw.cell.h()(1, 1), 5.0);
    EXPECT_DOUBLE_EQ(fw.cell.h()(2, 2), 6.0);
    EXPECT_EQ(fw.cell.h()(0, 1), 0.0);
    ASSERT_TRUE(std::is_sorted(fw.id.begin(), fw.id.end()));
    EXPECT_EQ(fw.id, fu.id);
    const auto ru = fw.unwrapped_position();
    for (std::size_t i = 0; i < fw.size(); ++i) {
      const auto& a = atom_with_id(raw[k], fw.id[i]);
      EXPECT_EQ(fw.position[i].x(), a.at("x") - b.lo[0]);
      EXPECT_EQ(fw.image[i], Eigen::Vector3i(int(a.at("ix")), int(a.at("iy")), int(a.at("iz"))));
      crossings += fw.image[i] != Eigen::Vector3i::Zero();
      EXPECT_LE((ru[i] - fu.position[i]).norm(), 1e-12) << "frame " << k << " id " << fw.id[i];
    }
  }
  EXPECT_GT(crossings, 0) << "the sample should have grains crossing the boundary";
}

TEST(LammpsTriclinicDeform, MinimumImageUnwrapOfScaledCoordinatesEqualsLammpsImages) {
  auto s = ck::io::open_trajectory(kDir + "lammps_tri_scaled.dump");
  auto w = ck::io::open_trajectory(kDir + "lammps_tri_wrapped.dump");
  auto u = ck::io::open_trajectory(kDir + "lammps_tri_unwrapped.dump");
  ASSERT_EQ(s->n_frames(), 11);
  int crossings = 0;
  for (int k : {0, 1, 5, 10, 3}) {
    const auto fs = s->read_frame(k), fw = w->read_frame(k), fu = u->read_frame(k);
    EXPECT_LE((fs.cell.h() - fw.cell.h()).cwiseAbs().maxCoeff(), 0.0);
    const auto rs = fs.unwrapped_position(), rw = fw.unwrapped_position();
    for (std::size_t i = 0; i < fs.size(); ++i) {
      EXPECT_EQ(fs.image[i], fw.image[i]) << "frame " << k << " grain " << i;
      crossings += fw.image[i] != Eigen::Vector3i::Zero();
      EXPECT_LE((rs[i] - fu.position[i]).norm(), 1e-11);
      EXPECT_LE((rw[i] - fu.position[i]).norm(), 1e-11);
    }
  }
  EXPECT_GT(crossings, 0);
  EXPECT_GT(s->read_frame(10).cell.h()(0, 1), s->read_frame(0).cell.h()(0, 1));  // sheared
}

TEST(LammpsOptions, LengthScaleAndTimePerStepConvertUnits) {
  ck::io::ReaderOptions opt;
  opt.length_scale = 2.5;
  opt.time_per_step = 0.001;
  auto a = ck::io::open_trajectory(kDir + "lammps_tri_wrapped.dump");
  auto b = ck::io::open_trajectory(kDir + "lammps_tri_wrapped.dump", ck::io::TrajectoryFormat::kLammps, opt);
  EXPECT_NEAR(b->times()[2], 40 * 0.001, 1e-15);
  const auto fa = a->read_frame(2), fb = b->read_frame(2);
  EXPECT_LE((fb.cell.h() - 2.5 * fa.cell.h()).cwiseAbs().maxCoeff(), 1e-14);
  for (std::size_t i = 0; i < fa.size(); ++i) EXPECT_LE((fb.position[i] - 2.5 * fa.position[i]).norm(), 1e-13);
}

TEST(TrajectoryFormat, NamesParseAndUnknownNameIsRejected) {
  EXPECT_EQ(ck::io::parse_trajectory_format("auto"), ck::io::TrajectoryFormat::kAuto);
  EXPECT_EQ(ck::io::parse_trajectory_format("h5md"), ck::io::TrajectoryFormat::kH5md);
  EXPECT_EQ(ck::io::parse_trajectory_format("lammps"), ck::io::TrajectoryFormat::kLammps);
  try {
    ck::io::parse_trajectory_format("xyz");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("auto, h5md, lammps"));
  }
}
