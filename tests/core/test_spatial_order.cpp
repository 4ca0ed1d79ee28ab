// sort_grains_spatially (spatial_order.hpp): a permutation into Morton order of the lattice coordinates
// (checked against a bit-by-bit interleave written here), rows moved together, the physics unchanged
// (energy and stress to round-off, forces permuted), and the packings made by RSA and make_random_packing
// come out in that order.
#include "creepkit/core/contact/evaluate.hpp"
#include "creepkit/core/dynamics/random_sequential_addition.hpp"
#include "creepkit/core/random_packing.hpp"
#include "creepkit/core/spatial_order.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <vector>

using namespace creepkit::core;

namespace spatial_order_test {

// Morton code, one bit at a time: bit b of axis a goes to bit 3b + a.
std::uint64_t morton_naive(const Eigen::Vector3d& s) {
  std::uint64_t code = 0;
  for (int a = 0; a < 3; ++a) {
    const auto c = static_cast<std::uint64_t>(std::clamp(std::floor(s[a] * 1024.0), 0.0, 1023.0));
    for (int b = 0; b < 10; ++b) code |= ((c >> b) & 1u) << (3 * b + a);
  }
  return code;
}

bool in_morton_order(const State& x) {
  for (std::size_t i = 1; i < x.size(); ++i)
    if (morton_naive(x.s[i - 1]) > morton_naive(x.s[i])) return false;
  return true;
}

TEST(SpatialOrder, SortsByMortonCodeAndMovesEveryRowTogether) {
  RandomPackingParams rp;
  rp.n = 300;
  rp.relaxation_steps = 0;
  State x = make_random_packing(rp, ContactModel::octahedra());
  // Scramble the order (a fixed reversal and rotation), then sort.
  std::vector<std::size_t> scramble(x.size());
  std::iota(scramble.begin(), scramble.end(), 0);
  std::reverse(scramble.begin(), scramble.end());
  std::rotate(scramble.begin(), scramble.begin() + 77, scramble.end());
  State y = x;
  for (std::size_t k = 0; k < x.size(); ++k) {
    y.s[k] = x.s[scramble[k]];
    y.s_unwrapped[k] = x.s_unwrapped[scramble[k]];
    y.q[k] = x.q[scramble[k]];
  }
  y.species.assign(x.size(), 0);
  y.species[5] = 1;  // a marker that must travel with its grain
  const Eigen::Vector3d marked = y.s[5];
  const std::vector<std::size_t> perm = spatial_order(y);
  State z = y;
  sort_grains_spatially(z);
  EXPECT_TRUE(in_morton_order(z));
  ASSERT_EQ(perm.size(), y.size());
  for (std::size_t k = 0; k < y.size(); ++k) {
    EXPECT_EQ(z.s[k], y.s[perm[k]]) << k;
    EXPECT_EQ(z.s_unwrapped[k], y.s_unwrapped[perm[k]]) << k;
    EXPECT_EQ(z.q[k].coeffs(), y.q[perm[k]].coeffs()) << k;
  }
  std::vector<std::size_t> sorted = perm;
  std::sort(sorted.begin(), sorted.end());
  for (std::size_t k = 0; k < sorted.size(); ++k) EXPECT_EQ(sorted[k], k);  // a permutation
  const auto it = std::find(z.species.begin(), z.species.end(), 1);
  ASSERT_NE(it, z.species.end());
  EXPECT_EQ(z.s[static_cast<std::size_t>(it - z.species.begin())], marked);
  EXPECT_EQ(z.cell.h(), y.cell.h());
}

TEST(SpatialOrder, RenumberingChangesNoPhysics) {
  RandomPackingParams rp;
  rp.n = 400;
  rp.packing_fraction = 0.6;
  rp.relaxation_steps = 0;  // overlapping: many contacts
  const ContactModel m = ContactModel::octahedra();
  State x = make_random_packing(rp, m);
  State y = x;
  std::reverse(y.s.begin(), y.s.end());
  std::reverse(y.s_unwrapped.begin(), y.s_unwrapped.end());
  std::reverse(y.q.begin(), y.q.end());
  const std::vector<std::size_t> perm = spatial_order(y);
  sort_grains_spatially(y);
  const Evaluation a = evaluate_configuration(x, m);
  const Evaluation b = evaluate_configuration(y, m);
  ASSERT_GT(a.contacts_per_grain(), 2.0);
  EXPECT_NEAR(b.energy, a.energy, 1e-13 * a.energy);
  EXPECT_LT((b.sigma_int - a.sigma_int).norm(), 1e-13 * a.sigma_int.norm());
  const std::size_t n = x.size();
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t old = n - 1 - perm[k];  // y before sorting was x reversed
    EXPECT_LT((b.force[k] - a.force[old]).norm(), 1e-12 * (a.force[old].norm() + 1e-300)) << k;
    EXPECT_LT((b.moment[k] - a.moment[old]).norm(), 1e-12 * (a.moment[old].norm() + 1e-300)) << k;
  }
}

TEST(SpatialOrder, NewPackingsComeOutInMortonOrder) {
  RsaParams rp;
  rp.n = 200;
  rp.seed = 5;
  EXPECT_TRUE(in_morton_order(random_sequential_addition(ContactModel::octahedra().shapes[0], rp)));
  RandomPackingParams pp;
  pp.n = 200;
  pp.relaxation_steps = 0;
  EXPECT_TRUE(in_morton_order(make_random_packing(pp, ContactModel::octahedra())));
}

}  // namespace spatial_order_test
