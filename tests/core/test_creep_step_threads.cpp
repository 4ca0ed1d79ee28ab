// A whole creep step of the overdamped dynamics (neighbour-list builds, direct evaluations, rates and the
// integrator's per-grain arithmetic) at N above every parallel threshold of libcore (list build 2048,
// evaluation 1024, integrators 256 grains) gives the same bits on 1, 2 and 3 threads, for Heun and RKC2;
// so does the frame evaluation with its contact list after the steps.
#include "creepkit/core/dynamics/integrator_factory.hpp"
#include "creepkit/core/dynamics/overdamped.hpp"
#include "creepkit/core/random_packing.hpp"

#include <gtest/gtest.h>
#include <omp.h>

#include <memory>
#include <string>
#include <vector>

namespace {

using namespace creepkit::core;

// Unrelaxed random grains at φ = 0.4: thousands of overlaps, deep enough to move the grains each step.
State overlapping_grains() {
  RandomPackingParams p;
  p.n = 4096;
  p.packing_fraction = 0.4;
  p.seed = 4096;
  p.relaxation_steps = 0;
  return make_random_packing(p, ContactModel::octahedra());
}

struct Outcome {
  State state;
  Evaluation lean;   // the dynamics' evaluation (no contact list) at the final state
  StateRates rates;  // and its rates
  Evaluation frame;  // the frame evaluation (with the contact list) at the final state
  std::uint64_t list_builds = 0;
};

// Three steps of dt = 1e-3 t_0 with skin 0 (the list rebuilt at every stage), then the rates and a frame
// evaluation of the final state.
Outcome steps_on(int threads, const std::string& integrator, const State& x0) {
  omp_set_num_threads(threads);
  OverdampedParams p;
  p.pressure = 1e-4;
  p.sigma_ext = 1e-6;
  OverdampedSystem system(ContactModel::octahedra(), p, 0.0);
  const RateFunction rates = [&system](const State& s, StateRates& r) { system(s, r); };
  const std::unique_ptr<Integrator> step = make_integrator(integrator);
  Outcome out{x0, {}, {}, {}, 0};
  for (int k = 0; k < 3; ++k) step->step(out.state, 1e-3, rates);
  system(out.state, out.rates);
  out.lean = system.last();
  out.frame = system.evaluate(out.state);
  out.list_builds = system.verlet_list().n_builds();
  return out;
}

void expect_same_bits(const Outcome& a, const Outcome& b, int threads) {
  EXPECT_TRUE(a.state == b.state) << threads << " threads";
  EXPECT_TRUE(a.lean.force == b.lean.force) << threads << " threads";
  EXPECT_TRUE(a.lean.moment == b.lean.moment) << threads << " threads";
  EXPECT_TRUE(a.lean.contact_count == b.lean.contact_count) << threads << " threads";
  EXPECT_EQ(a.lean.energy, b.lean.energy) << threads << " threads";
  EXPECT_TRUE(a.lean.sigma_c == b.lean.sigma_c) << threads << " threads";
  EXPECT_TRUE(a.rates.s_dot == b.rates.s_dot) << threads << " threads";
  EXPECT_TRUE(a.rates.omega == b.rates.omega) << threads << " threads";
  EXPECT_TRUE(a.rates.g_dot == b.rates.g_dot) << threads << " threads";
  EXPECT_TRUE(a.frame.force == b.frame.force) << threads << " threads";
  EXPECT_TRUE(a.frame.moment == b.frame.moment) << threads << " threads";
  EXPECT_EQ(a.frame.energy, b.frame.energy) << threads << " threads";
  EXPECT_TRUE(a.frame.sigma_c == b.frame.sigma_c) << threads << " threads";
  EXPECT_TRUE(a.frame.contact_count == b.frame.contact_count) << threads << " threads";
  EXPECT_EQ(a.frame.contact_type_counts, b.frame.contact_type_counts) << threads << " threads";
  ASSERT_EQ(a.frame.contacts.size(), b.frame.contacts.size()) << threads << " threads";
  for (std::size_t c = 0; c < a.frame.contacts.size(); ++c) {
    EXPECT_EQ(a.frame.contacts[c].j, b.frame.contacts[c].j) << c;
    EXPECT_TRUE(a.frame.contacts[c].force == b.frame.contacts[c].force) << c;
  }
}

void check_integrator(const std::string& integrator) {
  const State x0 = overlapping_grains();
  const int saved = omp_get_max_threads();
  std::vector<Outcome> runs;
  for (int t : {1, 2, 3}) runs.push_back(steps_on(t, integrator, x0));
  omp_set_num_threads(saved);
  ASSERT_GT(runs[0].frame.n_contacts, 2000);
  EXPECT_TRUE(runs[0].lean.force == runs[0].frame.force);  // the direct pass and the slot gather agree
  EXPECT_GT(runs[0].list_builds, 3u);  // rebuilt during the steps, not only at the start
  EXPECT_FALSE(runs[0].state.s == x0.s);
  for (int k = 1; k < 3; ++k) expect_same_bits(runs[0], runs[static_cast<std::size_t>(k)], k + 1);
}

}  // namespace

TEST(CreepStepThreads, HeunStepsAreBitwiseIdenticalOnOneTwoAndThreeThreads) { check_integrator("heun"); }

TEST(CreepStepThreads, RkcStepsAreBitwiseIdenticalOnOneTwoAndThreeThreads) { check_integrator("rkc2:4"); }
