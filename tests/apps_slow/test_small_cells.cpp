// creepkit-jam and creepkit-creep on cells too small for the default neighbour-list skin: a 64-grain jam at
// P = 1e-3 with every default succeeds, says once that the skin was reduced, records the skin that fits
// and gives the same packing on 1 and 2 threads (and creep on it needs no reduction); too few grains are
// refused before any work with one line naming the smallest N; creep on the committed 64-grain packing
// with a skin larger than its cell allows runs, bit for bit, as with a skin that fits.
#include "creepkit/core/shapes/convex_polyhedron.hpp"
#include "creepkit/io/checkpoint.hpp"
#include "creepkit/io/packing_file.hpp"
#include "support/files.hpp"
#include "support/h5_values.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using ::testing::HasSubstr;

// Named, not anonymous: the unity build compiles this file together with the other app tests.
namespace small_cells_test {

const std::string kJamBin = std::string(CREEPKIT_BINARY_DIR) + "/bin/creepkit-jam";
const std::string kCreepBin = std::string(CREEPKIT_BINARY_DIR) + "/bin/creepkit-creep";
const std::string kNotice = "skin reduced from ";

// Runs the command with stdout to /dev/null and stderr to err_file; returns the exit code.
int run_to(const std::vector<std::string>& args, const fs::path& err_file) {
  std::string cmd;
  for (const auto& a : args) cmd += a + " ";
  const int rc = std::system((cmd + "> /dev/null 2> " + err_file.string()).c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : 128 + WTERMSIG(rc);
}

std::size_t occurrences(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

double parameter(const fs::path& packing, const std::string& name) {
  return creepkit::io::read_packing(packing).parameters.at(name).get<double>();
}

void expect_same_datasets(const fs::path& a, const fs::path& b, const std::vector<std::string>& names) {
  for (const std::string& name : names)
    EXPECT_EQ(creepkit::test::dataset(a, name), creepkit::test::dataset(b, name)) << name << ": " << a << " vs " << b;
}

const std::vector<std::string> kPackingData = {"/particles/grains/position/value", "/particles/grains/orientation/value",
                                               "/particles/grains/box/edges/value", "/creepkit/frames/h",
                                               "/creepkit/contacts/force", "/creepkit/contacts/volume"};

TEST(SmallCells, A64GrainJamWithTheDefaultSkinSucceedsSayingSoOnceTheSameOnOneAndTwoThreads) {
  const fs::path d = creepkit::test::fresh_dir("small-cells", "jam64");
  const std::vector<std::string> args = {kJamBin, "--n", "64", "--pressure", "1e-3", "--seed", "5"};
  auto with = [&](const std::string& out, const std::string& threads) {
    std::vector<std::string> a = args;
    a.insert(a.end(), {"-o", (d / out).string(), "--threads", threads});
    return a;
  };
  ASSERT_EQ(run_to(with("one.h5", "1"), d / "one.err"), 0) << creepkit::test::slurp(d / "one.err");
  ASSERT_EQ(run_to(with("two.h5", "2"), d / "two.err"), 0) << creepkit::test::slurp(d / "two.err");
  for (const char* err : {"one.err", "two.err"}) {
    const std::string text = creepkit::test::slurp(d / err);
    EXPECT_EQ(occurrences(text, kNotice), 1u) << text;
    EXPECT_THAT(text, HasSubstr(kNotice + "0.3 to "));
    EXPECT_THAT(text, HasSubstr("w_min/2 = "));
  }
  expect_same_datasets(d / "one.h5", d / "two.h5", kPackingData);

  // The packing records the skin that fits its cell, and the one asked for.
  const creepkit::io::Packing pk = creepkit::io::read_packing(d / "one.h5");
  const double skin = parameter(d / "one.h5", "skin");
  const double r_c = pk.model.interaction_range();
  EXPECT_EQ(parameter(d / "one.h5", "skin_requested"), 0.3);
  EXPECT_GT(skin, 0.0);
  EXPECT_LT(skin, 0.3);
  EXPECT_LT(r_c + skin, 0.5 * pk.state.cell.min_width());
  EXPECT_GE(r_c + 0.3, 0.5 * pk.state.cell.min_width());

  // Creep on it takes that skin by default and needs no reduction.
  const std::vector<std::string> creep = {kCreepBin, (d / "one.h5").string(), "-o", (d / "t.h5").string(), "--sigma-ext",
                                          "1e-4", "--duration", "5"};
  ASSERT_EQ(run_to(creep, d / "creep.err"), 0) << creepkit::test::slurp(d / "creep.err");
  EXPECT_EQ(occurrences(creepkit::test::slurp(d / "creep.err"), kNotice), 0u);
}

// The smallest N whose cubic cell at the jammed packing-fraction bound 0.5 is wider than 2 r_c, from the
// octahedron's volume and circumradius.
std::int64_t smallest_octahedron_n() {
  const creepkit::core::ConvexPolyhedron oct = creepkit::core::make_shape("octahedron");
  const double r_c = 2.0 * oct.circumradius();
  std::int64_t n = 1;
  while (!(0.5 * std::cbrt(static_cast<double>(n) * oct.volume() / 0.5) > r_c)) ++n;
  return n;
}

TEST(SmallCells, TooFewGrainsAreRefusedBeforeAnyWorkNamingTheSmallestN) {
  const fs::path d = creepkit::test::fresh_dir("small-cells", "tiny");
  const std::int64_t smallest = smallest_octahedron_n();
  for (std::int64_t n : {std::int64_t{2}, smallest - 1}) {
    const fs::path out = d / ("n" + std::to_string(n) + ".h5");
    const fs::path err = d / ("n" + std::to_string(n) + ".err");
    EXPECT_EQ(run_to({kJamBin, "--n", std::to_string(n), "--pressure", "1e-3", "-o", out.string()}, err), 1);
    const std::string text = creepkit::test::slurp(err);
    EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 1) << text;  // one line, no progress line: no work done
    EXPECT_THAT(text, HasSubstr("N = " + std::to_string(n) + " grains cannot jam"));
    EXPECT_THAT(text, HasSubstr("use N >= " + std::to_string(smallest)));
    EXPECT_FALSE(fs::exists(out));
    EXPECT_FALSE(fs::exists(out.string() + ".ckpt"));
  }
}

TEST(SmallCells, CreepOnThe64GrainPackingWithATooLargeSkinRunsAsWithOneThatFits) {
  const fs::path d = creepkit::test::fresh_dir("small-cells", "creep");
  const creepkit::io::Packing pk = creepkit::io::read_packing(creepkit::test::kSmallPacking);
  const double half = 0.5 * pk.state.cell.min_width(), r_c = pk.model.interaction_range();
  ASSERT_GT(r_c + 1.0, half);
  ASSERT_LT(r_c + 0.1, half);
  auto creep = [&](const std::string& skin, const std::string& out) {
    return std::vector<std::string>{kCreepBin, creepkit::test::kSmallPacking, "-o", (d / out).string(), "--sigma-ext", "1e-4",
                                    "--duration", "20", "--frames-every", "5", "--skin", skin};
  };
  ASSERT_EQ(run_to(creep("1.0", "wide.h5"), d / "wide.err"), 0) << creepkit::test::slurp(d / "wide.err");
  ASSERT_EQ(run_to(creep("0.1", "fits.h5"), d / "fits.err"), 0) << creepkit::test::slurp(d / "fits.err");
  EXPECT_EQ(occurrences(creepkit::test::slurp(d / "wide.err"), kNotice + "1 to "), 1u) << creepkit::test::slurp(d / "wide.err");
  EXPECT_EQ(occurrences(creepkit::test::slurp(d / "fits.err"), kNotice), 0u);
  expect_same_datasets(d / "wide.h5", d / "fits.h5",
                       {"/particles/grains/position/value", "/particles/grains/orientation/value", "/creepkit/frames/h",
                        "/creepkit/frames/time", "/creepkit/contacts/force", "/observables/sigma_int/value"});
  // The final checkpoint records the skin that fits the final cell (the requested 1.0 is the run's option).
  const creepkit::io::Checkpoint ck = creepkit::io::read_checkpoint(d / "wide.h5.ckpt");
  const double recorded = ck.extra.at("neighbor_skin").get<double>();
  EXPECT_GT(recorded, 0.0);
  EXPECT_LT(r_c + recorded, 0.5 * ck.state.cell.min_width());
  EXPECT_EQ(ck.options.at("skin").get<double>(), 1.0);
}

}  // namespace small_cells_test
