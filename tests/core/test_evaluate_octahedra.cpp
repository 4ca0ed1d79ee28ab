// The compact all-octahedron evaluation path (OctahedronPose per grain, evaluate_configuration.cpp) against
// the GrainGeometry path it replaces (forced through libcore's internal evaluation_path.hpp), bit for bit,
// and its independence of the thread count.
#include "contact/evaluation_path.hpp"
#include "creepkit/core/contact/evaluate.hpp"
#include "creepkit/core/verlet_list.hpp"
#include "creepkit/core/random_packing.hpp"
#include "support/models.hpp"

#include <gtest/gtest.h>
#include <omp.h>

#include <vector>

using namespace creepkit::core;

namespace {

// The same model on the GrainGeometry path (the path of a model with any non-octahedron shape), whose
// octahedron pairs still dispatch to the octahedron kernel.
Evaluation on_grain_geometry_path(const State& st, const ContactModel& m, const VerletList& nl) {
  Evaluation e;
  EvaluationWorkspace ws;
  creepkit::core::detail::evaluate_configuration_on_path(st, m, nl, e, ws, EvaluationOptions{},
                                                         creepkit::core::detail::GrainPath::grain_geometry);
  return e;
}

// N = 1200 (above the parallel threshold), unrelaxed random grains at φ = 0.45: plenty of overlaps.
const State& packing() {
  static const State st = [] {
    RandomPackingParams p;
    p.n = 1200;
    p.packing_fraction = 0.45;
    p.seed = 77;
    p.relaxation_steps = 0;
    return make_random_packing(p, creepkit::test::octahedra());
  }();
  return st;
}

void expect_bitwise_equal(const Evaluation& a, const Evaluation& b) {
  EXPECT_TRUE(a.force == b.force);
  EXPECT_TRUE(a.lattice_force == b.lattice_force);
  EXPECT_TRUE(a.moment == b.moment);
  EXPECT_EQ(a.energy, b.energy);
  EXPECT_TRUE(a.sigma_c == b.sigma_c);
  EXPECT_TRUE(a.sigma_int_lattice == b.sigma_int_lattice);
  EXPECT_TRUE(a.net_moment == b.net_moment);
  EXPECT_EQ(a.n_contacts, b.n_contacts);
  EXPECT_EQ(a.contact_type_counts, b.contact_type_counts);
  EXPECT_EQ(a.pair_flags, b.pair_flags);
  ASSERT_EQ(a.contacts.size(), b.contacts.size());
  for (std::size_t c = 0; c < a.contacts.size(); ++c) {
    EXPECT_EQ(a.contacts[c].j, b.contacts[c].j);
    EXPECT_EQ(a.contacts[c].volume, b.contacts[c].volume);
    EXPECT_EQ(a.contacts[c].type, b.contacts[c].type);
  }
}

}  // namespace

TEST(EvaluateOctahedra, CompactPathEqualsGrainGeometryPathBitwise) {
  const State& st = packing();
  VerletList nl(creepkit::test::octahedra().interaction_range(), 0.3);
  nl.build(st.cell, st.s);
  const Evaluation compact = evaluate_configuration(st, creepkit::test::octahedra(), nl);
  const Evaluation general = on_grain_geometry_path(st, creepkit::test::octahedra(), nl);
  ASSERT_GT(compact.n_contacts, 500);
  EXPECT_TRUE(compact.ok());
  expect_bitwise_equal(compact, general);
}

TEST(EvaluateOctahedra, CompactPathIsBitwiseIndependentOfThreadCount) {
  const State& st = packing();
  VerletList nl(creepkit::test::octahedra().interaction_range(), 0.3);
  nl.build(st.cell, st.s);
  const int saved = omp_get_max_threads();
  std::vector<Evaluation> ev;
  EvaluationWorkspace ws;  // reused across thread counts, as the dynamics do
  for (int t : {1, 2}) {
    omp_set_num_threads(t);
    Evaluation e;
    evaluate_configuration(st, creepkit::test::octahedra(), nl, e, ws);
    ev.push_back(std::move(e));
  }
  omp_set_num_threads(saved);
  ASSERT_GT(ev[0].n_contacts, 500);
  expect_bitwise_equal(ev[1], ev[0]);
}
