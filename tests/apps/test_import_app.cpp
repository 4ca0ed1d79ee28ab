// creepkit-import end to end: the committed N = 64 packing exported as a LAMMPS data file
// (creepkit-export --format lammps-data, the triangular gauge) and imported again must give the packing
// back: cell, unwrapped positions and orientations (up to sign) to 1e-14, the same contacts and the same
// internal pressure; the recorded rotation is the cell's own h = Q h_tri. Bad input fails with one line
// naming the file and the field, a non-zero exit and no output file.
#include "creepkit/core/contact/evaluate.hpp"
#include "creepkit/io/packing_file.hpp"
#include "support/files.hpp"
#include "support/packing_difference.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>

namespace fs = std::filesystem;
using namespace creepkit;

namespace import_app_test {  // named: the test sources share one unit in a unity build

const std::string kBin = std::string(CREEPKIT_BINARY_DIR) + "/bin/";

int run(const std::string& command, const fs::path& err) {
  const int rc = std::system((command + " 2> " + err.string()).c_str());
  return WEXITSTATUS(rc);
}

TEST(ImportApp, AnExportedPackingComesBackEqualTo1e14) {
  const fs::path dir = test::fresh_dir("import-app", "roundtrip");
  const fs::path data = dir / "p.data", out = dir / "p.h5", err = dir / "err.txt";
  ASSERT_EQ(run(kBin + "creepkit-export " + test::kSmallPacking + " --format lammps-data -o " + data.string(), err), 0)
      << test::slurp(err);
  ASSERT_EQ(run(kBin + "creepkit-import " + data.string() + " -o " + out.string(), err), 0) << test::slurp(err);
  const io::Packing a = io::read_packing(test::kSmallPacking), b = io::read_packing(out);
  const test::PackingDifference d = test::packing_difference(a.state, b.state);
  EXPECT_LT(d.cell, 1e-14);
  EXPECT_LT(d.position, 1e-14);
  EXPECT_LT(d.orientation, 1e-14);
  EXPECT_TRUE(b.state.cell.is_symmetric_gauge(1e-15));
  EXPECT_EQ(b.model.shapes.front().name(), "octahedron");
  EXPECT_EQ(b.model.law.normalising_volume, a.model.law.normalising_volume);
  EXPECT_EQ(b.model.law.modulus, a.model.law.modulus);
  // The same contacts, and P = the configuration's internal pressure (no --pressure given).
  const core::Evaluation ea = core::evaluate_configuration(a.state, a.model), eb = core::evaluate_configuration(b.state, b.model);
  EXPECT_EQ(eb.n_contacts, 370);
  EXPECT_EQ(eb.n_contacts, ea.n_contacts);
  EXPECT_NEAR(b.pressure, ea.pressure, 1e-12 * ea.pressure);
  EXPECT_NEAR(b.pressure, a.pressure, 1e-4 * a.pressure);  // jammed at P to the jamming tolerance
  // The rotation taken out is the one the export put in: h = Q h_tri.
  const Eigen::Matrix3d q = a.state.cell.rotation_from_triangular();
  const auto& r = b.parameters["imported"]["rotation"];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) EXPECT_NEAR(r[i][j].get<double>(), q(i, j), 1e-14);

  ASSERT_EQ(run(kBin + "creepkit-import " + data.string() + " -o " + out.string() + " --pressure 1e-3", err), 0);
  EXPECT_EQ(io::read_packing(out).pressure, 1e-3);
}

TEST(ImportApp, RefusesABadFileWithOneLineAndWritesNothing) {
  const fs::path dir = test::fresh_dir("import-app", "bad");
  const fs::path data = dir / "p.data", bad = dir / "bad.data", out = dir / "p.h5", err = dir / "err.txt";
  ASSERT_EQ(run(kBin + "creepkit-export " + test::kSmallPacking + " --format lammps-data -o " + data.string(), err), 0);
  const std::string text = test::slurp(data);
  {
    std::ofstream o(bad);
    o << text.substr(0, text.find("\nQuaternions"));
  }
  EXPECT_EQ(run(kBin + "creepkit-import " + bad.string() + " -o " + out.string(), err), 1);
  const std::string e = test::slurp(err);
  EXPECT_THAT(e, testing::StartsWith("creepkit-import: error: " + bad.string() + ": Quaternions: no orientations"));
  EXPECT_EQ(std::count(e.begin(), e.end(), '\n'), 1) << e;
  EXPECT_FALSE(fs::exists(out));
  for (const auto& entry : fs::directory_iterator(dir))
    EXPECT_EQ(entry.path().string().find(".tmp-"), std::string::npos) << entry.path();
  // A configuration whose cell is too small for the shape is refused before anything is written.
  EXPECT_EQ(run(kBin + "creepkit-import " + data.string() + " -o " + out.string() + " --length-scale 0.3", err), 1);
  EXPECT_THAT(test::slurp(err), testing::StartsWith("creepkit-import: error: " + data.string() + ": "));
  EXPECT_FALSE(fs::exists(out));
  EXPECT_EQ(run(kBin + "creepkit-import --help > " + (dir / "help.txt").string(), err), 0);
  EXPECT_THAT(test::slurp(dir / "help.txt"), testing::HasSubstr("d2_quat"));
  EXPECT_EQ(run(kBin + "creepkit-import " + data.string(), err), 2);  // no -o
}

}  // namespace import_app_test
