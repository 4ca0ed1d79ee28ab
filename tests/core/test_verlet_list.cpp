// Verlet neighbour list with the deforming-cell rebuild criterion, against O(N²) brute force over
// explicit lattice images, before and after deformation and rebuilds (docs/model.md §1.4, §2.3).
#include "creepkit/core/verlet_list.hpp"
#include "support/random_rotation.hpp"
#include "support/random_draws.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <omp.h>

#include <Eigen/Dense>

#include <cmath>
#include <random>
#include <set>
#include <utility>
#include <vector>

using creepkit::core::Cell;
using creepkit::core::VerletList;
using Eigen::Matrix3d;
using Eigen::Vector3d;
using ::testing::HasSubstr;

namespace {

using PairSet = std::set<std::pair<std::int64_t, std::int64_t>>;

// Pairs closer than r by the shortest image over explicit shifts n in {-2..2}^3 (no rounding; enough for
// the test cells, whose tilts stay near or below one edge of a cell of width ≥ 3 r).
PairSet brute_pairs(const Cell& cell, const std::vector<Vector3d>& s, double r) {
  const Matrix3d& h = cell.h();
  std::vector<Vector3d> shift;
  for (int a = -2; a <= 2; ++a)
    for (int b = -2; b <= 2; ++b)
      for (int c = -2; c <= 2; ++c) shift.push_back(h * Vector3d(a, b, c));
  PairSet out;
  for (std::size_t i = 0; i < s.size(); ++i)
    for (std::size_t j = i + 1; j < s.size(); ++j) {
      const Vector3d ds = s[j] - s[i];
      const Vector3d base = h * (ds - Vector3d(std::floor(ds(0)), std::floor(ds(1)), std::floor(ds(2))));
      double best = 1e300;
      for (const Vector3d& sh : shift) best = std::min(best, (base + sh).squaredNorm());
      if (std::sqrt(best) < r) out.insert({static_cast<std::int64_t>(i), static_cast<std::int64_t>(j)});
    }
  return out;
}

PairSet half_pairs(const VerletList& nl) {
  PairSet out;
  for (std::int64_t p = 0; p < nl.n_pairs(); ++p) out.insert({nl.half_i()[static_cast<std::size_t>(p)], nl.half_j()[static_cast<std::size_t>(p)]});
  return out;
}

// Internal consistency of full list, half list and the full→half map.
void expect_consistent(const VerletList& nl) {
  const std::int64_t n = nl.size();
  std::int64_t prev_i = -1, prev_j = -1;
  for (std::int64_t p = 0; p < nl.n_pairs(); ++p) {
    const std::int64_t i = nl.half_i()[static_cast<std::size_t>(p)], j = nl.half_j()[static_cast<std::size_t>(p)];
    ASSERT_LT(i, j);
    ASSERT_TRUE(i > prev_i || (i == prev_i && j > prev_j)) << "half list not sorted at pair " << p;
    ASSERT_GE(p, nl.half_offsets()[static_cast<std::size_t>(i)]);
    ASSERT_LT(p, nl.half_offsets()[static_cast<std::size_t>(i) + 1]);
    prev_i = i;
    prev_j = j;
  }
  std::int64_t entries = 0;
  for (std::int64_t i = 0; i < n; ++i) {
    const auto row = nl.neighbors(i);
    for (std::size_t k = 0; k < row.size(); ++k) {
      const std::int64_t j = row[k];
      ASSERT_NE(j, i);
      if (k > 0) {
        ASSERT_LT(row[k - 1], row[k]);
      }
      const std::int64_t e = nl.full_offsets()[static_cast<std::size_t>(i)] + static_cast<std::int64_t>(k);
      const std::int64_t p = nl.full_to_half()[static_cast<std::size_t>(e)];
      ASSERT_EQ(nl.half_i()[static_cast<std::size_t>(p)], std::min(i, j));
      ASSERT_EQ(nl.half_j()[static_cast<std::size_t>(p)], std::max(i, j));
      ++entries;
    }
  }
  EXPECT_EQ(entries, 2 * nl.n_pairs());
}

std::vector<Vector3d> random_coords(std::mt19937_64& rng, int n) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Vector3d> s(static_cast<std::size_t>(n));
  for (auto& x : s) x = creepkit::test::draw_vector3(u, rng);
  return s;
}

Matrix3d tilted_h(std::mt19937_64& rng, double L, double tilt) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Matrix3d h;
  h << L, tilt * L * u(rng), tilt * L * u(rng),  //
      0.0, 1.05 * L, tilt * L * u(rng),          //
      0.0, 0.0, 0.95 * L;
  return creepkit::test::random_rotation(rng) * h;
}

}  // namespace

TEST(VerletListBuild, ContainsExactlyPairsWithinListRadiusInTiltedCell) {
  std::mt19937_64 rng(314159);
  for (int trial = 0; trial < 2; ++trial) {
    const Cell cell = Cell::from_h(tilted_h(rng, 9.0, 0.5));
    const auto s = random_coords(rng, 250);
    VerletList nl(1.2, 0.3);
    nl.build(cell, s);
    EXPECT_EQ(half_pairs(nl), brute_pairs(cell, s, 1.5));
    expect_consistent(nl);
    EXPECT_FALSE(nl.needs_rebuild(cell, s));
  }
}

TEST(VerletListRebuild, CriterionIsHalfSkinForACellAtRest) {
  const Cell cell = Cell::from_lammps(10.0, 10.0, 10.0, 0.0, 0.0, 0.0);
  VerletList nl(1.0, 0.4);
  std::vector<Vector3d> s = {Vector3d(0.1, 0.5, 0.5), Vector3d(0.25, 0.5, 0.5)};
  nl.build(cell, s);
  EXPECT_NEAR(nl.allowed_drift(cell), 0.2, 1e-15);
  s[0](0) += 0.0199;  // 0.199 d_p < skin/2
  EXPECT_FALSE(nl.needs_rebuild(cell, s));
  s[0](0) += 0.0002;  // 0.2001 d_p > skin/2
  EXPECT_TRUE(nl.needs_rebuild(cell, s));
}

TEST(VerletListRebuild, AllowedDriftShrinksWithSmallestStretch) {
  const Cell cell = Cell::from_lammps(10.0, 10.0, 10.0, 0.0, 0.0, 0.0);
  VerletList nl(1.0, 0.4);
  // Two grains at separation 1.41 along x: outside the list radius 1.4.
  std::vector<Vector3d> s = {Vector3d(0.2, 0.5, 0.5), Vector3d(0.341, 0.5, 0.5)};
  nl.build(cell, s);
  EXPECT_EQ(nl.n_pairs(), 0);
  // Compress x by 0.95 at fixed s: the pair is now 1.3395 apart; d_allow = (0.95·1.4 − 1)/2 = 0.165.
  const Cell squeezed = Cell::from_lammps(9.5, 10.0, 10.0, 0.0, 0.0, 0.0);
  EXPECT_NEAR(nl.allowed_drift(squeezed), 0.165, 1e-12);
  // Each grain moves 0.164 towards the other: separation 1.3395 − 0.328 = 1.0115 > r_c. Still valid.
  std::vector<Vector3d> t = s;
  t[0](0) += 0.164 / 9.5;
  t[1](0) -= 0.164 / 9.5;
  EXPECT_FALSE(nl.needs_rebuild(squeezed, t));
  EXPECT_GT((squeezed.h() * (t[1] - t[0])).norm(), nl.interaction_range());
  // 0.166 each (separation 1.0075): the bound is tight up to this slack, and it now asks to rebuild.
  t = s;
  t[0](0) += 0.166 / 9.5;
  t[1](0) -= 0.166 / 9.5;
  EXPECT_TRUE(nl.needs_rebuild(squeezed, t));
  // A contraction below r_c/r_L leaves no drift at all.
  const Cell crushed = Cell::from_lammps(10.0 / 1.45, 10.0, 10.0, 0.0, 0.0, 0.0);
  EXPECT_LT(nl.allowed_drift(crushed), 0.0);
  EXPECT_TRUE(nl.needs_rebuild(crushed, s));
}

TEST(VerletListRebuild, ListStaysCompleteUnderShearCompressionAndNoise) {
  std::mt19937_64 rng(2718);
  Matrix3d h = tilted_h(rng, 9.0, 0.3);
  std::vector<Vector3d> s = random_coords(rng, 200);
  const double r_c = 1.2;
  VerletList nl(r_c, 0.3);
  nl.build(Cell::from_h(h), s);
  std::normal_distribution<double> g(0.0, 1.0);
  // Velocity gradient: strong shear plus compression along one axis, a little rotation.
  Matrix3d L;
  L << -0.002, 0.006, 0.0,  //
      0.0, 0.001, 0.0015,    //
      0.0005, 0.0, 0.0005;
  int checks = 0;
  for (int step = 0; step < 120; ++step) {
    h = (Matrix3d::Identity() + L) * h;
    const Cell cell = Cell::from_h(h);
    for (auto& x : s) x += cell.h_inv() * creepkit::test::draw_vector3(g, rng) * 0.01;  // non-affine noise
    nl.update(cell, s);
    ASSERT_FALSE(nl.needs_rebuild(cell, s));
    // Completeness: every pair within r_c is in the list.
    if (step % 24 == 0) {
      const PairSet within = brute_pairs(cell, s, r_c);
      const PairSet listed = half_pairs(nl);
      for (const auto& p : within) ASSERT_TRUE(listed.count(p)) << "pair (" << p.first << "," << p.second << ") missing at step " << step;
      expect_consistent(nl);
      ++checks;
    }
  }
  EXPECT_EQ(checks, 5);
  EXPECT_GT(nl.n_builds(), 3u) << "builds: " << nl.n_builds();  // the deformation did force rebuilds
  EXPECT_LT(nl.n_builds(), 100u);
}

TEST(VerletListBuild, RefusesListRadiusAtHalfMinWidthAfterCellShrinks) {
  const Cell big = Cell::from_lammps(6.0, 6.0, 6.0, 0.0, 0.0, 0.0);
  const std::vector<Vector3d> s = {Vector3d(0.1, 0.1, 0.1), Vector3d(0.5, 0.5, 0.5)};
  VerletList nl(2.3, 0.3);
  nl.build(big, s);  // 2.6 < 3
  const Cell sheared = Cell::from_lammps(6.0, 6.0, 6.0, 4.0, 0.0, 0.0);  // w_x = 216/|a2 x a3| = 4.99
  EXPECT_TRUE(nl.needs_rebuild(sheared, s));
  try {
    nl.update(sheared, s);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("list radius"));
    EXPECT_THAT(e.what(), HasSubstr("w_min/2"));
  }
  EXPECT_THROW(VerletList(1.0, -0.1), std::invalid_argument);
  EXPECT_THROW(VerletList(0.0, 0.1), std::invalid_argument);
  try {
    VerletList bad(1.0, -0.1);
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("skin"));
  }
}

TEST(VerletListBuild, NoGrainsAndOneGrainGiveEmptyLists) {
  const Cell cell = Cell::from_lammps(6.0, 6.0, 6.0, 0.0, 0.0, 0.0);
  VerletList nl(1.0, 0.3);
  nl.build(cell, std::vector<Vector3d>{});
  EXPECT_EQ(nl.size(), 0);
  EXPECT_EQ(nl.n_pairs(), 0);
  nl.build(cell, std::vector<Vector3d>{Vector3d(0.5, 0.5, 0.5)});
  EXPECT_EQ(nl.size(), 1);
  EXPECT_EQ(nl.n_pairs(), 0);
  EXPECT_TRUE(nl.neighbors(0).empty());
  // A different N always asks for a rebuild.
  EXPECT_TRUE(nl.needs_rebuild(cell, std::vector<Vector3d>(2, Vector3d::Zero())));
}

TEST(VerletListBuild, ListsIndependentOfThreadCount) {
  std::mt19937_64 rng(11);
  const Cell cell = Cell::from_h(tilted_h(rng, 14.0, 0.4));
  const auto s = random_coords(rng, 3000);
  const int saved = omp_get_max_threads();
  VerletList a(1.2, 0.3), b(1.2, 0.3);
  omp_set_num_threads(1);
  a.build(cell, s);
  omp_set_num_threads(4);
  b.build(cell, s);
  omp_set_num_threads(saved);
  EXPECT_EQ(a.full_indices(), b.full_indices());
  EXPECT_EQ(a.full_offsets(), b.full_offsets());
  EXPECT_EQ(a.full_to_half(), b.full_to_half());
  EXPECT_EQ(a.half_j(), b.half_j());
  EXPECT_GT(a.n_pairs(), 0);
}
