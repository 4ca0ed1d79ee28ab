// creepkit-export end to end: a synthetic creepkit trajectory (triclinic symmetric-gauge cell, grains with
// non-zero image counters, asymmetric quaternions) is exported as a LAMMPS dump, as extended XYZ and as a
// LAMMPS data file; our LAMMPS reader and small extxyz and data-file parsers in this test must recover the
// lattice, the unwrapped positions
// and the orientations to 1e-12, the per-grain results of an analysis interval exactly, and the shape file
// must be the octahedron of docs/model.md §1.1. Bad input fails with one line and a non-zero exit.
#include "creepkit/core/frame.hpp"
#include "creepkit/io/h5md_writer.hpp"
#include "creepkit/io/result_file.hpp"
#include "creepkit/io/trajectory_reader.hpp"
#include "support/files.hpp"
#include "support/random_draws.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <unistd.h>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sstream>

namespace fs = std::filesystem;
using creepkit::test::slurp;
using namespace creepkit;
using Eigen::Matrix3d;
using Eigen::Quaterniond;
using Eigen::Vector3d;

namespace {

const std::string kExport = std::string(CREEPKIT_BINARY_DIR) + "/bin/creepkit-export";
constexpr int kN = 40;
constexpr int kFrames = 3;

// Frames in the simulation frame: symmetric h (as creepkit-creep keeps it), ids in reverse order.
std::vector<core::Frame> make_frames() {
  std::mt19937_64 rng(2024);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> g(0.0, 1.0);
  std::uniform_int_distribution<int> img(-2, 2);
  std::vector<core::Frame> out;
  for (int f = 0; f < kFrames; ++f) {
    Matrix3d h;
    h << 5.1 - 0.01 * f, 0.7, -0.4, 0.0, 4.8 + 0.005 * f, 0.6, 0.0, 0.0, 5.3 + 0.004 * f;
    core::Frame fr;
    fr.step = 1000 * f;
    fr.time = 12.5 * f;
    fr.cell = core::Cell::from_h(h).symmetric_gauge();
    fr.kind = f == 0 ? core::kFrameStart : (f == 1 ? core::kFrameLog : core::kFrameUniform);
    for (int i = 0; i < kN; ++i) {
      fr.id.push_back(100 + kN - i);
      const Eigen::Vector3d s = creepkit::test::draw_vector3(u, rng);
      fr.position.push_back(fr.cell.to_cartesian(s));
      {
        const int iz = img(rng), iy = img(rng), ix = img(rng);  // in order (GCC's order of the former arguments)
        fr.image.emplace_back(ix, iy, iz);
      }
      Eigen::Quaterniond q = creepkit::test::draw_quaternion(g, rng);
      q.normalize();
      fr.orientation.push_back(q);
    }
    out.push_back(fr);
  }
  return out;
}

void write_trajectory(const std::vector<core::Frame>& frames, const fs::path& path) {
  io::H5mdLayout layout;
  layout.n_grains = kN;
  layout.orientation = true;
  layout.image = true;
  auto w = io::H5mdWriter::create(path, layout, nlohmann::json{{"shape", {{"name", "octahedron"}}}});
  for (const auto& f : frames) w.append(f);
  w.close();
}

// Per-grain results of two intervals for the ids 101..140 (ascending), one invalid grain.
void write_analysis(const fs::path& path) {
  io::ResultFile out(path);
  std::vector<std::int64_t> ids;
  for (int i = 0; i < kN; ++i) ids.push_back(101 + i);
  std::vector<double> gamma, d2, exx;
  std::vector<std::uint8_t> valid;
  for (int p = 0; p < 2; ++p)
    for (int i = 0; i < kN; ++i) {
      const bool ok = i != 5;
      gamma.push_back(ok ? 1e-3 * (p + 1) + 1e-5 * i / 3.0 : std::nan(""));
      d2.push_back(ok ? 2e-4 * (p + 1) + 1e-6 * i / 7.0 : std::nan(""));
      exx.push_back(ok ? -1e-3 * (p + 1) + 1e-6 * i / 11.0 : std::nan(""));
      valid.push_back(ok ? 1 : 0);
    }
  out.write_vector("/pairs/t_a", std::vector<double>{0.0, 12.5}, "t_0");
  out.write_vector("/pairs/t_b", std::vector<double>{12.5, 25.0}, "t_0");
  out.write_vector("/grains/id", ids);
  out.write("/grains/gamma", std::span<const double>(gamma), {2, kN});
  out.write("/grains/D2", std::span<const double>(d2), {2, kN}, "d_p^2");
  out.write("/grains/eps_xx", std::span<const double>(exx), {2, kN});
  out.write("/grains/valid", std::span<const std::uint8_t>(valid), {2, kN});
  out.close();
}

int run_export(const std::string& args, const fs::path& err) {
  const int rc = std::system((kExport + " " + args + " 2> " + err.string()).c_str());
  return WEXITSTATUS(rc);
}

// Sorted-by-id copy of a frame's unwrapped lattice coordinates and rotation matrices.
struct ById {
  std::vector<std::int64_t> id;
  std::vector<Vector3d> su;  // h⁻¹ r^u
  std::vector<Matrix3d> R;
};
ById by_id(const std::vector<std::int64_t>& id, const std::vector<Vector3d>& su, const std::vector<Quaterniond>& q) {
  std::vector<std::size_t> order(id.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return id[a] < id[b]; });
  ById out;
  for (std::size_t k : order) {
    out.id.push_back(id[k]);
    out.su.push_back(su[k]);
    out.R.push_back(q[k].toRotationMatrix());
  }
  return out;
}

// Checks a frame read back from an export against the original: the metric (gauge invariant), a lower
// triangular file cell, equal unwrapped lattice coordinates, and orientations rotated by the same proper
// rotation that takes the original cell to the file cell (Qᵀ = h_file h_orig⁻¹).
void expect_same_frame(const core::Frame& orig, const Matrix3d& h_file, const ById& got) {
  const Matrix3d& h = orig.cell.h();
  EXPECT_LT((h_file.transpose() * h_file - h.transpose() * h).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_EQ(h_file(1, 0), 0.0);
  EXPECT_EQ(h_file(2, 0), 0.0);
  EXPECT_EQ(h_file(2, 1), 0.0);
  const Matrix3d Qt = h_file * h.inverse();
  EXPECT_LT((Qt * Qt.transpose() - Matrix3d::Identity()).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_NEAR(Qt.determinant(), 1.0, 1e-12);
  std::vector<Vector3d> su = orig.unwrapped_lattice();
  const ById want = by_id(orig.id, su, orig.orientation);
  ASSERT_EQ(got.id, want.id);
  for (std::size_t i = 0; i < want.id.size(); ++i) {
    // Unwrapped positions to 1e-12 [d_p] (lattice coordinates times the cell).
    EXPECT_LT((h_file * (got.su[i] - want.su[i])).cwiseAbs().maxCoeff(), 1e-12) << "grain " << want.id[i];
    EXPECT_LT((got.R[i] - Qt * want.R[i]).cwiseAbs().maxCoeff(), 1e-12) << "grain " << want.id[i];
  }
}

// The extra columns of a dump's atoms, by column name, in file order.
std::vector<std::map<std::string, std::string>> dump_atoms(const std::string& text, int frame) {
  std::istringstream in(text);
  std::string line;
  int f = -1;
  std::vector<std::string> cols;
  std::vector<std::map<std::string, std::string>> out;
  while (std::getline(in, line)) {
    if (line.rfind("ITEM: ATOMS", 0) == 0) {
      ++f;
      if (f != frame) continue;
      std::istringstream c(line.substr(11));
      std::string name;
      while (c >> name) cols.push_back(name);
      for (int i = 0; i < kN && std::getline(in, line); ++i) {
        std::istringstream v(line);
        std::map<std::string, std::string> row;
        for (const auto& name2 : cols) v >> row[name2];
        out.push_back(row);
      }
    }
  }
  return out;
}

}  // namespace

TEST(ExportApp, LammpsDumpRoundTripsCellPositionsAndOrientations) {
  ASSERT_TRUE(fs::exists(kExport)) << kExport;
  const fs::path dir = creepkit::test::scratch_dir("export");
  const std::vector<core::Frame> frames = make_frames();
  write_trajectory(frames, dir / "traj.h5");
  const fs::path err = dir / "err.txt";
  ASSERT_EQ(run_export((dir / "traj.h5").string() + " --format lammps-dump -o " + (dir / "out.dump").string() + " -q", err), 0)
      << slurp(err);
  const std::string text = slurp(dir / "out.dump");
  EXPECT_EQ(text.rfind("ITEM: TIME\n", 0), 0u);
  EXPECT_THAT(text, ::testing::HasSubstr("ITEM: BOX BOUNDS xy xz yz pp pp pp\n"));
  EXPECT_THAT(text, ::testing::HasSubstr("ITEM: ATOMS id type x y z ix iy iz quatw quati quatj quatk\n"));
  // The original as creepkit's reader restores it (simulation frame), against the dump read back.
  auto orig = io::open_trajectory(dir / "traj.h5");
  auto back = io::open_trajectory(dir / "out.dump", io::TrajectoryFormat::kLammps);
  EXPECT_TRUE(back->warnings().empty()) << back->warnings().front();
  ASSERT_EQ(back->n_frames(), kFrames);
  for (int f = 0; f < kFrames; ++f) {
    const core::Frame a = orig->read_frame(f);
    const core::Frame b = back->read_frame(f);
    EXPECT_EQ(b.step, a.step);
    EXPECT_EQ(b.time, a.time);
    ASSERT_TRUE(b.has_image());
    ASSERT_TRUE(b.has_orientation());
    for (const auto& q : b.orientation) EXPECT_GE(q.w(), 0.0);  // canonical sign on output
    // Wrapped positions lie in the cell.
    for (std::size_t i = 0; i < b.size(); ++i) {
      const Vector3d s = b.cell.to_lattice(b.position[i]);
      EXPECT_TRUE((s.array() >= -1e-15).all() && (s.array() < 1.0 + 1e-15).all()) << s.transpose();
    }
    expect_same_frame(a, b.cell.h(), by_id(b.id, b.unwrapped_lattice(), b.orientation));
  }
  // --frames selections.
  ASSERT_EQ(run_export((dir / "traj.h5").string() + " --format lammps-dump -o " + (dir / "log.dump").string() +
                    " --frames log --no-time -q",
                err),
            0);
  auto log = io::open_trajectory(dir / "log.dump", io::TrajectoryFormat::kLammps);
  ASSERT_EQ(log->n_frames(), 2);  // the start frame and the log frame
  EXPECT_EQ(log->steps(), (std::vector<std::int64_t>{0, 1000}));
  EXPECT_EQ(slurp(dir / "log.dump").find("ITEM: TIME\n"), std::string::npos);
  ASSERT_EQ(run_export((dir / "traj.h5").string() + " --format lammps-dump -o " + (dir / "k.dump").string() + " --frames 2,0 -q", err), 0);
  EXPECT_EQ(io::open_trajectory(dir / "k.dump", io::TrajectoryFormat::kLammps)->steps(), (std::vector<std::int64_t>{2000, 0}));
}

TEST(ExportApp, ExtxyzRoundTripsAndCarriesPerGrainResults) {
  const fs::path dir = creepkit::test::scratch_dir("export");
  const std::vector<core::Frame> frames = make_frames();
  write_trajectory(frames, dir / "traj.h5");
  write_analysis(dir / "ana.h5");
  const fs::path err = dir / "err.txt";
  ASSERT_EQ(run_export((dir / "traj.h5").string() + " --format extxyz -o " + (dir / "out.xyz").string() + " --analysis " +
                    (dir / "ana.h5").string() + " --interval 12.5:25 -q",
                err),
            0)
      << slurp(err);
  std::ifstream in(dir / "out.xyz");
  auto orig = io::open_trajectory(dir / "traj.h5");
  for (int f = 0; f < kFrames; ++f) {
    std::string line;
    ASSERT_TRUE(std::getline(in, line));
    EXPECT_EQ(std::stoi(line), kN);
    ASSERT_TRUE(std::getline(in, line));
    // Lattice="a1 a2 a3" (vectors one after the other) and the property list.
    const std::size_t l0 = line.find("Lattice=\"") + 9;
    std::istringstream lat(line.substr(l0, line.find('"', l0) - l0));
    Matrix3d h;
    for (int c = 0; c < 3; ++c)
      for (int r = 0; r < 3; ++r) lat >> h(r, c);
    EXPECT_THAT(line, ::testing::HasSubstr(
                          "Properties=species:S:1:pos:R:3:orientation:R:4:id:I:1:map_shift:I:3:gamma:R:1:D2:R:1:eps_xx:R:1:valid:I:1"));
    EXPECT_THAT(line, ::testing::HasSubstr("pbc=\"T T T\""));
    std::vector<std::int64_t> id;
    std::vector<Vector3d> su;
    std::vector<Quaterniond> q;
    std::vector<std::string> gamma, d2, exx, valid;
    for (int i = 0; i < kN; ++i) {
      ASSERT_TRUE(std::getline(in, line));
      std::istringstream v(line);
      std::string species, gs, ds, es, vs;
      Vector3d x;
      double qx, qy, qz, qw;
      std::int64_t gid;
      Eigen::Vector3d n;
      v >> species >> x[0] >> x[1] >> x[2] >> qx >> qy >> qz >> qw >> gid >> n[0] >> n[1] >> n[2] >> gs >> ds >> es >> vs;
      ASSERT_FALSE(v.fail()) << line;
      EXPECT_EQ(species, "octahedron");
      id.push_back(gid);
      su.push_back(h.inverse() * x + n);
      q.emplace_back(qw, qx, qy, qz);  // OVITO's component order X Y Z W in the file
      gamma.push_back(gs);
      d2.push_back(ds);
      exx.push_back(es);
      valid.push_back(vs);
    }
    expect_same_frame(orig->read_frame(f), h, by_id(id, su, q));
    // Interval 1 (t_a = 12.5, t_b = 25) of the analysis file, matched by grain id; NaN for the invalid grain.
    for (int i = 0; i < kN; ++i) {
      const int k = static_cast<int>(id[static_cast<std::size_t>(i)]) - 101;
      if (k == 5) {
        EXPECT_EQ(gamma[static_cast<std::size_t>(i)], "nan");
        EXPECT_EQ(valid[static_cast<std::size_t>(i)], "0");
        continue;
      }
      EXPECT_EQ(std::stod(gamma[static_cast<std::size_t>(i)]), 2e-3 + 1e-5 * k / 3.0);
      EXPECT_EQ(std::stod(d2[static_cast<std::size_t>(i)]), 4e-4 + 1e-6 * k / 7.0);
      EXPECT_EQ(std::stod(exx[static_cast<std::size_t>(i)]), -2e-3 + 1e-6 * k / 11.0);
      EXPECT_EQ(valid[static_cast<std::size_t>(i)], "1");
    }
  }
  // The same per-grain columns in a LAMMPS dump, interval by index.
  ASSERT_EQ(run_export((dir / "traj.h5").string() + " --format lammps-dump -o " + (dir / "r.dump").string() + " --analysis " +
                    (dir / "ana.h5").string() + " --interval 0 -q",
                err),
            0)
      << slurp(err);
  const auto rows = dump_atoms(slurp(dir / "r.dump"), 2);
  ASSERT_EQ(rows.size(), static_cast<std::size_t>(kN));
  for (const auto& r : rows) {
    const int k = std::stoi(r.at("id")) - 101;
    if (k == 5) {
      EXPECT_EQ(r.at("D2"), "nan");
      continue;
    }
    EXPECT_EQ(std::stod(r.at("gamma")), 1e-3 + 1e-5 * k / 3.0);
    EXPECT_EQ(std::stod(r.at("D2")), 2e-4 + 1e-6 * k / 7.0);
    EXPECT_EQ(std::stod(r.at("eps_xx")), -1e-3 + 1e-6 * k / 11.0);
  }
}

TEST(ExportApp, ShapeFileIsTheOctahedronWithUnitInsphereDiameter) {
  const fs::path dir = creepkit::test::scratch_dir("export");
  write_trajectory(make_frames(), dir / "traj.h5");
  const fs::path err = dir / "err.txt";
  ASSERT_EQ(run_export((dir / "traj.h5").string() + " --format extxyz -o " + (dir / "shape.xyz").string() + " -q", err), 0)
      << slurp(err);
  std::ifstream in(dir / "shape.octahedron.obj");
  ASSERT_TRUE(in.good());
  std::vector<Vector3d> v;
  std::vector<std::vector<int>> faces;
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream s(line);
    std::string tag;
    s >> tag;
    if (tag == "v") {
      Vector3d x;
      s >> x[0] >> x[1] >> x[2];
      v.push_back(x);
    } else if (tag == "f") {
      std::vector<int> face;
      int k;
      while (s >> k) face.push_back(k - 1);
      faces.push_back(face);
    }
  }
  ASSERT_EQ(v.size(), 6u);
  ASSERT_EQ(faces.size(), 8u);
  for (const auto& x : v) EXPECT_NEAR(x.norm(), std::sqrt(3.0) / 2.0, 1e-15);  // circumradius R = (√3/2) d_p
  for (const auto& face : faces) {
    ASSERT_EQ(face.size(), 3u);
    const Vector3d a = v[static_cast<std::size_t>(face[0])], b = v[static_cast<std::size_t>(face[1])],
                   c = v[static_cast<std::size_t>(face[2])];
    const Vector3d n = (b - a).cross(c - a).normalized();
    EXPECT_NEAR(n.dot(a), 0.5, 1e-15);  // outward (counter-clockwise) faces at the in-radius d_p/2
  }
}

// A LAMMPS data file of creepkit-export --format lammps-data read back: box, atoms (sphere columns),
// quaternions; LAMMPS IDs are grain ids + 1.
struct DataFile {
  Matrix3d h = Matrix3d::Zero();
  std::vector<std::int64_t> id;
  std::vector<Vector3d> su;
  std::vector<Quaterniond> q;
  std::vector<double> diameter, density;
};
DataFile read_data_file(const std::string& text) {
  std::istringstream in(text);
  std::string line;
  DataFile d;
  std::map<std::int64_t, std::size_t> row_of;
  std::vector<Vector3d> x;
  std::vector<Eigen::Vector3i> image;
  std::string section;
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    if (line.find("xlo xhi") != std::string::npos) ls >> d.h(0, 0) >> d.h(0, 0);
    else if (line.find("ylo yhi") != std::string::npos) ls >> d.h(1, 1) >> d.h(1, 1);
    else if (line.find("zlo zhi") != std::string::npos) ls >> d.h(2, 2) >> d.h(2, 2);
    else if (line.find("xy xz yz") != std::string::npos) ls >> d.h(0, 1) >> d.h(0, 2) >> d.h(1, 2);
    else if (line.rfind("Atoms # sphere", 0) == 0 || line.rfind("Quaternions", 0) == 0) section = line;
    else if (!line.empty() && section.rfind("Atoms", 0) == 0) {
      std::int64_t tag = 0;
      int type = 0;
      double dia = 0.0, rho = 0.0;
      Vector3d r;
      Eigen::Vector3i n;
      ls >> tag >> type >> dia >> rho >> r.x() >> r.y() >> r.z() >> n.x() >> n.y() >> n.z();
      EXPECT_EQ(type, 1);
      row_of[tag] = d.id.size();
      d.id.push_back(tag - 1);
      d.diameter.push_back(dia);
      d.density.push_back(rho);
      x.push_back(r);
      image.push_back(n);
    } else if (!line.empty() && section == "Quaternions") {
      std::int64_t tag = 0;
      double w = 0, a = 0, b = 0, c = 0;
      ls >> tag >> w >> a >> b >> c;
      d.q.resize(d.id.size());
      d.q.at(row_of.at(tag)) = Quaterniond(w, a, b, c);
    }
  }
  for (std::size_t i = 0; i < x.size(); ++i) d.su.push_back(d.h.inverse() * x[i] + image[i].cast<double>());
  return d;
}

TEST(ExportApp, LammpsDataHoldsOneFrameInTheTriangularGaugeWithItsQuaternions) {
  const fs::path dir = creepkit::test::scratch_dir("export");
  const std::vector<core::Frame> frames = make_frames();
  write_trajectory(frames, dir / "traj.h5");
  const fs::path err = dir / "err.txt";
  const std::string traj = (dir / "traj.h5").string();
  ASSERT_EQ(run_export(traj + " --format lammps-data -o " + (dir / "last.data").string() + " -q", err), 0) << slurp(err);
  const std::string text = slurp(dir / "last.data");
  EXPECT_THAT(text, ::testing::HasSubstr("\n40 atoms\n1 atom types\n"));
  const DataFile d = read_data_file(text);
  ASSERT_EQ(d.q.size(), static_cast<std::size_t>(kN));
  // The last frame by default: its cell, unwrapped positions and orientations, rotated by one Qᵀ.
  auto orig = io::open_trajectory(dir / "traj.h5");
  expect_same_frame(orig->read_frame(kFrames - 1), d.h, by_id(d.id, d.su, d.q));
  for (std::size_t i = 0; i < d.q.size(); ++i) {
    EXPECT_NEAR(d.diameter[i], 1.0, 1e-15);                                      // in-sphere diameter d_p
    EXPECT_NEAR(d.density[i] * M_PI / 6.0, std::sqrt(3.0) / 2.0, 1e-15);         // mass = octahedron volume
    EXPECT_NEAR(d.q[i].norm(), 1.0, 1e-15);
  }
  ASSERT_EQ(run_export(traj + " --format lammps-data -o " + (dir / "first.data").string() + " --frames 0 -q", err), 0);
  const DataFile d0 = read_data_file(slurp(dir / "first.data"));
  expect_same_frame(orig->read_frame(0), d0.h, by_id(d0.id, d0.su, d0.q));
  // One frame only; a tilt LAMMPS refuses is refused here.
  EXPECT_EQ(run_export(traj + " --format lammps-data -o " + (dir / "two.data").string() + " --frames 0,1", err), 2);
  EXPECT_THAT(slurp(err), ::testing::HasSubstr("writes one frame"));
  std::vector<core::Frame> tilted = make_frames();
  Matrix3d h;
  h << 5.0, 2.6, 0.0, 0.0, 5.0, 0.0, 0.0, 0.0, 5.0;  // upper triangular already: xy = 2.6 > lx/2
  for (auto& f : tilted) f.cell = core::Cell::from_h(h);
  write_trajectory(tilted, dir / "tilted.h5");
  EXPECT_EQ(run_export((dir / "tilted.h5").string() + " --format lammps-data -o " + (dir / "t.data").string(), err), 1);
  EXPECT_THAT(slurp(err), ::testing::HasSubstr("tilt xy = 2.6 exceeds half of lx = 5"));
  EXPECT_FALSE(fs::exists(dir / "t.data"));
}

TEST(ExportCommandLine, FailsWithOneLineNamingTheProblem) {
  const fs::path dir = creepkit::test::scratch_dir("export");
  write_trajectory(make_frames(), dir / "traj.h5");
  write_analysis(dir / "ana.h5");
  const fs::path err = dir / "err.txt";
  const std::string traj = (dir / "traj.h5").string(), out = (dir / "bad.dump").string();
  EXPECT_EQ(run_export("/nonexistent/traj.h5 --format extxyz -o " + out, err), 1);
  std::string msg = slurp(err);
  EXPECT_THAT(msg, ::testing::HasSubstr("/nonexistent/traj.h5"));
  EXPECT_EQ(std::count(msg.begin(), msg.end(), '\n'), 1) << msg;
  EXPECT_EQ(run_export(traj + " --format pdb -o " + out, err), 2);
  EXPECT_THAT(slurp(err), ::testing::HasSubstr("pdb"));
  EXPECT_EQ(run_export(traj + " --format extxyz -o " + out + " --frames 7", err), 1);
  EXPECT_THAT(slurp(err), ::testing::HasSubstr("frame 7 is outside [0, 3)"));
  EXPECT_EQ(run_export(traj + " --format extxyz -o " + out + " --analysis " + (dir / "ana.h5").string() + " --interval 2", err), 1);
  msg = slurp(err);
  EXPECT_THAT(msg, ::testing::HasSubstr("ana.h5"));
  EXPECT_THAT(msg, ::testing::HasSubstr("outside [0, 2)"));
  EXPECT_EQ(run_export(traj + " --format extxyz -o " + out + " --analysis " + (dir / "ana.h5").string() + " --interval 1:2", err), 1);
  EXPECT_THAT(slurp(err), ::testing::HasSubstr("no interval with t_a = 1"));
  EXPECT_EQ(run_export(traj + " --format extxyz -o " + out + " --analysis " + (dir / "ana.h5").string(), err), 2);
  EXPECT_FALSE(fs::exists(out));
  EXPECT_EQ(std::system((kExport + " --help > " + err.string()).c_str()), 0);
  msg = slurp(err);
  for (const char* s : {"--format", "--frames", "--analysis", "--interval", "--shape-file", "Particle types", ".obj",
                        "quatw", "X Y Z W"})
    EXPECT_THAT(msg, ::testing::HasSubstr(s));
}
