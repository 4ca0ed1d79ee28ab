#include "creepkit/analysis/interval_analysis.hpp"

#include "analysis_test_support.hpp"
#include "support/random_draws.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

namespace creepkit::analysis {
namespace {

TEST(AnalyzeInterval, ShuffledFramesGiveTheSameResultsInAscendingIdOrder) {
  const core::Cell ca = test::triclinic_cell(7.0);
  Eigen::Matrix3d A = Eigen::Matrix3d::Identity();
  A(0, 0) = 1.0 - 3e-4;
  const core::Cell cb = core::Cell::from_h(A * ca.h());
  const auto sa = test::uniform_lattice_points(300, 12);
  std::mt19937_64 rng(4);
  std::normal_distribution<double> nd(0.0, 1e-5);  // lattice units: 7e-5 d_p
  std::vector<Eigen::Vector3d> sb(sa.size());
  for (std::size_t i = 0; i < sa.size(); ++i) sb[i] = sa[i] + creepkit::test::draw_vector3(nd, rng);
  std::vector<std::int64_t> ids(sa.size());
  for (std::size_t i = 0; i < ids.size(); ++i) ids[i] = 1000 + 3 * static_cast<std::int64_t>(i);
  const core::Frame fa = test::make_frame(ca, sa, ids, 10.0, 100);
  const core::Frame fb = test::make_frame(cb, sb, ids, 12.0, 120);
  // Shuffled copies of both frames, in different orders.
  std::vector<std::size_t> pa(sa.size()), pb(sa.size());
  for (std::size_t i = 0; i < pa.size(); ++i) pa[i] = pb[i] = i;
  std::shuffle(pa.begin(), pa.end(), rng);
  std::shuffle(pb.begin(), pb.end(), rng);
  auto permuted = [](const core::Frame& f, const std::vector<std::size_t>& p) {
    core::Frame g = f;
    for (std::size_t k = 0; k < p.size(); ++k) {
      g.position[k] = f.position[p[k]];
      g.id[k] = f.id[p[k]];
    }
    return g;
  };
  IntervalOptions opt;
  opt.neighbors = NeighborSource::kCutoff;
  opt.cutoff = 1.6;
  const IntervalAnalysis ref = analyze_interval(fa, fb, opt);
  const IntervalAnalysis shuf = analyze_interval(permuted(fa, pa), permuted(fb, pb), opt);
  EXPECT_EQ(ref.frames.id, shuf.frames.id);
  ASSERT_EQ(ref.fit.size(), shuf.fit.size());
  for (std::size_t i = 0; i < ref.fit.size(); ++i) {
    if (!ref.fit.valid[i]) continue;
    EXPECT_NEAR(ref.fit.D2[i], shuf.fit.D2[i], 1e-12 * ref.fit.D2[i]);
    EXPECT_NEAR(ref.fit.eps_xx[i], shuf.fit.eps_xx[i], 1e-15);
  }
  EXPECT_EQ(ref.stats.n_invalid, shuf.stats.n_invalid);
  EXPECT_NEAR(ref.stats.mean_D2, shuf.stats.mean_D2, 1e-12 * ref.stats.mean_D2);
  // Mean axial strain ≈ the cell's E_xx (the grains follow the cell affinely, plus noise).
  EXPECT_NEAR(ref.stats.mean_eps_xx, 0.5 * ((1 - 3e-4) * (1 - 3e-4) - 1), 1e-5);
  EXPECT_TRUE(ref.stats.pdf_ok);
  EXPECT_EQ(ref.stats.pdf.bins(), 60u);
  EXPECT_DOUBLE_EQ(ref.stats.rates.dt, 2.0);
  EXPECT_TRUE(std::isnan(ref.stats.rates.rate_R));  // no orientations
}

TEST(AnalyzeInterval, IdenticalFramesHaveZeroStrainAndNoHistogram) {
  const core::Cell c = test::triclinic_cell(6.0);
  const auto s = test::uniform_lattice_points(200, 2);
  std::vector<std::int64_t> ids(s.size());
  for (std::size_t i = 0; i < ids.size(); ++i) ids[i] = static_cast<std::int64_t>(i);
  IntervalOptions opt;
  opt.neighbors = NeighborSource::kCutoff;
  opt.cutoff = 1.6;
  const IntervalAnalysis r = analyze_interval(test::make_frame(c, s, ids, 0.0, 0), test::make_frame(c, s, ids, 1.0, 1), opt);
  EXPECT_NEAR(r.stats.mean_D2, 0.0, 1e-26);
  EXPECT_FALSE(r.stats.pdf_ok || r.stats.std_eps_xx > 1e-15);
}

}  // namespace
}  // namespace creepkit::analysis
