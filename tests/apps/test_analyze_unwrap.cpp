// creepkit-analyze on foreign H5MD files whose positions are wrapped into a general triclinic cell and that
// carry no image dataset: the reader unwraps consecutive stored frames, so every affine map is recovered
// exactly, the same trajectory stored wrapped or unwrapped analyses the same, and a displacement too large
// to unwrap is an error naming the file, the frame and the grain.
#include "analyze_job.hpp"

#include "creepkit/core/cell.hpp"
#include "creepkit/io/result_file.hpp"
#include "support/files.hpp"
#include "support/foreign_h5md.hpp"
#include "support/random_draws.hpp"
#include "support/random_rotation.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <random>

namespace fs = std::filesystem;
using namespace creepkit;
using Eigen::Matrix3d;
using Eigen::Vector3d;

namespace {

constexpr int kGrains = 800;
constexpr double kCutoff = 2.2;

// x_i(t_k) = A_k (x_i + η_ik) + c_k in the cell h_k = A_k h_0: an exact affine map of frame 0 (η = 0) or
// one with a random walk η of non-affine noise. h_0 is a general triclinic matrix (a random rotation of an
// upper-triangular one: its edge rows are not lower triangular); A_k is a rotation times a stretch.
struct Trajectory {
  Matrix3d h0;
  std::vector<Vector3d> x0;               // frame-0 positions, inside the cell
  std::vector<Matrix3d> A;                // A_0 = I
  std::vector<Vector3d> c;                // c_0 = 0
  std::vector<std::vector<Vector3d>> eta;  // [k][i] noise (all zero for the exact map)
};

Matrix3d rotation(double angle, const Vector3d& axis) { return Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix(); }

Trajectory make_trajectory(int frames, double noise, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  Trajectory t;
  Matrix3d tri;
  tri << 9.6, 1.1, -0.7, 0.0, 9.0, 0.9, 0.0, 0.0, 9.3;
  t.h0 = test::random_rotation(rng) * tri;
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < kGrains; ++i) t.x0.push_back(t.h0 * test::draw_vector3(u, rng));
  Matrix3d e;  // stretch rate per frame (symmetric)
  e << -0.012, 0.004, 0.002, 0.004, 0.006, -0.003, 0.002, -0.003, 0.005;
  std::normal_distribution<double> g(0.0, noise);
  std::vector<Vector3d> walk(kGrains, Vector3d::Zero());
  for (int k = 0; k < frames; ++k) {
    t.A.push_back(rotation(0.05 * k, Vector3d(0.3, -0.5, 0.8)) * (Matrix3d::Identity() + k * e));
    t.c.push_back(k * Vector3d(0.9, -0.6, 0.5));
    if (k > 0 && noise > 0)
      for (auto& w : walk) w += test::draw_vector3(g, rng);
    t.eta.push_back(walk);
  }
  return t;
}

core::Cell cell_of(const Trajectory& t, int k) { return core::Cell::from_h(t.A[k] * t.h0); }

Vector3d unwrapped(const Trajectory& t, int k, int i) { return t.A[k] * (t.x0[i] + t.eta[k][i]) + t.c[k]; }

enum class Storage { kWrapped, kUnwrapped, kWrappedWithImages };

// Writes the trajectory as a foreign H5MD file, grains stored in reverse id order (ids 101..900).
void write(const Trajectory& t, const fs::path& path, Storage storage) {
  std::vector<test::ForeignFrame> frames;
  for (int k = 0; k < static_cast<int>(t.A.size()); ++k) {
    const core::Cell cell = cell_of(t, k);
    test::ForeignFrame f;
    f.step = 1000 * k;
    f.time = 2.5 * k;
    f.edge_rows = cell.edge_rows();
    for (int i = kGrains - 1; i >= 0; --i) {
      const Vector3d r = unwrapped(t, k, i);
      const Vector3d s = cell.to_lattice(r);
      const Vector3d w = core::Cell::wrap(s);
      f.position.push_back(storage == Storage::kUnwrapped ? r : cell.to_cartesian(w));
      f.id.push_back(101 + i);
      if (storage == Storage::kWrappedWithImages) f.image.push_back((s - w).array().round().cast<int>().matrix());
    }
    frames.push_back(f);
  }
  test::write_foreign_h5md(path, frames);
}

app::AnalyzeOptions cutoff_options(const fs::path& in, const fs::path& out) {
  app::AnalyzeOptions o;
  o.input = in;
  o.output = out;
  o.neighbors = "cutoff";
  o.cutoff = kCutoff;
  o.correlation = "none";
  o.quiet = true;
  return o;
}

// max_i |F_i − expect_p| over the grains of pair p, and how many grains exceed 1e-12 or are invalid.
struct FitError {
  double max = 0.0;
  int wrong = 0;
};

FitError fit_error(const fs::path& result, int p, const Matrix3d& expect) {
  const auto F = io::read_double_dataset(result, "/grains/F");
  const auto valid = io::read_int_dataset(result, "/grains/valid");
  FitError e;
  for (int i = 0; i < kGrains; ++i) {
    Matrix3d got;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) got(r, c) = F.data[((p * kGrains + i) * 3 + r) * 3 + c];
    const double d = (got - expect).cwiseAbs().maxCoeff();
    const bool bad = valid.data[p * kGrains + i] != 1 || !(d < 1e-12);
    e.wrong += bad;
    e.max = std::max(e.max, std::isfinite(d) ? d : INFINITY);
  }
  return e;
}

}  // namespace

TEST(AnalyzeUnwrap, WrappedAffineMapInAGeneralTriclinicCellIsExact) {
  const fs::path dir = test::fresh_dir("analyze_unwrap", "exact");
  const Trajectory t = make_trajectory(2, 0.0, 7);
  ASSERT_GT(std::abs(cell_of(t, 0).edge_rows()(0, 1)), 0.1) << "the edge rows are not lower triangular";
  ASSERT_LT(t.c[1].norm(), cell_of(t, 1).min_width() / 4);
  int crossed = 0;
  for (int i = 0; i < kGrains; ++i) {
    const Vector3d s0 = cell_of(t, 0).to_lattice(unwrapped(t, 0, i)), s1 = cell_of(t, 1).to_lattice(unwrapped(t, 1, i));
    crossed += (s0.array().floor() != s1.array().floor()).any();
  }
  ASSERT_GT(crossed, 100) << "enough grains cross the boundary between the two frames";
  write(t, dir / "wrapped.h5md", Storage::kWrapped);
  const app::AnalyzeOptions o = cutoff_options(dir / "wrapped.h5md", dir / "out.h5");
  const app::AnalyzeSummary s = app::run_analyze(o);
  ASSERT_EQ(s.n_pairs, 1);
  const FitError e = fit_error(o.output, 0, t.A[1]);
  EXPECT_EQ(e.wrong, 0) << "max |F_i - A| = " << e.max << " (" << crossed << " grains crossed the boundary)";
  EXPECT_LT(e.max, 1e-12);
  const auto D2 = io::read_double_dataset(o.output, "/grains/D2");
  EXPECT_LT(*std::max_element(D2.data.begin(), D2.data.end()), 1e-20);
  // The unwrapping is recorded: a warning, and a flag in /parameters/analysis.
  EXPECT_TRUE(std::any_of(s.warnings.begin(), s.warnings.end(),
                          [](const std::string& w) { return w.find("unwrapped") != std::string::npos; }));
  const auto prov = nlohmann::json::parse(io::read_string_dataset(o.output, "/parameters/analysis"));
  EXPECT_EQ(prov.at("unwrapped_by_minimum_image"), true);
}

TEST(AnalyzeUnwrap, ReferenceAndFrameSelectionsThatSkipFramesStayExact) {
  // Six frames: the drift takes grains across the boundary in several frames, some of them more than once.
  const fs::path dir = test::fresh_dir("analyze_unwrap", "skip");
  const Trajectory t = make_trajectory(6, 0.0, 11);
  write(t, dir / "wrapped.h5md", Storage::kWrapped);
  {
    app::AnalyzeOptions o = cutoff_options(dir / "wrapped.h5md", dir / "reference.h5");
    o.plan.pairs = "reference";
    o.plan.reference = 2;  // pairs (2, 3), (2, 4), (2, 5)
    ASSERT_EQ(app::run_analyze(o).n_pairs, 3);
    for (int p = 0; p < 3; ++p) {
      const FitError e = fit_error(o.output, p, t.A[3 + p] * t.A[2].inverse());
      EXPECT_EQ(e.wrong, 0) << "pair (2, " << 3 + p << "): max |F_i - A| = " << e.max;
    }
  }
  {
    app::AnalyzeOptions o = cutoff_options(dir / "wrapped.h5md", dir / "times.h5");
    o.plan.t_a = 2.5;            // frame 1
    o.plan.t_b = {7.5, 12.5};    // frames 3 and 5: frames 2 and 4 are skipped
    ASSERT_EQ(app::run_analyze(o).n_pairs, 2);
    for (int p = 0; p < 2; ++p) {
      const FitError e = fit_error(o.output, p, t.A[3 + 2 * p] * t.A[1].inverse());
      EXPECT_EQ(e.wrong, 0) << "pair (1, " << 3 + 2 * p << "): max |F_i - A| = " << e.max;
    }
  }
}

namespace {

// Every dataset of two analyses agrees within |a − b| ≤ tol max|a| (NaN where the other is NaN); tol = 0:
// bitwise.
void expect_same_analysis(const fs::path& a, const fs::path& b, double tol) {
  for (const char* name : {"/grains/F", "/grains/strain", "/grains/D2", "/grains/D", "/grains/gamma", "/grains/eps_xx",
                           "/stats/mean_D2", "/stats/mean_gamma", "/stats/std_eps_xx", "/stats/alpha_eps_xx",
                           "/stats/pdf", "/stats/S", "/correlation/C", "/correlation/xi", "/macro/strain"}) {
    SCOPED_TRACE(name);
    const auto x = io::read_double_dataset(a, name), y = io::read_double_dataset(b, name);
    ASSERT_EQ(x.dims, y.dims);
    double scale = 0.0;
    for (double v : x.data) scale = std::max(scale, std::isfinite(v) ? std::abs(v) : 0.0);
    std::size_t differ = 0, first = 0;
    double worst = 0.0;
    for (std::size_t k = 0; k < x.data.size(); ++k) {
      const bool same = std::isnan(x.data[k]) ? std::isnan(y.data[k]) : std::abs(x.data[k] - y.data[k]) <= tol * scale;
      if (!same && differ++ == 0) first = k;
      if (!std::isnan(x.data[k])) worst = std::max(worst, std::abs(x.data[k] - y.data[k]));
    }
    EXPECT_EQ(differ, 0u) << "of " << x.data.size() << " values; first at " << first << ": " << x.data[first] << " vs "
                          << y.data[first] << "; max |a - b| = " << worst << ", max |a| = " << scale;
  }
  for (const char* name : {"/grains/valid", "/grains/n_neighbors", "/pairs/n_neighbor_pairs", "/stats/n_invalid"}) {
    SCOPED_TRACE(name);
    EXPECT_EQ(io::read_int_dataset(a, name).data, io::read_int_dataset(b, name).data);
  }
}

}  // namespace

TEST(AnalyzeUnwrap, WrappedAndUnwrappedStorageOfANoisyTrajectoryAnalyseTheSame) {
  // Six frames with non-affine noise (σ = 0.05 per frame) on top of the drifting affine map, stored
  // unwrapped without images, wrapped without images, and wrapped with the true image counters. Unwrapped
  // and wrapped positions differ by the rounding of h (s − n) against h s, so those analyses agree to
  // round-off (measured: 2e-14 relative at most), not bitwise. The two wrapped files hold the same positions
  // and the reader derives exactly the stored counters, so their analyses are bitwise identical.
  const fs::path dir = test::fresh_dir("analyze_unwrap", "noisy");
  const Trajectory t = make_trajectory(6, 0.05, 23);
  write(t, dir / "unwrapped.h5md", Storage::kUnwrapped);
  write(t, dir / "wrapped.h5md", Storage::kWrapped);
  write(t, dir / "images.h5md", Storage::kWrappedWithImages);
  std::vector<fs::path> out;
  for (const char* name : {"unwrapped", "wrapped", "images"}) {
    app::AnalyzeOptions o = cutoff_options(dir / (std::string(name) + ".h5md"), dir / (std::string(name) + "_out.h5"));
    o.correlation = "fft";
    EXPECT_EQ(app::run_analyze(o).n_pairs, 5);
    out.push_back(o.output);
  }
  const auto D2 = io::read_double_dataset(out[0], "/grains/D2");
  EXPECT_GT(*std::max_element(D2.data.begin(), D2.data.end()), 1e-4) << "the noise is non-affine";
  {
    SCOPED_TRACE("unwrapped against wrapped, no image dataset");
    expect_same_analysis(out[0], out[1], 1e-12);
  }
  {
    SCOPED_TRACE("unwrapped against wrapped, image dataset");
    expect_same_analysis(out[0], out[2], 1e-12);
  }
  {
    SCOPED_TRACE("wrapped: derived against stored image counters");
    expect_same_analysis(out[1], out[2], 0.0);
  }
  // Only the files without an image dataset are unwrapped by the reader.
  for (int k = 0; k < 3; ++k) {
    const auto prov = nlohmann::json::parse(io::read_string_dataset(out[k], "/parameters/analysis"));
    EXPECT_EQ(prov.at("unwrapped_by_minimum_image"), k < 2) << out[k];
  }
}

TEST(AnalyzeUnwrap, DisplacementTooLargeToUnwrapNamesFileFrameAndGrain) {
  const fs::path dir = test::fresh_dir("analyze_unwrap", "jump");
  Trajectory t = make_trajectory(4, 0.0, 5);
  // Grain id 518 (index 417) moves, relative to the lattice, by v with |v| = 0.35 w_min between frames 1
  // and 2 (more than w_min/4, less than w_min/2: its minimum image), and then stays with the lattice.
  const core::Cell c2 = cell_of(t, 2);
  const Vector3d drift = t.c[2] - t.A[2] * t.A[1].inverse() * t.c[1];  // the lattice-relative drift of every grain
  const Vector3d v = 0.35 * c2.min_width() * drift.normalized();
  for (int k = 2; k < 4; ++k) t.eta[k][417] = t.A[2].inverse() * (v - drift);
  ASSERT_GT(v.norm(), c2.min_width() / 4);
  write(t, dir / "jump.h5md", Storage::kWrapped);
  const app::AnalyzeOptions o = cutoff_options(dir / "jump.h5md", dir / "out.h5");
  try {
    app::run_analyze(o);
    FAIL() << "expected an error for the jump";
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
    EXPECT_THAT(m, ::testing::HasSubstr(o.input.string()));
    EXPECT_THAT(m, ::testing::HasSubstr("frame 2"));
    EXPECT_THAT(m, ::testing::HasSubstr("grain id 518"));
    EXPECT_THAT(m, ::testing::HasSubstr("w_min/4"));
  }
  EXPECT_FALSE(fs::exists(o.output));
  // With the true image counters stored, the same file analyses.
  write(t, dir / "jump_images.h5md", Storage::kWrappedWithImages);
  EXPECT_EQ(app::run_analyze(cutoff_options(dir / "jump_images.h5md", dir / "out_images.h5")).n_pairs, 3);
}
