// TrajectoryAnalysis, the unit every front end calls: each row is the per-pair chain of
// analyze_interval, frames are held only while a pair still needs them, S(t) is the running sum of
// the uniform pairs' mean D², the correlation comes on common bins, and malformed pair lists are refused.
#include "creepkit/analysis/trajectory_analysis.hpp"

#include "analysis_test_support.hpp"
#include "support/random_draws.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace creepkit::analysis {
namespace {

// Frames f = 0..n-1 at t = 2f: a cell compressed along x a little more each frame, grains jittered.
std::vector<core::Frame> creeping_frames(int n) {
  const core::Cell c0 = test::triclinic_cell(7.0);
  const auto s0 = test::uniform_lattice_points(300, 12);
  std::vector<std::int64_t> ids(s0.size());
  for (std::size_t i = 0; i < ids.size(); ++i) ids[i] = 7 + 2 * static_cast<std::int64_t>(i);
  std::mt19937_64 rng(9);
  std::normal_distribution<double> nd(0.0, 2e-5);
  std::vector<core::Frame> frames;
  std::vector<Eigen::Vector3d> s = s0;
  for (int f = 0; f < n; ++f) {
    Eigen::Matrix3d A = Eigen::Matrix3d::Identity();
    A(0, 0) = 1.0 - 2e-4 * f;
    for (auto& x : s) x += creepkit::test::draw_vector3(nd, rng);
    frames.push_back(test::make_frame(core::Cell::from_h(A * c0.h()), s, ids, 2.0 * f, 10 * f));
  }
  return frames;
}

TrajectoryAnalysisOptions cutoff_options() {
  TrajectoryAnalysisOptions o;
  o.neighbors = NeighborSource::kCutoff;
  o.cutoff = 1.6;
  o.correlation = CorrelationEstimator::kDirect;
  o.bin_width = 0.5;
  return o;
}

// The names the apps and the Python module take: each enumerator round-trips, and nothing else parses.
TEST(TrajectoryAnalysis, EstimatorAndNeighbourNamesRoundTripAndNothingElseParses) {
  for (const CorrelationEstimator e : {CorrelationEstimator::kFft, CorrelationEstimator::kDirect, CorrelationEstimator::kNone})
    EXPECT_EQ(correlation_estimator_from(to_string(e)), e);
  for (const NeighborSource n : {NeighborSource::kContacts, NeighborSource::kCutoff})
    EXPECT_EQ(neighbor_source_from(to_string(n)), n);
  EXPECT_STREQ(to_string(NeighborSource::kContacts), "contacts");
  EXPECT_STREQ(to_string(NeighborSource::kCutoff), "cutoff");
  for (const char* bad : {"", "FFT", "fft ", "hybrid", "contact"}) {
    EXPECT_FALSE(correlation_estimator_from(bad).has_value()) << bad;
    EXPECT_FALSE(neighbor_source_from(bad).has_value()) << bad;
  }
}

TEST(TrajectoryAnalysis, EveryRowIsTheIntervalChainOfItsPair) {
  const std::vector<core::Frame> frames = creeping_frames(4);
  const std::vector<FramePair> pairs = {{0, 1}, {0, 2}, {1, 3}, {0, 3}};  // sorted by b, frame 0 starts three
  TrajectoryAnalysisOptions o = cutoff_options();
  TrajectoryAnalysis job(pairs, o);
  std::vector<std::vector<double>> sunk_D2;
  for (const core::Frame& f : frames)
    job.add_frame(f, [&](const PairRow&, const AffineFitResult& fit) { sunk_D2.push_back(fit.D2); });
  const TrajectoryAnalysisResult r = job.finish();
  ASSERT_EQ(r.rows.size(), pairs.size());
  ASSERT_EQ(sunk_D2.size(), pairs.size());
  IntervalOptions io;
  io.neighbors = o.neighbors;
  io.cutoff = o.cutoff;
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    const IntervalAnalysis ref = analyze_interval(frames[pairs[k].a], frames[pairs[k].b], io);
    EXPECT_EQ(r.rows[k].frame_a, pairs[k].a);
    EXPECT_EQ(r.rows[k].frame_b, pairs[k].b);
    EXPECT_EQ(r.rows[k].mean_D2, ref.stats.mean_D2);  // bitwise: the same chain
    EXPECT_EQ(r.rows[k].mean_eps_xx, ref.stats.mean_eps_xx);
    EXPECT_EQ(r.rows[k].n_neighbor_pairs, static_cast<std::int64_t>(ref.neighbors.pair_count()));
    EXPECT_EQ(sunk_D2[k], ref.fit.D2);
  }
  EXPECT_TRUE(r.S.empty());  // not asked for
  EXPECT_EQ(r.macro->size(), frames.size());
  EXPECT_EQ(r.ids.front(), 7);
  // Common bins: r = w (k + 1/2), one ξ per pair.
  ASSERT_GT(r.common_bins, 0);
  EXPECT_DOUBLE_EQ(r.r[0], 0.25);
  EXPECT_EQ(r.C.size(), pairs.size() * static_cast<std::size_t>(r.common_bins));
  EXPECT_EQ(r.xi.size(), pairs.size());
}

TEST(TrajectoryAnalysis, SOfUniformConsecutivePairsIsTheRunningSumOfMeanD2) {
  const std::vector<core::Frame> frames = creeping_frames(4);
  TrajectoryAnalysisOptions o = cutoff_options();
  o.correlation = CorrelationEstimator::kNone;
  o.uniform_consecutive = true;
  TrajectoryAnalysis job({{0, 1}, {1, 2}, {2, 3}}, o);
  for (const core::Frame& f : frames) job.add_frame(f);
  const TrajectoryAnalysisResult r = job.finish();
  ASSERT_EQ(r.S.size(), 3u);
  double sum = 0.0;
  for (std::size_t k = 0; k < 3; ++k) {
    sum += r.rows[k].mean_D2;
    EXPECT_NEAR(r.S[k], sum, 1e-12 * sum);
  }
  EXPECT_TRUE(r.C.empty());
  EXPECT_TRUE(std::isnan(r.xi[0]));
}

TEST(TrajectoryAnalysis, IdenticalFramesGiveNaNCorrelationWithAWarningNotAnError) {
  std::vector<core::Frame> frames = creeping_frames(1);
  frames.push_back(frames[0]);
  frames[1].time = 1.0;
  TrajectoryAnalysis job({{0, 1}}, cutoff_options());
  for (const core::Frame& f : frames) job.add_frame(f);
  const TrajectoryAnalysisResult r = job.finish();
  EXPECT_TRUE(r.rows[0].C.empty());
  EXPECT_TRUE(std::isnan(r.xi[0]));
  EXPECT_THAT(r.warnings, ::testing::Contains(::testing::HasSubstr("frames 0 -> 1: gamma_i has no variance")));
}

TEST(TrajectoryAnalysis, RefusesUnsortedPairsAndNamesTheFailingPair) {
  EXPECT_THROW(TrajectoryAnalysis({{0, 2}, {0, 1}}, cutoff_options()), std::invalid_argument);
  EXPECT_THROW(TrajectoryAnalysis({{1, 1}}, cutoff_options()), std::invalid_argument);
  EXPECT_THROW(TrajectoryAnalysis({}, cutoff_options()), std::invalid_argument);
  std::vector<core::Frame> frames = creeping_frames(2);
  frames[1].id.back() = 100000;  // a grain missing from frame 0
  TrajectoryAnalysis job({{0, 1}}, cutoff_options());
  job.add_frame(frames[0]);
  EXPECT_THAT([&] { job.add_frame(frames[1]); },
              ::testing::ThrowsMessage<std::runtime_error>(::testing::StartsWith("frames 0 -> 1: ")));
}

}  // namespace
}  // namespace creepkit::analysis
