#include "creepkit/analysis/neighborhoods.hpp"
#include "creepkit/analysis/paired_frames.hpp"

#include "analysis_test_support.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>

namespace creepkit::analysis {
namespace {

using ::testing::HasSubstr;

TEST(Neighborhoods, FromPairsIsFullSortedAndDeduplicated) {
  const std::vector<std::array<std::int32_t, 2>> pairs = {{3, 1}, {0, 2}, {1, 3}, {2, 1}, {0, 3}};
  const Neighborhoods nl = neighborhoods_from_pairs(5, pairs);
  ASSERT_EQ(nl.size(), 5u);
  EXPECT_THAT(std::vector<std::int32_t>(nl.row(0).begin(), nl.row(0).end()), ::testing::ElementsAre(2, 3));
  EXPECT_THAT(std::vector<std::int32_t>(nl.row(1).begin(), nl.row(1).end()), ::testing::ElementsAre(2, 3));
  EXPECT_THAT(std::vector<std::int32_t>(nl.row(2).begin(), nl.row(2).end()), ::testing::ElementsAre(0, 1));
  EXPECT_THAT(std::vector<std::int32_t>(nl.row(3).begin(), nl.row(3).end()), ::testing::ElementsAre(0, 1));
  EXPECT_EQ(nl.count(4), 0);
  EXPECT_EQ(nl.pair_count(), 4u);
  EXPECT_EQ(nl.max_count(), 2);
}

TEST(Neighborhoods, FromPairsRejectsSelfPairsAndBadIndices) {
  EXPECT_THROW(neighborhoods_from_pairs(3, std::vector<std::array<std::int32_t, 2>>{{1, 1}}), std::invalid_argument);
  EXPECT_THROW(neighborhoods_from_pairs(3, std::vector<std::array<std::int32_t, 2>>{{0, 3}}), std::invalid_argument);
}

TEST(NeighborsWithin, MatchesBruteForceInATriclinicCell) {
  const core::Cell cell = test::triclinic_cell(5.0);
  const auto s = test::uniform_lattice_points(250, 17);
  const double rc = 1.9;
  const Neighborhoods nl = neighbors_within(cell, s, rc);
  const Neighborhoods ref = neighborhoods_from_pairs(s.size(), test::brute_force_pairs(cell, s, rc));
  EXPECT_EQ(nl.offset, ref.offset);
  EXPECT_EQ(nl.index, ref.index);
  EXPECT_GT(nl.pair_count(), 500u);
}

TEST(NeighborsWithin, RefusesACutoffOfHalfTheMinimumWidth) {
  const core::Cell cell = test::triclinic_cell(5.0);
  const auto s = test::uniform_lattice_points(20, 1);
  const double half = 0.5 * cell.min_width();
  try {
    neighbors_within(cell, s, half);
    FAIL() << "expected a throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("w_min/2"));
  }
  EXPECT_NO_THROW(neighbors_within(cell, s, 0.99 * half));
}

TEST(NeighborsFromContacts, MapsFrameIndicesToAscendingIdOrder) {
  const core::Cell cell = core::Cell::from_h(10.0 * Eigen::Matrix3d::Identity());
  const auto s = test::uniform_lattice_points(6, 3);
  // Frame lists ids 50, 10, 40, 20, 60, 30 (sorted order: 10 20 30 40 50 60 = frame index 1 3 5 2 0 4).
  core::Frame a = test::make_frame(cell, s, {50, 10, 40, 20, 60, 30}, 0.0, 0);
  core::Contact c1, c2, c3;
  c1.i = 1; c1.j = 0; c1.volume = 1e-4;              // ids 10–50 → ranks 0–4
  c2.i = 3; c2.j = 5; c2.volume = std::nan("");      // ids 20–30, unknown volume counts → ranks 1–2
  c3.i = 2; c3.j = 4; c3.volume = 0.0;               // no overlap: skipped
  a.contacts = std::vector<core::Contact>{c1, c2, c3};
  core::Frame b = a;
  const PairedFrames p = pair_frames(a, b);
  const Neighborhoods nl = neighbors_from_contacts(a, p);
  EXPECT_THAT(std::vector<std::int32_t>(nl.row(0).begin(), nl.row(0).end()), ::testing::ElementsAre(4));
  EXPECT_THAT(std::vector<std::int32_t>(nl.row(1).begin(), nl.row(1).end()), ::testing::ElementsAre(2));
  EXPECT_THAT(std::vector<std::int32_t>(nl.row(2).begin(), nl.row(2).end()), ::testing::ElementsAre(1));
  EXPECT_EQ(nl.count(3), 0);
  EXPECT_EQ(nl.pair_count(), 2u);
}

TEST(NeighborsFromContacts, FrameWithoutContactsThrows) {
  const core::Cell cell;
  const auto s = test::uniform_lattice_points(3, 3);
  const core::Frame a = test::make_frame(cell, s, {1, 2, 3}, 0.0, 0);
  const PairedFrames p = pair_frames(a, a);
  EXPECT_THROW(neighbors_from_contacts(a, p), std::invalid_argument);
}

TEST(PairFrames, MatchesGrainsByIdWhateverTheOrder) {
  const core::Cell ca = test::triclinic_cell(4.0);
  const core::Cell cb = core::Cell::from_h(1.01 * ca.h());
  const auto s = test::uniform_lattice_points(8, 9);
  std::vector<std::int64_t> ids = {7, 3, 9, 1, 12, 5, 4, 30};
  core::Frame a = test::make_frame(ca, s, ids, 1.0, 10);
  // Frame b: the same grains, reversed order, displaced by a known amount per id.
  std::vector<Eigen::Vector3d> sb(s.rbegin(), s.rend());
  std::vector<std::int64_t> idb(ids.rbegin(), ids.rend());
  for (std::size_t k = 0; k < sb.size(); ++k) sb[k] += Eigen::Vector3d(1e-3 * static_cast<double>(idb[k]), 0, 0);
  core::Frame b = test::make_frame(cb, sb, idb, 2.0, 20);
  const PairedFrames p = pair_frames(a, b);
  EXPECT_TRUE(std::is_sorted(p.id.begin(), p.id.end()));
  ASSERT_EQ(p.size(), 8u);
  for (std::size_t k = 0; k < p.size(); ++k) {
    const Eigen::Vector3d ds = p.su_b[k] - p.su_a[k];
    EXPECT_NEAR(ds(0), 1e-3 * static_cast<double>(p.id[k]), 1e-13);
    EXPECT_NEAR(ds(1), 0.0, 1e-13);
  }
  EXPECT_EQ(p.t_a, 1.0);
  EXPECT_EQ(p.t_b, 2.0);
  EXPECT_FALSE(p.has_orientation());
}

TEST(PairFrames, DifferentIdSetsOrDuplicatesThrow) {
  const core::Cell c;
  const auto s = test::uniform_lattice_points(3, 9);
  const core::Frame a = test::make_frame(c, s, {1, 2, 3}, 0, 0);
  const core::Frame b = test::make_frame(c, s, {1, 2, 4}, 1, 1);
  const core::Frame d = test::make_frame(c, s, {1, 2, 2}, 1, 1);
  try {
    pair_frames(a, b);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("grain id 3"));
  }
  try {
    pair_frames(a, d);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("occurs more than once"));
  }
}

}  // namespace
}  // namespace creepkit::analysis
