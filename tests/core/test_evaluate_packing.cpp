// Random test/benchmark packings (random_packing.hpp) and the State value type.
#include "creepkit/core/contact/evaluate.hpp"
#include "creepkit/core/random_packing.hpp"
#include "creepkit/core/state.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>

using namespace creepkit::core;
using Eigen::Vector3d;
using ::testing::HasSubstr;

namespace {
RandomPackingParams params(std::int64_t n, std::uint64_t seed, int steps) {
  RandomPackingParams p;
  p.n = n;
  p.seed = seed;
  p.relaxation_steps = steps;
  return p;
}
}  // namespace

TEST(RandomPacking, SameSeedGivesIdenticalStateForAnyThreadCount) {
  const ContactModel m = ContactModel::octahedra();
  RandomPackingParams p = params(1100, 3, 3);  // N above the parallel threshold
  p.packing_fraction = 0.3;
  const int saved = omp_get_max_threads();
  omp_set_num_threads(1);
  const State a = make_random_packing(p, m);
  omp_set_num_threads(2);
  const State b = make_random_packing(p, m);
  omp_set_num_threads(saved);
  EXPECT_TRUE(a == b);
  p.seed = 4;
  const State c = make_random_packing(p, m);
  EXPECT_FALSE(a == c);
}

TEST(RandomPacking, HasRequestedPackingFractionAndValidState) {
  const ContactModel m = ContactModel::octahedra();
  RandomPackingParams p = params(100, 9, 20);
  p.packing_fraction = 0.5;
  RandomPackingReport rep;
  const State st = make_random_packing(p, m, &rep);
  EXPECT_EQ(st.size(), 100u);
  EXPECT_NEAR(100.0 * std::sqrt(3.0) / 2.0 / st.cell.volume(), 0.5, 1e-14);
  EXPECT_TRUE(st.cell.is_symmetric_gauge());
  EXPECT_NO_THROW(st.validate(1));
  EXPECT_LE(rep.steps, 20);
  // The report describes the returned state.
  const Evaluation ev = evaluate_configuration(st, m);
  EXPECT_EQ(ev.energy, rep.energy);
  EXPECT_EQ(ev.max_overlap_volume, rep.max_overlap_volume);
  EXPECT_EQ(ev.contacts_per_grain(), rep.contacts_per_grain);
}

TEST(RandomPacking, RelaxationLowersEnergyAndDeepestOverlap) {
  const ContactModel m = ContactModel::octahedra();
  RandomPackingReport r0, r1;
  (void)make_random_packing(params(128, 5, 0), m, &r0);
  (void)make_random_packing(params(128, 5, 60), m, &r1);
  EXPECT_LT(r1.energy, 0.05 * r0.energy);
  EXPECT_LT(r1.max_overlap_volume, 0.3 * r0.max_overlap_volume);
  EXPECT_GT(r1.contacts_per_grain, 3.0);  // still a dense, contact-rich packing
}

TEST(RandomPacking, RejectsBadParametersNamingTheField) {
  const ContactModel m = ContactModel::octahedra();
  RandomPackingParams p;
  p.packing_fraction = 1.5;
  try {
    (void)make_random_packing(p, m);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("packing_fraction"));
  }
  p = RandomPackingParams{};
  p.n = 0;
  EXPECT_THROW((void)make_random_packing(p, m), std::invalid_argument);
  p = RandomPackingParams{};
  p.n = 8;  // cell far too small for 2R + skin
  EXPECT_THROW((void)make_random_packing(p, m), std::invalid_argument);
}

TEST(ReplicatePacking, TiledPackingHasSameContactsPerGrainAndEightTimesEnergy) {
  const ContactModel m = ContactModel::octahedra();
  const State st = make_random_packing(params(64, 17, 40), m);
  const State big = replicate_packing(st, 2);
  ASSERT_EQ(big.size(), 512u);
  EXPECT_NEAR(big.cell.volume(), 8.0 * st.cell.volume(), 1e-12 * big.cell.volume());
  const Evaluation a = evaluate_configuration(st, m);
  const Evaluation b = evaluate_configuration(big, m);
  EXPECT_EQ(b.n_contacts, 8 * a.n_contacts);
  EXPECT_NEAR(b.energy, 8.0 * a.energy, 1e-12 * b.energy);
  EXPECT_LT((b.sigma_c - a.sigma_c).norm(), 1e-11 * a.sigma_c.norm());
  // Each pair force of a copy agrees to round-off of the pair's geometry (its separation comes from other
  // lattice coordinates, ~1e−13 of the force at these depths), so a grain's net force agrees to that fraction
  // of the pair forces it sums, not of the net force, which cancels part of them.
  std::vector<double> pair_force_sum(st.size(), 0.0);
  for (const ContactRecord& c : a.contacts) {
    pair_force_sum[static_cast<std::size_t>(c.i)] += c.force.norm();
    pair_force_sum[static_cast<std::size_t>(c.j)] += c.force.norm();
  }
  for (std::size_t c = 0; c < 8; ++c)
    for (std::size_t i = 0; i < st.size(); ++i)
      EXPECT_LT((b.force[c * st.size() + i] - a.force[i]).norm(), 1e-12 * (1e-6 + pair_force_sum[i])) << c << " " << i;
  EXPECT_THROW((void)replicate_packing(st, 0), std::invalid_argument);
}

TEST(StateValue, ValidateNamesTheOffendingGrain) {
  State st = make_state(Cell::from_lammps(5, 5, 5, 0, 0, 0), {Vector3d(0.1, 0.2, 0.3), Vector3d(1.5, -0.25, 0.0)},
                        {Eigen::Quaterniond(1, 0, 0, 0), Eigen::Quaterniond(0, 2, 0, 0)});
  EXPECT_TRUE(st.s[1].isApprox(Vector3d(0.5, 0.75, 0.0)));
  EXPECT_EQ(st.s_unwrapped[1], Vector3d(1.5, -0.25, 0.0));
  EXPECT_NEAR(st.q[1].norm(), 1.0, 1e-15);
  State copy = st;
  EXPECT_TRUE(copy == st);
  copy.q[1] = Eigen::Quaterniond(0, 0, 1, 0);
  EXPECT_FALSE(copy == st);
  st.s[1](0) = 1.0;  // not wrapped
  try {
    st.validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("s[1]"));
  }
  // Frame round trip keeps the unwrapped coordinates through the image counters.
  State ok = make_state(Cell::from_lammps(5, 6, 7, 1, 0.5, -1), {Vector3d(2.25, -0.5, 0.75)},
                        {Eigen::Quaterniond(0.5, 0.5, -0.5, 0.5)});
  const State back = state_from_frame(frame_from_state(ok));
  EXPECT_LT((back.s_unwrapped[0] - ok.s_unwrapped[0]).norm(), 1e-14);
  EXPECT_EQ(back.q[0].coeffs(), ok.q[0].coeffs());
}
