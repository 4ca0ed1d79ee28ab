// The affine step strain (step_strain.hpp) and the fixed cell (overdamped.hpp, heun.hpp, rkc.hpp): the step
// scales the x row of h and nothing else, so grains move exactly affinely; a fixed cell has ġ = 0 and is
// kept bit for bit by both integrators, in any gauge, while grains still move; the protocol validates both.
#include "creepkit/core/dynamics/backend.hpp"
#include "creepkit/core/dynamics/integrator_factory.hpp"
#include "creepkit/core/dynamics/overdamped.hpp"
#include "creepkit/core/step_strain.hpp"
#include "support/random_draws.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

using namespace creepkit::core;
using Eigen::Matrix3d;
using Eigen::Vector3d;

namespace {

State tilted_state(int n, std::uint64_t seed) {
  const auto [s, q] = creepkit::test::draw_lattice_grains(n, seed);
  Matrix3d h;
  h << 5.0, 0.3, -0.2, 0.1, 4.8, 0.25, -0.15, 0.05, 5.2;  // general, not symmetric
  return make_state(Cell::from_h(h), s, q);
}

// Grains drift (ṡ = a_i, ω = b_i) and the cell would shrink (ġ = −g) unless the rates say it is fixed.
struct DriftRates {
  bool fixed = false;
  void operator()(const State& x, StateRates& r) const {
    r.s_dot.resize(x.size());
    r.omega.resize(x.size());
    for (std::size_t i = 0; i < x.size(); ++i) {
      r.s_dot[i] = Vector3d(0.01 * static_cast<double>(i % 3), -0.02, 0.005) - 0.1 * x.s_unwrapped[i];
      r.omega[i] = Vector3d(0.1, 0.2 * static_cast<double>(i % 2), -0.05);
    }
    r.g_dot = fixed ? Matrix3d::Zero() : Matrix3d(-0.01 * x.cell.metric());
    r.cell_fixed = fixed;
  }
};

}  // namespace

TEST(StepStrain, ScalesRowXOfTheCellAndKeepsLatticeCoordinatesAndOrientations) {
  const State x = tilted_state(20, 7);
  for (double eps : {-2e-5, -1e-5, 3e-3}) {
    const State y = step_strain_xx(x, eps);
    EXPECT_EQ(y.s, x.s);
    EXPECT_EQ(y.s_unwrapped, x.s_unwrapped);
    ASSERT_EQ(y.q.size(), x.q.size());
    for (std::size_t i = 0; i < x.size(); ++i) EXPECT_EQ(y.q[i].coeffs(), x.q[i].coeffs()) << i;
    EXPECT_EQ(y.step, x.step);
    EXPECT_EQ(y.time, x.time);
    const Matrix3d& h0 = x.cell.h();
    const Matrix3d& h1 = y.cell.h();
    for (int c = 0; c < 3; ++c) {
      EXPECT_EQ(h1(0, c), (1.0 + eps) * h0(0, c));
      EXPECT_EQ(h1(1, c), h0(1, c));
      EXPECT_EQ(h1(2, c), h0(2, c));
    }
    EXPECT_NEAR(y.cell.volume(), (1.0 + eps) * x.cell.volume(), 1e-13 * x.cell.volume());
    Matrix3d F = Matrix3d::Identity();
    F(0, 0) += eps;
    for (std::size_t i = 0; i < x.size(); ++i) {
      const Vector3d r_affine = F * x.cell.to_cartesian(x.s_unwrapped[i]);
      EXPECT_LT((y.cell.to_cartesian(y.s_unwrapped[i]) - r_affine).norm(), 1e-14 * r_affine.norm() + 1e-15) << i;
    }
  }
}

TEST(StepStrain, ZeroIsTheIdentityBitForBit) {
  const State x = tilted_state(5, 3);
  EXPECT_TRUE(step_strain_xx(x, 0.0) == x);
  EXPECT_EQ(step_strain_xx(x, 0.0).cell.h_inv(), x.cell.h_inv());
}

TEST(StepStrain, RefusesNonFiniteOrCollapsingStrains) {
  const State x = tilted_state(3, 1);
  for (double bad : {-1.0, 1.0, -1.5, std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()})
    EXPECT_THROW((void)step_strain_xx(x, bad), std::invalid_argument) << bad;
}

TEST(FixedCell, RatesHaveZeroCellRateAndTheSameGrainRates) {
  const State x = tilted_state(8, 5);
  Evaluation ev;
  ev.force.assign(x.size(), Vector3d(1e-3, -2e-3, 5e-4));
  ev.moment.assign(x.size(), Vector3d(-1e-4, 0.0, 3e-4));
  ev.sigma_int_lattice = 2.0 * Matrix3d::Identity();
  OverdampedParams p;
  StateRates moving, fixed;
  overdamped_rates(x, ev, p, moving);
  p.fixed_cell = true;
  overdamped_rates(x, ev, p, fixed);
  EXPECT_FALSE(moving.cell_fixed);
  EXPECT_NE(moving.g_dot, Matrix3d::Zero());
  EXPECT_TRUE(fixed.cell_fixed);
  EXPECT_EQ(fixed.g_dot, Matrix3d::Zero());
  EXPECT_EQ(fixed.s_dot, moving.s_dot);
  EXPECT_EQ(fixed.omega, moving.omega);
}

TEST(FixedCell, ValidationRefusesAnAppliedStressAndABadStepStrain) {
  OverdampedParams p;
  p.fixed_cell = true;
  EXPECT_NO_THROW(p.validate());
  p.sigma_ext = 1e-7;
  EXPECT_THAT([&] { p.validate(); }, ::testing::ThrowsMessage<std::invalid_argument>(::testing::HasSubstr("fixed cell")));
  CreepProtocol c;
  c.pressure = 1e-4;
  c.duration = 1.0;
  c.dt = 0.1;
  c.D_r = 1.0;
  c.fixed_cell = true;
  EXPECT_NO_THROW(c.validate());
  c.step_strain_xx = -1e-5;
  EXPECT_NO_THROW(c.validate());
  c.step_strain_xx = -1.0;
  EXPECT_THAT([&] { c.validate(); }, ::testing::ThrowsMessage<std::invalid_argument>(::testing::HasSubstr("step strain")));
  c.step_strain_xx = 0.0;
  c.sigma_ext = 1e-6;
  EXPECT_THROW(c.validate(), std::invalid_argument);
}

// Both integrators keep a fixed, non-symmetric cell bit for bit (h, h⁻¹ and Ω) while the grains move; a
// moving cell, by contrast, is rebuilt from its metric in the symmetric gauge.
TEST(FixedCell, HeunAndRkcKeepTheCellBitForBitWhileGrainsMove) {
  for (const char* name : {"heun", "rkc2:7"}) {
    State x = tilted_state(12, 11);
    const State x0 = x;
    const auto integrator = make_integrator(name);
    const DriftRates fixed{true};
    const RateFunction rates = [&](const State& s, StateRates& r) { fixed(s, r); };
    for (int k = 0; k < 25; ++k) integrator->step(x, 0.3, rates);
    EXPECT_EQ(x.cell.h(), x0.cell.h()) << name;
    EXPECT_EQ(x.cell.h_inv(), x0.cell.h_inv()) << name;
    EXPECT_EQ(x.cell.volume(), x0.cell.volume()) << name;
    EXPECT_NE(x.s_unwrapped, x0.s_unwrapped) << name;
    EXPECT_EQ(x.step, 25u) << name;
    State y = x0;
    const DriftRates moving{false};
    const RateFunction mrates = [&](const State& s, StateRates& r) { moving(s, r); };
    integrator->step(y, 0.3, mrates);
    EXPECT_NE(y.cell.h(), x0.cell.h()) << name;
    EXPECT_TRUE(y.cell.is_symmetric_gauge(1e-12)) << name;  // a moving cell is kept in the symmetric gauge
  }
}
