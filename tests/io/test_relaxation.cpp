// Fixed-cell stress relaxation after an affine step strain on the committed N = 64 packing
// (tests/data/packings/oct_n64_p1e-3_s3.h5; CreepProtocol::fixed_cell, step_strain_xx; docs/relaxation.md):
// the cell is bitwise constant over Heun and RKC2 runs and frame 0 is the exact affine image of the
// packing; the stress right after the step is the first-order affine response (linear in ε, and equal to
// the strain derivative of the energy, −dU/dε = Ω σ_xx); the stream does not depend on the thread count.
// The Lyapunov and monotone-relaxation checks, a 3000 t_0 run, are in tests/core_slow/test_relaxation_lyapunov.cpp.
#include "support/relaxation_run.hpp"

#include "creepkit/core/step_strain.hpp"

#include <gtest/gtest.h>

#include <omp.h>

#include <cmath>
#include <string>
#include <vector>

using namespace creepkit;

namespace {

core::Evaluation evaluate_strained(const io::Packing& pk, double eps) {
  return core::evaluate_configuration(core::step_strain_xx(pk.state, eps), pk.model);
}

}  // namespace

TEST(Relaxation, FixedCellIsBitwiseConstantAndFrameZeroIsTheAffineImage) {
  for (const auto& [name, dt] : {std::pair<std::string, double>{"heun", 0.0}, {"rkc2:6", 4.0}}) {
    const double eps = -1e-4;
    const test::RelaxationCase c = test::relaxation_case(eps, 120.0, name, dt);
    const test::RelaxationRecorder r = test::run_relaxation(c);
    const core::Cell strained = core::step_strained_cell(c.packing.state.cell, eps);
    ASSERT_GT(r.frames.size(), 5u) << name;
    ASSERT_GT(r.samples.size(), 50u) << name;
    for (const auto& f : r.frames) EXPECT_EQ(f.frame.cell.h(), strained.h()) << name << " t = " << f.frame.time;
    for (const auto& m : r.samples) EXPECT_EQ(m.cell.h(), strained.h()) << name << " t = " << m.time;
    const core::Frame& f0 = r.frames.front().frame;
    EXPECT_EQ(f0.time, 0.0);
    const std::vector<Eigen::Vector3d> s0 = f0.unwrapped_lattice();
    for (std::size_t i = 0; i < s0.size(); ++i)
      EXPECT_LT((s0[i] - c.packing.state.s_unwrapped[i]).norm(), 1e-14) << name << " grain " << i;
    // The strain against the packing's cell is the step: E_xx = ε + ε²/2, nothing else.
    EXPECT_NEAR(r.frames.front().macro.strain.E(0, 0), eps + 0.5 * eps * eps, 1e-15) << name;
    EXPECT_NEAR(r.frames.front().macro.strain.E(1, 1), 0.0, 1e-15) << name;
    // Grains do move.
    const std::vector<Eigen::Vector3d> s1 = r.frames.back().frame.unwrapped_lattice();
    double moved = 0.0;
    for (std::size_t i = 0; i < s1.size(); ++i) moved = std::max(moved, (s1[i] - s0[i]).norm());
    EXPECT_GT(moved, 1e-9) << name;
  }
}

// σ(ε) − σ(0) = C ε + O(ε²): the slopes from ε = ∓1e−6 and ∓2e−6 agree to 2%, a compressive step raises
// σ_xx, and the energy's strain derivative gives the stress (dU/dε_xx = −Ω σ_xx at fixed lattice coords).
TEST(Relaxation, StressRightAfterTheStepIsTheFirstOrderAffineResponse) {
  const io::Packing pk = io::read_packing(test::kRelaxationPacking);
  const core::Evaluation e0 = evaluate_strained(pk, 0.0);
  auto slope = [&](double eps) { return Eigen::Matrix3d((evaluate_strained(pk, eps).sigma_int - e0.sigma_int) / eps); };
  for (double sign : {-1.0, 1.0}) {
    const Eigen::Matrix3d c1 = slope(sign * 1e-6), c2 = slope(sign * 2e-6);
    EXPECT_LT(c1(0, 0), 0.0);  // dσ_xx/dε < 0: compression (ε < 0) raises the compressive-positive σ_xx
    EXPECT_LT((c1 - c2).norm(), 0.02 * c1.norm()) << "sign " << sign << "\n" << c1 << "\n" << c2;
    EXPECT_GT(std::abs(c1(1, 1)), 0.05 * std::abs(c1(0, 0)));  // transverse response (Poisson-like)
  }
  const Eigen::Matrix3d cp = slope(1e-6), cm = slope(-1e-6);
  EXPECT_LT((cp - cm).norm(), 0.02 * cp.norm());
  const double h = 1e-6;
  const double dU = (evaluate_strained(pk, h).energy - evaluate_strained(pk, -h).energy) / (2 * h);
  EXPECT_NEAR(dU, -pk.state.cell.volume() * e0.sigma_int(0, 0), 1e-4 * std::abs(dU));
  // The run's frame 0 carries exactly this stress.
  const test::RelaxationCase c = test::relaxation_case(-2e-6, 1.0);
  const test::RelaxationRecorder r = test::run_relaxation(c);
  const Eigen::Matrix3d s_run = r.frames.front().macro.sigma_int;
  EXPECT_LT((s_run - evaluate_strained(pk, -2e-6).sigma_int).norm(), 1e-13 * s_run.norm());
}

TEST(Relaxation, StreamIsBitwiseTheSameOnOneAndTwoThreads) {
  const test::RelaxationCase c = test::relaxation_case(-1e-4, 60.0);
  const int saved = omp_get_max_threads();
  omp_set_num_threads(1);
  const test::RelaxationRecorder a = test::run_relaxation(c);
  omp_set_num_threads(2);
  const test::RelaxationRecorder b = test::run_relaxation(c);
  omp_set_num_threads(saved);
  ASSERT_EQ(a.samples.size(), b.samples.size());
  for (std::size_t k = 0; k < a.samples.size(); ++k) {
    EXPECT_EQ(a.samples[k].sigma_int, b.samples[k].sigma_int) << k;
    EXPECT_EQ(a.samples[k].energy, b.samples[k].energy) << k;
  }
  ASSERT_EQ(a.frames.size(), b.frames.size());
  for (std::size_t k = 0; k < a.frames.size(); ++k) EXPECT_EQ(a.frames[k].frame.position, b.frames[k].frame.position) << k;
}
