// Fixed-cell stress relaxation after an affine step strain on the committed N = 64 packing
// (tests/data/packings/oct_n64_p1e-3_s3.h5; CreepProtocol::fixed_cell, step_strain_xx; docs/relaxation.md):
// the cell is bitwise constant over Heun and RKC2 runs and frame 0 is the exact affine image of the
// packing; the stress right after the step is the first-order affine response (linear in ε, and equal to
// the strain derivative of the energy, −dU/dε = Ω σ_xx); the energy is a Lyapunov function of the
// fixed-cell flow; the stress relaxation is monotone; the stream does not depend on the thread count.
#include "io_test_util.hpp"

#include "creepkit/core/dynamics/builtin_backend.hpp"
#include "creepkit/core/step_strain.hpp"
#include "creepkit/io/packing_file.hpp"

#include <gtest/gtest.h>

#include <omp.h>

#include <cmath>
#include <string>
#include <vector>

using namespace creepkit;

namespace {

const std::string kPacking = std::string(CREEPKIT_TEST_DATA_DIR) + "/packings/oct_n64_p1e-3_s3.h5";

struct Case {
  io::Packing packing;
  core::CreepProtocol protocol;
  core::CreepStart start;
};

Case relaxation_case(double eps, double duration, const std::string& integrator = "heun", double dt = 0.0) {
  Case c;
  c.packing = io::read_packing(kPacking);
  c.protocol.pressure = c.packing.pressure;
  c.protocol.duration = duration;
  c.protocol.frames_per_decade = 10;
  c.protocol.observables_every = 2.0;
  c.protocol.skin = c.packing.parameters.at("skin").get<double>();
  c.protocol.fixed_cell = true;
  c.protocol.step_strain_xx = eps;
  c.protocol.integrator = integrator;
  c.protocol.dt = dt;
  c.protocol = core::resolve_creep_protocol(c.protocol, c.packing.model, c.packing.state.cell);
  c.start.packing = c.packing.state;
  c.start.model = c.packing.model;
  return c;
}

class Recorder final : public core::Observer {
 public:
  std::vector<core::FrameSample> frames;
  std::vector<core::MacroSample> samples;
  void on_frame(const core::FrameSample& f) override { frames.push_back(f); }
  void on_sample(const core::MacroSample& m) override { samples.push_back(m); }
};

Recorder run(const Case& c) {
  Recorder r;
  core::Observer* const obs[] = {&r};
  core::OverdampedBackend backend;
  EXPECT_TRUE(backend.creep(c.protocol, c.start, obs).completed);
  return r;
}

core::Evaluation evaluate_strained(const io::Packing& pk, double eps) {
  return core::evaluate_configuration(core::step_strain_xx(pk.state, eps), pk.model);
}

}  // namespace

TEST(Relaxation, FixedCellIsBitwiseConstantAndFrameZeroIsTheAffineImage) {
  for (const auto& [name, dt] : {std::pair<std::string, double>{"heun", 0.0}, {"rkc2:6", 4.0}}) {
    const double eps = -1e-4;
    const Case c = relaxation_case(eps, 120.0, name, dt);
    const Recorder r = run(c);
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
  const io::Packing pk = io::read_packing(kPacking);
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
  const Case c = relaxation_case(-2e-6, 1.0);
  const Recorder r = run(c);
  const Eigen::Matrix3d s_run = r.frames.front().macro.sigma_int;
  EXPECT_LT((s_run - evaluate_strained(pk, -2e-6).sigma_int).norm(), 1e-13 * s_run.norm());
}

// At fixed cell the dynamics are a gradient flow of U alone (Mode B: dU/dt = −Σ|F|²/D_g − Σ|M|²/D_r), so U
// never increases; and in the linear regime the stress relaxation is a sum of decaying exponentials with
// positive weights, so |σ_xx − σ_xx(∞)| decreases monotonically (σ∞ from the run's last sample).
TEST(Relaxation, EnergyIsALyapunovFunctionAndTheStressRelaxesMonotonically) {
  const Case c = relaxation_case(-1e-5, 3000.0, "rkc2:8", 5.0);
  const Recorder r = run(c);
  ASSERT_GT(r.samples.size(), 1000u);
  for (std::size_t k = 1; k < r.samples.size(); ++k)
    EXPECT_LE(r.samples[k].energy, r.samples[k - 1].energy + 1e-15 * std::abs(r.samples[k - 1].energy)) << "t = " << r.samples[k].time;
  EXPECT_LT(r.samples.back().energy, r.samples.front().energy);
  const double s_inf = r.samples.back().sigma_int(0, 0);
  const double jump = r.samples.front().sigma_int(0, 0) - s_inf;
  EXPECT_GT(jump, 0.0);  // the compressive step raised σ_xx above its relaxed value
  for (std::size_t k = 1; k + 1 < r.samples.size(); ++k) {
    const double a = std::abs(r.samples[k].sigma_int(0, 0) - s_inf), b = std::abs(r.samples[k - 1].sigma_int(0, 0) - s_inf);
    if (b < 1e-3 * jump) break;  // below this, the residual of σ∞'s own estimate dominates
    EXPECT_LE(a, b) << "t = " << r.samples[k].time;
  }
}

TEST(Relaxation, StreamIsBitwiseTheSameOnOneAndTwoThreads) {
  const Case c = relaxation_case(-1e-4, 60.0);
  const int saved = omp_get_max_threads();
  omp_set_num_threads(1);
  const Recorder a = run(c);
  omp_set_num_threads(2);
  const Recorder b = run(c);
  omp_set_num_threads(saved);
  ASSERT_EQ(a.samples.size(), b.samples.size());
  for (std::size_t k = 0; k < a.samples.size(); ++k) {
    EXPECT_EQ(a.samples[k].sigma_int, b.samples[k].sigma_int) << k;
    EXPECT_EQ(a.samples[k].energy, b.samples[k].energy) << k;
  }
  ASSERT_EQ(a.frames.size(), b.frames.size());
  for (std::size_t k = 0; k < a.frames.size(); ++k) EXPECT_EQ(a.frames[k].frame.position, b.frames[k].frame.position) << k;
}
