// creepkit-analyze end to end on a synthetic trajectory with a known homogeneous deformation: every
// affine map is recovered, D² vanishes, the cell strain is exact; and the command line fails cleanly.
#include "analyze_job.hpp"

#include "creepkit/core/frame.hpp"
#include "creepkit/core/pair_search.hpp"
#include "creepkit/core/strain.hpp"
#include "creepkit/io/h5md_writer.hpp"
#include "creepkit/io/result_file.hpp"
#include "support/files.hpp"
#include "support/random_draws.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <unistd.h>

#include <Eigen/Dense>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>

namespace fs = std::filesystem;
using creepkit::test::slurp;
using namespace creepkit;
using Eigen::Matrix3d;
using Eigen::Vector3d;

namespace {

// Jittered simple-cubic points (no two closer than ~0.6) in a triclinic cell of 7³ sites.
struct Synthetic {
  core::Cell cell0;
  std::vector<Vector3d> s;  // lattice coordinates (frame 0 and every frame: affine motion keeps s)
  std::vector<Matrix3d> F;  // F_f: h_f = F_f h_0
  std::vector<std::vector<Vector3d>> s_of_frame;  // if set: lattice coordinates of each frame (non-affine motion)
};

Synthetic make_synthetic(int frames) {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u(-0.15, 0.15);
  Synthetic x;
  Matrix3d h;
  h << 7.0, 0.8, 0.3, 0.0, 7.2, 0.5, 0.0, 0.0, 6.9;
  x.cell0 = core::Cell::from_h(h).symmetric_gauge();
  const int m = 7;
  for (int a = 0; a < m; ++a)
    for (int b = 0; b < m; ++b)
      for (int c = 0; c < m; ++c) {
        const Vector3d jitter = creepkit::test::draw_vector3(u, rng);
        x.s.push_back(Vector3d((a + 0.5 + jitter.x()) / m, (b + 0.5 + jitter.y()) / m, (c + 0.5 + jitter.z()) / m));
      }
  for (int f = 0; f < frames; ++f) {
    Matrix3d G = Matrix3d::Identity();
    G(0, 0) -= 1e-3 * f;         // creep-like: shortening along x
    G(1, 1) += 4e-4 * f;
    G(2, 2) += 3e-4 * f;
    G(0, 1) += 2e-4 * f * f;     // and a growing shear
    x.F.push_back(G);
  }
  return x;
}

void write_trajectory(const Synthetic& x, const fs::path& path) {
  io::H5mdLayout layout;
  layout.n_grains = static_cast<std::int64_t>(x.s.size());
  layout.orientation = true;
  layout.contacts = true;
  auto w = io::H5mdWriter::create(path, layout, nlohmann::json{{"test", "affine"}});
  for (std::size_t f = 0; f < x.F.size(); ++f) {
    core::Frame fr;
    fr.step = static_cast<std::int64_t>(100 * f);
    fr.time = 10.0 * static_cast<double>(f);
    fr.cell = core::Cell::from_h(x.F[f] * x.cell0.h());
    fr.kind = f == 0 ? core::kFrameStart : core::kFrameUniform;
    for (std::size_t i = 0; i < x.s.size(); ++i) {
      // Store grains in reverse id order: the analysis must sort by id.
      const std::size_t k = x.s.size() - 1 - i;
      const Vector3d& sk = x.s_of_frame.empty() ? x.s[k] : x.s_of_frame[f][k];
      fr.position.push_back(fr.cell.to_cartesian(sk));
      fr.id.push_back(static_cast<std::int64_t>(k) + 10);
      fr.orientation.push_back(Eigen::Quaterniond::Identity());
    }
    // "Contacts": all pairs within 1.25 at this frame (indices into this frame's arrays, id_i < id_j).
    std::vector<Vector3d> s_frame;
    for (const auto& r : fr.position) s_frame.push_back(fr.cell.to_lattice(r));
    std::vector<core::Contact> contacts;
    for (const auto& p : core::find_pairs(fr.cell, s_frame, 1.25)) {
      core::Contact c;
      c.i = fr.id[p.i] < fr.id[p.j] ? p.i : p.j;
      c.j = fr.id[p.i] < fr.id[p.j] ? p.j : p.i;
      c.volume = 1e-3;
      c.force = Vector3d::Zero();
      contacts.push_back(c);
    }
    fr.contacts = contacts;
    w.append(fr);
  }
  w.close();
}

}  // namespace

TEST(AnalyzeJob, RecoversHomogeneousAffineMapsExactly) {
  const fs::path dir = creepkit::test::scratch_dir("analyze");
  const Synthetic x = make_synthetic(4);
  write_trajectory(x, dir / "traj.h5");
  app::AnalyzeOptions o;
  o.input = dir / "traj.h5";
  o.output = dir / "out.h5";
  o.csv_dir = dir / "csv";
  o.correlation = "none";
  o.quiet = true;
  const app::AnalyzeSummary s = app::run_analyze(o);
  EXPECT_EQ(s.n_pairs, 3);
  EXPECT_EQ(s.n_grains, 343);
  const auto F = io::read_double_dataset(o.output, "/grains/F");
  ASSERT_EQ(F.dims, (std::vector<std::int64_t>{3, 343, 3, 3}));
  const auto D2 = io::read_double_dataset(o.output, "/grains/D2");
  const auto valid = io::read_int_dataset(o.output, "/grains/valid");
  const auto ids = io::read_int_dataset(o.output, "/grains/id");
  EXPECT_EQ(ids.data.front(), 10);  // ascending ids whatever the storage order
  EXPECT_EQ(ids.data.back(), 352);
  for (int p = 0; p < 3; ++p) {
    const Matrix3d expect = x.F[p + 1] * x.F[p].inverse();
    for (int i = 0; i < 343; ++i) {
      ASSERT_EQ(valid.data[p * 343 + i], 1);
      Matrix3d got;
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) got(r, c) = F.data[((p * 343 + i) * 3 + r) * 3 + c];
      EXPECT_LT((got - expect).cwiseAbs().maxCoeff(), 1e-12) << "pair " << p << " grain " << i;
      EXPECT_LT(D2.data[p * 343 + i], 1e-22);
    }
  }
  // Macroscopic strain against frame 0: E = (F_fᵀF_f − I)/2 for h_f = F_f h_0.
  const auto E = io::read_double_dataset(o.output, "/macro/strain");
  for (int f = 0; f < 4; ++f) {
    const Matrix3d expect = core::green_lagrange(x.F[f]);
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) EXPECT_NEAR(E.data[(f * 3 + r) * 3 + c], expect(r, c), 1e-14);
  }
  // Uniform consecutive frames: S(t) is written and is zero for affine motion.
  const auto S = io::read_double_dataset(o.output, "/stats/S");
  ASSERT_EQ(S.size(), 3);
  for (double v : S.data) EXPECT_LT(std::abs(v), 1e-20);
  // w_min/2 of each pair's cell at t_a (frame p, h = F_p h_0): half the smallest Ω / |a_l × a_m|.
  const auto half = io::read_double_dataset(o.output, "/pairs/w_min_half");
  ASSERT_EQ(half.size(), 3);
  for (int p = 0; p < 3; ++p) {
    const Matrix3d h = x.F[p] * x.cell0.h();
    double w = std::numeric_limits<double>::infinity();
    for (int k = 0; k < 3; ++k) w = std::min(w, h.determinant() / h.col((k + 1) % 3).cross(h.col((k + 2) % 3)).norm());
    EXPECT_NEAR(half.data[p], 0.5 * w, 1e-12) << "pair " << p;
  }
  // The CSV tables load with one header row, and end with the w_min/2 column.
  const std::string pairs_csv = slurp(*o.csv_dir / "pairs.csv");
  EXPECT_EQ(std::count(pairs_csv.begin(), pairs_csv.end(), '\n'), 4);
  EXPECT_EQ(pairs_csv.rfind("frame_a,frame_b,t_a,t_b", 0), 0u);
  EXPECT_NE(pairs_csv.find(",xi,xi_flag,w_min_half\n"), std::string::npos);
}

TEST(AnalyzeJob, ReferencePairsGiveTheAccumulatedMap) {
  const fs::path dir = creepkit::test::scratch_dir("analyze");
  const Synthetic x = make_synthetic(3);
  write_trajectory(x, dir / "traj2.h5");
  app::AnalyzeOptions o;
  o.input = dir / "traj2.h5";
  o.output = dir / "out2.h5";
  o.plan.pairs = "reference";
  o.neighbors = "cutoff";
  o.cutoff = 1.3;
  o.correlation = "direct";
  o.quiet = true;
  const app::AnalyzeSummary summary = app::run_analyze(o);
  const auto gamma = io::read_double_dataset(o.output, "/grains/gamma");
  const double expect = core::strain_invariants(core::green_lagrange(x.F[2])).gamma;
  for (int i = 0; i < 343; ++i) EXPECT_NEAR(gamma.data[343 + i], expect, 1e-12);
  EXPECT_FALSE(io::has_object(o.output, "/stats/S"));  // reference pairs: S(t) is not meaningful
  // The library says why; creepkit-analyze adds which of its options give such pairs.
  EXPECT_EQ(io::read_string_attribute(o.output, "/stats", "S_note"),
            "S(t) not computed: it is only meaningful on uniformly spaced consecutive pairs "
            "(--pairs consecutive over equally spaced frames, e.g. --frames uniform)");
  // An exactly affine field: the γ_i agree to round-off, so C_γ(r) is undefined (NaN, one warning per
  // pair), whichever way the compiler rounds (before, GCC's rounding left a variance of round-off and C was
  // noise, and Clang's left none and the analysis failed).
  ASSERT_TRUE(io::has_object(o.output, "/correlation/C"));
  for (double c : io::read_double_dataset(o.output, "/correlation/C").data) EXPECT_TRUE(std::isnan(c));
  int warned = 0;
  for (const std::string& w : summary.warnings) warned += w.find("no variance above round-off") != std::string::npos;
  EXPECT_EQ(warned, 2);
}

TEST(AnalyzeJob, FieldWithoutVarianceGivesNaNCorrelationAndAWarning) {
  // Two identical frames: every γ_i is exactly 0, so C_γ(r) is undefined. The analysis must still succeed.
  const fs::path dir = creepkit::test::scratch_dir("analyze");
  Synthetic x = make_synthetic(2);
  x.F[1] = x.F[0];
  write_trajectory(x, dir / "still.h5");
  app::AnalyzeOptions o;
  o.input = dir / "still.h5";
  o.output = dir / "still_out.h5";
  o.neighbors = "cutoff";
  o.cutoff = 1.3;
  o.correlation = "direct";
  o.quiet = true;
  const app::AnalyzeSummary s = app::run_analyze(o);
  EXPECT_EQ(s.n_pairs, 1);
  bool warned = false;
  for (const std::string& w : s.warnings) warned = warned || w.find("C_gamma(r) and xi undefined") != std::string::npos;
  EXPECT_TRUE(warned);
  const auto gamma = io::read_double_dataset(o.output, "/grains/gamma");
  for (double g : gamma.data) EXPECT_EQ(g, 0.0);
  const auto C = io::read_double_dataset(o.output, "/correlation/C");
  ASSERT_GT(C.size(), 0);
  for (double c : C.data) EXPECT_TRUE(std::isnan(c));
}

TEST(AnalyzeJob, CorrelationPairsPerBinAreTheOrderedPairsAtTheirMinimumImageDistance) {
  // A non-affine step: C_γ is defined, and /correlation/pair_count (and the CSV) must give, per bin, the number
  // of ordered pairs (i, j), i ≠ j, whose separation at t_a lies in the bin: counted here over the 27
  // nearest images, independently of the estimator's pair search.
  const fs::path dir = creepkit::test::scratch_dir("analyze");
  Synthetic x = make_synthetic(2);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-0.004, 0.004);
  x.s_of_frame = {x.s, x.s};
  for (Vector3d& s : x.s_of_frame[1]) s += creepkit::test::draw_vector3(u, rng);
  write_trajectory(x, dir / "wobble.h5");
  app::AnalyzeOptions o;
  o.input = dir / "wobble.h5";
  o.output = dir / "wobble_out.h5";
  o.csv_dir = dir / "wobble_csv";
  o.neighbors = "cutoff";
  o.cutoff = 1.3;
  o.correlation = "direct";
  o.quiet = true;
  app::run_analyze(o);
  const auto r = io::read_double_dataset(o.output, "/correlation/r");
  const auto pairs = io::read_double_dataset(o.output, "/correlation/pair_count");
  const auto C = io::read_double_dataset(o.output, "/correlation/C");
  const auto B = static_cast<std::size_t>(r.size());
  ASSERT_EQ(pairs.dims, (std::vector<std::int64_t>{1, static_cast<std::int64_t>(B)}));
  const double width = r.data[1] - r.data[0];
  std::vector<double> want(B, 0.0);
  const core::Cell cell = core::Cell::from_h(x.F[0] * x.cell0.h());
  for (std::size_t i = 0; i < x.s.size(); ++i)
    for (std::size_t j = 0; j < x.s.size(); ++j) {
      if (i == j) continue;
      double d = std::numeric_limits<double>::infinity();
      for (int a = -1; a <= 1; ++a)
        for (int b = -1; b <= 1; ++b)
          for (int c = -1; c <= 1; ++c) {
            const Vector3d ds = core::Cell::wrap(x.s[j]) - core::Cell::wrap(x.s[i]) + Vector3d(a, b, c);
            d = std::min(d, cell.to_cartesian(ds).norm());
          }
      const auto bin = static_cast<std::size_t>(std::floor(d / width));
      if (bin < B) want[bin] += 1.0;
    }
  double total = 0.0;
  for (std::size_t b = 0; b < B; ++b) {
    EXPECT_EQ(pairs.data[b], want[b]) << "bin " << b;
    EXPECT_EQ(std::isnan(C.data[b]), want[b] == 0.0) << "bin " << b;  // C is defined exactly where pairs are
    total += want[b];
  }
  EXPECT_GT(total, 1e4);
  std::ifstream csv(dir / "wobble_csv" / "correlation.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header, "r,C_pair0,pair_count_pair0");
}

TEST(AnalyzeCommandLine, FailsWithOneLineNamingTheProblem) {
  const fs::path dir = creepkit::test::scratch_dir("analyze");
  const std::string bin = std::string(CREEPKIT_BINARY_DIR) + "/bin/creepkit-analyze";
  ASSERT_TRUE(fs::exists(bin)) << bin;
  const fs::path err = dir / "err.txt";
  int rc = std::system((bin + " /nonexistent/traj.h5 -o " + (dir / "x.h5").string() + " 2> " + err.string()).c_str());
  EXPECT_EQ(WEXITSTATUS(rc), 1);
  std::string msg = slurp(err);
  EXPECT_THAT(msg, ::testing::HasSubstr("/nonexistent/traj.h5"));
  EXPECT_EQ(std::count(msg.begin(), msg.end(), '\n'), 1) << msg;
  EXPECT_FALSE(fs::exists(dir / "x.h5"));
  rc = std::system((bin + " --no-such-option 2> " + err.string()).c_str());
  EXPECT_EQ(WEXITSTATUS(rc), 2);
  rc = std::system((bin + " --help > " + err.string()).c_str());
  EXPECT_EQ(WEXITSTATUS(rc), 0);
  msg = slurp(err);
  for (const char* opt : {"--neighbors", "--cutoff", "--pairs", "--reference", "--t-a", "--t-b", "--frames",
                          "--grid-spacing", "--bin-width", "--r-direct", "--rmax", "--correlation", "--no-tensors",
                          "--threads", "--csv", "--quiet", "--config", "uniformly spaced"})
    EXPECT_THAT(msg, ::testing::HasSubstr(opt));
}

TEST(AnalyzeJob, FrameSelectionErrorNamesTheInputFile) {
  const fs::path dir = creepkit::test::scratch_dir("analyze");
  write_trajectory(make_synthetic(3), dir / "traj3.h5");  // frames at t = 0, 10, 20
  app::AnalyzeOptions o;
  o.input = dir / "traj3.h5";
  o.output = dir / "out3.h5";
  o.plan.t_a = 5.0;  // no frame there
  o.plan.t_b = {20.0};
  o.correlation = "none";
  o.quiet = true;
  try {
    app::run_analyze(o);
    FAIL() << "expected an error for --t-a 5";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(std::string(e.what()), ::testing::HasSubstr(o.input.string() + ": no frame at time 5"));
  }
  EXPECT_FALSE(fs::exists(o.output));
}
