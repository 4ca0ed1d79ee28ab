// Bad input gives one std::runtime_error line naming the file, the dataset or line, and the problem.
#include "creepkit/io/h5md_writer.hpp"
#include "creepkit/io/trajectory_reader.hpp"
#include "io_test_util.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <hdf5.h>

#include <fstream>
#include <functional>
#include <sstream>

namespace ck = creepkit;
using ck::test::temp_path;
using testing::HasSubstr;

namespace {

/// The error of opening `path` and reading every frame; "" if none.
std::string error_of(const std::filesystem::path& path, ck::io::TrajectoryFormat fmt = ck::io::TrajectoryFormat::kAuto) {
  try {
    auto r = ck::io::open_trajectory(path, fmt);
    for (std::int64_t k = 0; k < r->n_frames(); ++k) r->read_frame(k);
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.find('\n'), std::string::npos) << "one line: " << m;
    return m;
  }
  return "";
}

// ---- LAMMPS ---------------------------------------------------------------------------------------

std::string dump_frame(long step, int n, const std::string& box, const std::vector<std::string>& atoms,
                       const std::string& cols = "id type x y z") {
  std::ostringstream s;
  s << "ITEM: TIMESTEP\n" << step << "\nITEM: NUMBER OF ATOMS\n" << n << "\nITEM: BOX BOUNDS pp pp pp\n" << box
    << "ITEM: ATOMS " << cols << "\n";
  for (const auto& a : atoms) s << a << "\n";
  return s.str();
}

const std::string kBox = "0 10\n0 10\n0 10\n";
const std::vector<std::string> kAtoms = {"1 1 1.000000001 2.000000001 3.000000001", "2 1 4 5 6", "3 1 7 8 9.5"};

std::filesystem::path write_text(const std::string& name, const std::string& text) {
  const auto p = temp_path(name);
  std::ofstream(p) << text;
  return p;
}

}  // namespace

TEST(BadInput, MissingFileIsNamed) {
  const auto p = temp_path("does_not_exist.h5md");
  for (auto fmt : {ck::io::TrajectoryFormat::kAuto, ck::io::TrajectoryFormat::kH5md, ck::io::TrajectoryFormat::kLammps}) {
    const std::string m = error_of(p, fmt);
    EXPECT_THAT(m, HasSubstr(p.string()));
    EXPECT_THAT(m, HasSubstr("no such file"));
  }
}

TEST(BadInput, GoodHandWrittenDumpReads) {
  const auto p = write_text("good.dump", dump_frame(0, 3, kBox, kAtoms) + dump_frame(5, 3, kBox, kAtoms));
  EXPECT_EQ(error_of(p), "");
  auto r = ck::io::open_trajectory(p);
  EXPECT_EQ(r->n_frames(), 2);
  EXPECT_EQ(r->read_frame(1).position[2], Eigen::Vector3d(7, 8, 9.5));
}

TEST(BadInput, TruncatedDumpNamesTheLine) {
  std::string text = dump_frame(0, 3, kBox, kAtoms) + dump_frame(5, 3, kBox, kAtoms);
  text.resize(text.size() - 20);  // cut inside the last frame's atom lines (no final newline)
  const auto p = write_text("trunc.dump", text);
  const std::string m = error_of(p);
  EXPECT_THAT(m, HasSubstr(p.string()));
  EXPECT_THAT(m, HasSubstr("line 24: truncated dump"));  // line 23 is cut, line 24 is missing
  const auto q = write_text("trunc2.dump", dump_frame(0, 3, kBox, kAtoms) + "ITEM: TIMESTEP\n5\nITEM: NUMBER OF ATOMS\n");
  const std::string m2 = error_of(q);
  EXPECT_THAT(m2, HasSubstr("truncated"));
  EXPECT_THAT(m2, HasSubstr("line 16"));
  std::vector<std::string> two(kAtoms.begin(), kAtoms.begin() + 2);
  const auto s = write_text("trunc3.dump", dump_frame(0, 3, kBox, two));
  EXPECT_THAT(error_of(s), HasSubstr("has 2 of 3 atom lines"));
}

TEST(BadInput, ChangingNumberOfAtomsIsRejected) {
  std::vector<std::string> four = kAtoms;
  four.push_back("4 1 1 1 1");
  const auto p = write_text("nchange.dump", dump_frame(0, 3, kBox, kAtoms) + dump_frame(5, 4, kBox, four));
  const std::string m = error_of(p);
  EXPECT_THAT(m, HasSubstr("line 16"));
  EXPECT_THAT(m, HasSubstr("N must not change"));
}

TEST(BadInput, NanCoordinateNamesLineAndColumn) {
  std::vector<std::string> bad = kAtoms;
  bad[1] = "2 1 4 nan 6";
  const auto p = write_text("nan.dump", dump_frame(0, 3, kBox, kAtoms) + dump_frame(5, 3, kBox, bad));
  const std::string m = error_of(p);
  EXPECT_THAT(m, HasSubstr("line 23"));
  EXPECT_THAT(m, HasSubstr("column 4"));
  EXPECT_THAT(m, HasSubstr("not finite"));
  bad[1] = "2 1 4 inf 6";
  EXPECT_THAT(error_of(write_text("inf.dump", dump_frame(0, 3, kBox, bad))), HasSubstr("not finite"));
}

TEST(BadInput, DuplicatedIdIsRejected) {
  std::vector<std::string> bad = kAtoms;
  bad[2] = "1 1 7 8 9";
  const auto p = write_text("dup.dump", dump_frame(0, 3, kBox, bad));
  const std::string m = error_of(p);
  EXPECT_THAT(m, HasSubstr("duplicated id 1"));
  EXPECT_THAT(m, HasSubstr("line 12"));
}

TEST(BadInput, NonPositiveBoxNamesTheBoxLine) {
  const auto p = write_text("box.dump", dump_frame(0, 3, "0 10\n5 5\n0 10\n", kAtoms));
  const std::string m = error_of(p);
  EXPECT_THAT(m, HasSubstr(p.string()));
  EXPECT_THAT(m, HasSubstr("line 6"));
  EXPECT_THAT(m, HasSubstr("BOX BOUNDS"));
  EXPECT_THAT(error_of(write_text("box2.dump", dump_frame(0, 3, "0 10\n0 x\n0 10\n", kAtoms))), HasSubstr("not a finite number"));
}

TEST(BadInput, JumpLargerThanQuarterWidthCannotBeUnwrapped) {
  std::vector<std::string> moved = kAtoms;
  moved[1] = "2 1 7.6 5 6";  // 3.6 > w_min/4 = 2.5, and not an image jump either
  const auto p = write_text("jump.dump", dump_frame(0, 3, kBox, kAtoms) + dump_frame(5, 3, kBox, moved));
  const std::string m = error_of(p);
  EXPECT_THAT(m, HasSubstr("line 23"));
  EXPECT_THAT(m, HasSubstr("grain id 2"));
  EXPECT_THAT(m, HasSubstr("w_min/4"));
  // with image counters the same jump is fine
  std::vector<std::string> a = {"1 1 1 2 3 0 0 0", "2 1 4 5 6 0 0 0", "3 1 7 8 9 0 0 0"};
  std::vector<std::string> b = {"1 1 1 2 3 0 0 0", "2 1 7.6 5 6 0 0 0", "3 1 7 8 9 0 0 0"};
  const std::string cols = "id type x y z ix iy iz";
  EXPECT_EQ(error_of(write_text("jump_ok.dump", dump_frame(0, 3, kBox, a, cols) + dump_frame(5, 3, kBox, b, cols))), "");
}

TEST(BadInput, MinimumImageUnwrapCountsBoundaryCrossings) {
  std::vector<std::string> a = {"1 1 9.9 2 3", "2 1 4 5 6", "3 1 7 8 0.1"};
  std::vector<std::string> b = {"1 1 0.2 2 3", "2 1 4 5 6", "3 1 7 8 9.8"};
  auto r = ck::io::open_trajectory(write_text("cross.dump", dump_frame(0, 3, kBox, a) + dump_frame(5, 3, kBox, b) +
                                                                dump_frame(9, 3, kBox, a)));
  EXPECT_EQ(r->read_frame(1).image[0], Eigen::Vector3i(1, 0, 0));
  EXPECT_EQ(r->read_frame(1).image[2], Eigen::Vector3i(0, 0, -1));
  EXPECT_EQ(r->read_frame(2).image[0], Eigen::Vector3i::Zero());
  const auto u = r->read_frame(1).unwrapped_position();
  EXPECT_NEAR(u[0].x(), 10.2, 1e-12);
  EXPECT_NEAR(u[2].z(), -0.2, 1e-12);
  EXPECT_TRUE(r->unwrapped_by_minimum_image());
  ASSERT_FALSE(r->warnings().empty());
  EXPECT_THAT(r->warnings().back(), HasSubstr("unwrapped between consecutive frames by the minimum image (4 boundary crossings)"));
}

TEST(BadInput, HugeCoordinateWithoutImageCountersNamesLineAndGrain) {
  std::vector<std::string> moved = kAtoms;
  moved[1] = "2 1 1e300 5 6";  // finite, but far beyond any image counter
  const std::string m = error_of(write_text("huge.dump", dump_frame(0, 3, kBox, kAtoms) + dump_frame(5, 3, kBox, moved)));
  EXPECT_THAT(m, HasSubstr("line 23: frame 1, grain id 2 moved"));
  EXPECT_THAT(m, HasSubstr("lattice vectors"));
}

TEST(BadInput, DumpWithoutPositionColumnsOrWithGarbageIsRejected) {
  EXPECT_THAT(error_of(write_text("nocol.dump", dump_frame(0, 3, kBox, kAtoms, "id type vx vy vz"))),
              HasSubstr("no position columns"));
  EXPECT_THAT(error_of(write_text("garbage.dump", "hello\n")), HasSubstr("line 1: expected an ITEM: line"));
  std::vector<std::string> shortline = kAtoms;
  shortline[0] = "1 1 1 2";
  EXPECT_THAT(error_of(write_text("short.dump", dump_frame(0, 3, kBox, shortline))), HasSubstr("line 10: atom line has 4 columns"));
}

TEST(BadInput, UnknownItemSectionsAreSkipped) {
  const std::string extra = "ITEM: UNITS\nlj\nITEM: SOMETHING ELSE\n1 2 3\n4 5 6\n";
  auto r = ck::io::open_trajectory(write_text("skip.dump", extra + dump_frame(0, 3, kBox, kAtoms) + extra +
                                                               dump_frame(5, 3, kBox, kAtoms)));
  EXPECT_EQ(r->n_frames(), 2);
  EXPECT_EQ(r->steps()[1], 5);
}

// ---- H5MD -----------------------------------------------------------------------------------------

namespace {

struct Spec {
  bool position = true;
  int pos_cols = 3;
  bool int_dtype = false;
  bool nan = false;
  bool flat_box = false;
  bool dup_id = false;
  int steps = 2;
  bool four_ids = false;
};

/// A minimal foreign H5MD file (2 frames, 3 particles) written with the raw C API.
std::filesystem::path write_h5md(const std::string& name, const Spec& s) {
  const auto p = temp_path(name);
  const hid_t f = H5Fcreate(p.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  const hid_t lcpl = H5Pcreate(H5P_LINK_CREATE);
  H5Pset_create_intermediate_group(lcpl, 1);
  auto write = [&](const char* path, hid_t type, std::vector<hsize_t> d, const void* buf) {
    const hid_t sp = H5Screate_simple(static_cast<int>(d.size()), d.data(), nullptr);
    const hid_t ds = H5Dcreate2(f, path, type, sp, lcpl, H5P_DEFAULT, H5P_DEFAULT);
    H5Dwrite(ds, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf);
    H5Dclose(ds);
    H5Sclose(sp);
  };
  std::vector<double> pos(2 * 3 * static_cast<std::size_t>(s.pos_cols));
  // No image dataset: each particle moves by 0.27 per axis between the frames, below w_min/4 ≈ 1.23.
  for (std::size_t k = 0; k < pos.size(); ++k) pos[k] = 0.5 + 0.03 * static_cast<double>(k);
  if (s.nan) pos[10] = std::nan("");  // [2][3][3]: frame 1, particle 0, y
  if (s.position) {
    if (s.int_dtype) {
      std::vector<int> ip(pos.size(), 1);
      write("/particles/p/position/value", H5T_NATIVE_INT, {2, 3, static_cast<hsize_t>(s.pos_cols)}, ip.data());
    } else {
      write("/particles/p/position/value", H5T_NATIVE_DOUBLE, {2, 3, static_cast<hsize_t>(s.pos_cols)}, pos.data());
    }
  }
  std::vector<long long> step = {0, 10, 20};
  std::vector<double> time = {0.0, 1.0, 2.0};
  write("/particles/p/position/step", H5T_NATIVE_LLONG, {static_cast<hsize_t>(s.steps)}, step.data());
  write("/particles/p/position/time", H5T_NATIVE_DOUBLE, {2}, time.data());
  double e[18] = {5, 0, 0, 1, 6, 0, 0, 0, 7, 5, 0, 0, 1, 6, 0, 0, 0, 7};
  if (s.flat_box) e[17] = 0;  // frame 1: c = 0
  write("/particles/p/box/edges/value", H5T_NATIVE_DOUBLE, {2, 3, 3}, e);
  long long id[4] = {4, 5, s.dup_id ? 4 : 6, 7};
  write("/particles/p/id", H5T_NATIVE_LLONG, {s.four_ids ? 4u : 3u}, id);
  H5Pclose(lcpl);
  H5Fclose(f);
  return p;
}

}  // namespace

TEST(BadH5md, GoodMinimalFileReads) {
  const auto p = write_h5md("good.h5", {});
  EXPECT_EQ(error_of(p), "");
  auto r = ck::io::open_trajectory(p);
  EXPECT_EQ(r->read_frame(1).id, (std::vector<std::int64_t>{4, 5, 6}));
  EXPECT_EQ(r->read_frame(1).position[1].x(), 0.5 + 0.03 * 12);
}

TEST(BadH5md, MissingDatasetIsNamed) {
  const auto p = write_h5md("missing.h5", {.position = false});
  const std::string m = error_of(p);
  EXPECT_THAT(m, HasSubstr(p.string()));
  EXPECT_THAT(m, HasSubstr("missing dataset /particles/p/position/value"));
}

TEST(BadH5md, WrongShapeIsNamed) {
  const auto p = write_h5md("shape.h5", {.pos_cols = 2});
  const std::string m = error_of(p);
  EXPECT_THAT(m, HasSubstr("/particles/p/position/value: wrong shape [2][3][2], expected [*][*][3]"));
  const auto q = write_h5md("steps.h5", {.steps = 3});
  EXPECT_THAT(error_of(q), HasSubstr("/particles/p/position/step: wrong shape: 3 frames"));
}

TEST(BadH5md, WrongDtypeIsNamed) {
  const auto p = write_h5md("dtype.h5", {.int_dtype = true});
  EXPECT_THAT(error_of(p), HasSubstr("/particles/p/position/value: wrong dtype"));
}

TEST(BadH5md, NanPositionNamesFrameAndParticle) {
  const auto p = write_h5md("nan.h5", {.nan = true});  // element 10 = frame 1, particle 0, y
  const std::string m = error_of(p);
  EXPECT_THAT(m, HasSubstr("/particles/p/position/value: frame 1, particle 0: position is not finite"));
}

TEST(BadH5md, DegenerateBoxNamesTheDataset) {
  const auto p = write_h5md("flat.h5", {.flat_box = true});
  const std::string m = error_of(p);
  EXPECT_THAT(m, HasSubstr("/particles/p/box/edges/value: frame 1:"));
}

TEST(BadH5md, DuplicatedIdsAreRejected) {
  const auto p = write_h5md("dupid.h5", {.dup_id = true});
  EXPECT_THAT(error_of(p), HasSubstr("/particles/p/id: frame 0: duplicated id 4"));
}

TEST(BadH5md, NotAnHdf5FileForcedAsH5md) {
  const auto p = write_text("plain.txt", "ITEM: TIMESTEP\n");
  EXPECT_THAT(error_of(p, ck::io::TrajectoryFormat::kH5md), HasSubstr("not an HDF5 file"));
}

TEST(BadH5md, ReaderOptionsAreChecked) {
  ck::io::ReaderOptions opt;
  opt.length_scale = -1;
  EXPECT_THROW(ck::io::open_trajectory(write_h5md("opt.h5", {}), ck::io::TrajectoryFormat::kAuto, opt),
               std::invalid_argument);
}

TEST(BadH5md, FrameIndexOutOfRangeThrows) {
  auto r = ck::io::open_trajectory(write_h5md("range.h5", {}));
  EXPECT_THROW(r->read_frame(2), std::out_of_range);
  EXPECT_THROW(r->read_frame(-1), std::out_of_range);
}

TEST(BadH5md, ParticleCountDifferingBetweenDatasetsIsAShapeError) {
  const auto p = write_h5md("nids.h5", {.four_ids = true});
  EXPECT_THAT(error_of(p), HasSubstr("/particles/p/id: wrong shape [4], expected [3]"));
}

TEST(BadH5md, WriterRejectsABadLayout) {
  EXPECT_THROW(ck::io::H5mdWriter::create(temp_path("n0.h5md"), {0, false, false, false, {}}), std::invalid_argument);
  EXPECT_THROW(ck::io::H5mdWriter::create(temp_path("obs.h5md"), {2, false, false, false, {{"p", "", false}, {"p", "", true}}}),
               std::invalid_argument);
  EXPECT_THROW(ck::io::H5mdWriter::create(temp_path("par.h5md"), {2, false, false, false, {}}, nlohmann::json::array()),
               std::invalid_argument);
  EXPECT_THROW(ck::io::H5mdWriter::open_append(temp_path("absent.h5md")), std::runtime_error);
}
