// Neighbour lists whose skin shrinks to fit the cell (SkinFit::kShrinkToFit, verlet_list.hpp): the
// fitted skin is the requested one where it fits and half the room above r_c otherwise; such a list holds
// every pair within r_c (O(N²) over explicit images) and refits as the cell shrinks; a cell below r_c is
// refused naming N; skin 0 rebuilds on any motion; evaluations do not depend on the fitted skin. And the
// a-priori bound on jammed cells (jammed_cell_bound.hpp): the smallest N against its defining inequality.
#include "creepkit/core/contact/evaluate.hpp"
#include "creepkit/core/dynamics/jammed_cell_bound.hpp"
#include "creepkit/core/verlet_list.hpp"
#include "creepkit/core/random_packing.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>
#include <string>
#include <utility>
#include <vector>

using namespace creepkit::core;
using Eigen::Vector3d;
using ::testing::HasSubstr;

// Named, not anonymous: the unity build compiles this file together with other test files.
namespace skin_fit_test {

using PairSet = std::set<std::pair<std::int64_t, std::int64_t>>;

std::vector<Vector3d> random_s(int n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Vector3d> s(static_cast<std::size_t>(n));
  for (auto& v : s) v = Vector3d(u(rng), u(rng), u(rng));
  return s;
}

// Pairs closer than r over the images n ∈ {−1, 0, 1}³ (enough for an orthorhombic cell wider than 2r).
PairSet brute_pairs(const Cell& cell, const std::vector<Vector3d>& s, double r) {
  PairSet out;
  for (std::size_t i = 0; i < s.size(); ++i)
    for (std::size_t j = i + 1; j < s.size(); ++j) {
      double best = 1e300;
      for (int a = -1; a <= 1; ++a)
        for (int b = -1; b <= 1; ++b)
          for (int c = -1; c <= 1; ++c) best = std::min(best, (cell.h() * (s[j] - s[i] + Vector3d(a, b, c))).norm());
      if (best < r) out.insert({static_cast<std::int64_t>(i), static_cast<std::int64_t>(j)});
    }
  return out;
}

// The list's pairs that are closer than r now.
PairSet listed_within(const VerletList& nl, const Cell& cell, const std::vector<Vector3d>& s, double r) {
  PairSet out;
  for (std::int64_t p = 0; p < nl.n_pairs(); ++p) {
    const auto i = static_cast<std::size_t>(nl.half_i()[static_cast<std::size_t>(p)]);
    const auto j = static_cast<std::size_t>(nl.half_j()[static_cast<std::size_t>(p)]);
    if (cell.min_image(s[j] - s[i]).norm() < r) out.insert({static_cast<std::int64_t>(i), static_cast<std::int64_t>(j)});
  }
  return out;
}

TEST(FittedSkin, IsTheRequestedSkinWhereItFitsAndHalfTheRoomElsewhere) {
  const Cell cell = Cell::from_lammps(5.0, 6.0, 7.0, 0.0, 0.0, 0.0);  // w_min/2 = 2.5
  EXPECT_EQ(fitted_skin(0.3, 2.0, cell), 0.3);
  EXPECT_EQ(fitted_skin(0.0, 2.0, cell), 0.0);
  EXPECT_EQ(fitted_skin(0.5, 2.0, cell), 0.25);  // r_c + δ = w_min/2 exactly: does not fit
  EXPECT_EQ(fitted_skin(1.0, 2.0, cell), 0.25);
  EXPECT_EQ(fitted_skin(1.0, 2.4, cell), 0.5 * (2.5 - 2.4));
}

TEST(ShrinkToFitList, HoldsEveryPairWithinTheContactRangeAsTheCellShrinks) {
  const double r_c = 1.7;
  const std::vector<Vector3d> s = random_s(60, 5);
  VerletList nl(r_c, 0.3, SkinFit::kShrinkToFit);
  VerletList fixed(r_c, 0.3);
  for (double L : {4.6, 4.2, 4.0, 3.8, 3.6, 3.45}) {  // w_min/2 from 2.3 (0.3 fits) down to 1.725
    const Cell cell = Cell::from_lammps(L, L * 1.05, L * 1.1, 0.0, 0.0, 0.0);
    nl.update(cell, s);  // rebuilds only once the shrinking cell has left the list's reach
    EXPECT_EQ(nl.skin(), fitted_skin(0.3, r_c, nl.build_cell())) << L;
    EXPECT_EQ(nl.skin_in_use().half_width, 0.5 * nl.build_cell().min_width()) << L;
    EXPECT_EQ(nl.skin_for(cell).skin, fitted_skin(0.3, r_c, cell)) << L;
    EXPECT_EQ(nl.requested_skin(), 0.3);
    EXPECT_LT(nl.list_radius(), 0.5 * cell.min_width()) << L;
    EXPECT_EQ(listed_within(nl, cell, s, r_c), brute_pairs(cell, s, r_c)) << L;
    if (r_c + 0.3 < 0.5 * cell.min_width())
      EXPECT_NO_THROW(fixed.build(cell, s)) << L;
    else
      EXPECT_THROW(fixed.build(cell, s), std::invalid_argument) << L;  // the fixed skin refuses the same cell
  }
  EXPECT_LT(nl.skin(), 0.3);
  EXPECT_GT(nl.n_builds(), 1u);
}

TEST(ShrinkToFitList, RefusesACellBelowTheContactRangeNamingN) {
  const std::vector<Vector3d> s = random_s(20, 2);
  VerletList nl(1.7, 0.3, SkinFit::kShrinkToFit);
  const Cell small = Cell::from_lammps(3.4, 4.0, 4.0, 0.0, 0.0, 0.0);  // w_min/2 = 1.7 = r_c
  try {
    nl.build(small, s);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("not above the contact range"));
    EXPECT_THAT(e.what(), HasSubstr("N = 20 grains"));
  }
}

TEST(ShrinkToFitList, WithSkinZeroRebuildsWheneverAGrainMoves) {
  std::vector<Vector3d> s = random_s(30, 9);
  const Cell cell = Cell::from_lammps(5.0, 5.0, 5.0, 0.0, 0.0, 0.0);
  VerletList nl(1.7, 0.0, SkinFit::kShrinkToFit);
  nl.build(cell, s);
  EXPECT_EQ(nl.skin(), 0.0);
  EXPECT_TRUE(nl.needs_rebuild(cell, s));  // d_allow = 0: every evaluation rebuilds
  EXPECT_EQ(listed_within(nl, cell, s, 1.7), brute_pairs(cell, s, 1.7));
  s[3](0) += 1e-3;
  EXPECT_TRUE(nl.update(cell, s));
  EXPECT_EQ(listed_within(nl, cell, s, 1.7), brute_pairs(cell, s, 1.7));
}

// Forces, moments, stress and energy of a dense packing in a cell too small for the requested skin: a
// shrunk-skin list gives the same bits as a skin-0 list.
TEST(ShrinkToFitList, EvaluationsDoNotDependOnTheFittedSkin) {
  const ContactModel m = ContactModel::octahedra();
  RandomPackingParams p;
  p.n = 40;
  p.packing_fraction = 0.7;  // w_min/2 ≈ 1.83 against r_c ≈ 1.73
  p.seed = 4;
  p.skin = 0.05;
  const State x = make_random_packing(p, m);
  ASSERT_GT(m.interaction_range() + 0.6, 0.5 * x.cell.min_width());  // 0.6 does not fit: the skin shrinks
  VerletList shrunk(m.interaction_range(), 0.6, SkinFit::kShrinkToFit), exact(m.interaction_range(), 0.0);
  shrunk.build(x.cell, x.s);
  exact.build(x.cell, x.s);
  ASSERT_LT(shrunk.skin(), 0.6);
  ASSERT_GT(shrunk.skin(), 0.0);
  EvaluationWorkspace ws;
  Evaluation a, b;
  EvaluationOptions o;
  o.check_neighbor_list = false;  // both were just built for x (a skin-0 list never counts as valid)
  evaluate_configuration(x, m, shrunk, a, ws, o);
  evaluate_configuration(x, m, exact, b, ws, o);
  ASSERT_GT(a.contacts.size(), 0u);
  EXPECT_EQ(a.energy, b.energy);
  EXPECT_EQ(a.sigma_int, b.sigma_int);
  for (std::size_t i = 0; i < x.size(); ++i) {
    EXPECT_EQ(a.force[i], b.force[i]) << i;
    EXPECT_EQ(a.moment[i], b.moment[i]) << i;
  }
}

TEST(JammedCellBound, TheSmallestNIsTheFirstWhoseCubicCellAtTheBoundHoldsTheContactRange) {
  for (const char* name : {"octahedron", "cube", "tetrahedron"}) {
    const ConvexPolyhedron shape = make_shape(name);
    const double r_c = 2.0 * shape.circumradius();
    const std::int64_t n = smallest_jammable_n(r_c, shape.volume());
    // Defining inequality, written out: ½ (N V / φ)^{1/3} > r_c.
    auto fits = [&](std::int64_t k) { return 0.5 * std::cbrt(k * shape.volume() / kJammedPhiLowerBound) > r_c; };
    EXPECT_TRUE(fits(n)) << name;
    EXPECT_FALSE(fits(n - 1)) << name;
    ContactModel m = ContactModel::octahedra();
    m.shapes = {shape};
    m.law.normalising_volume = shape.volume();
    EXPECT_NO_THROW(require_jammable(n, m)) << name;
    try {
      require_jammable(n - 1, m);
      ADD_FAILURE() << name << ": no exception";
    } catch (const std::invalid_argument& e) {
      EXPECT_THAT(e.what(), HasSubstr("N = " + std::to_string(n - 1) + " grains cannot jam")) << name;
      EXPECT_THAT(e.what(), HasSubstr("use N >= " + std::to_string(n))) << name;
    }
  }
}

}  // namespace skin_fit_test
