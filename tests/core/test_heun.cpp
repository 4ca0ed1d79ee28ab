// Heun integrator on rate laws with exact solutions: second-order convergence, exact rotations,
// consistency of wrapped and unwrapped coordinates, thread-count invariance.
#include "creepkit/core/dynamics/heun.hpp"
#include "creepkit/core/orientation.hpp"
#include "support/random_draws.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <omp.h>

#include <cmath>
#include <random>

using namespace creepkit::core;
using Eigen::Matrix3d;
using Eigen::Vector3d;

namespace {

State small_state(int n, std::uint64_t seed) {
  const auto [s, q] = creepkit::test::draw_lattice_grains(n, seed);
  Matrix3d g0;
  g0 << 25.0, 1.0, 0.5, 1.0, 24.0, -0.3, 0.5, -0.3, 26.0;
  return make_state(Cell::from_metric(g0), s, q);
}

// Linear relaxation: ṡ_i = −k (s^u_i − a_i), ġ = −c (g − g∞), constant ω_i. Exact solution known.
struct LinearRates {
  std::vector<Vector3d> target;
  std::vector<Vector3d> omega;
  Matrix3d g_inf;
  double k = 0.7, c = 0.3;
  void operator()(const State& x, StateRates& r) const {
    r.s_dot.resize(x.size());
    r.omega.resize(x.size());
    for (std::size_t i = 0; i < x.size(); ++i) {
      r.s_dot[i] = -k * (x.s_unwrapped[i] - target[i]);
      r.omega[i] = omega[i];
    }
    r.g_dot = -c * (x.cell.metric() - g_inf);
  }
};

LinearRates make_rates(const State& x, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g;
  LinearRates r;
  for (std::size_t i = 0; i < x.size(); ++i) {
    r.target.push_back(x.s_unwrapped[i] + creepkit::test::draw_vector3(g, rng));
    r.omega.push_back(creepkit::test::draw_vector3(g, rng));
  }
  r.g_inf = x.cell.metric() * 0.9;
  r.g_inf(0, 1) += 0.4;
  r.g_inf(1, 0) += 0.4;
  return r;
}

double error_after(const State& x0, const LinearRates& law, double T, int steps) {
  State x = x0;
  HeunWorkspace ws;
  const double dt = T / steps;
  for (int n = 0; n < steps; ++n) heun_step(x, dt, law, ws);
  double err = 0.0;
  const double e = std::exp(-law.k * T);
  for (std::size_t i = 0; i < x.size(); ++i) {
    const Vector3d exact = law.target[i] + (x0.s_unwrapped[i] - law.target[i]) * e;
    err = std::max(err, (x.s_unwrapped[i] - exact).norm());
  }
  const Matrix3d g_exact = law.g_inf + (x0.cell.metric() - law.g_inf) * std::exp(-law.c * T);
  err = std::max(err, (x.cell.metric() - g_exact).norm() / g_exact.norm());
  return err;
}

}  // namespace

TEST(Heun, ConvergesAtSecondOrderOnLinearRelaxation) {
  const State x0 = small_state(20, 1);
  const LinearRates law = make_rates(x0, 2);
  const double e1 = error_after(x0, law, 2.0, 20);
  const double e2 = error_after(x0, law, 2.0, 40);
  const double e3 = error_after(x0, law, 2.0, 80);
  EXPECT_NEAR(e1 / e2, 4.0, 0.3);
  EXPECT_NEAR(e2 / e3, 4.0, 0.3);
  EXPECT_LT(e3, 1e-4);
}

TEST(Heun, ConstantAngularVelocityRotatesExactly) {
  const State x0 = small_state(10, 3);
  LinearRates law = make_rates(x0, 4);
  law.k = 0.0;
  law.c = 0.0;
  State x = x0;
  HeunWorkspace ws;
  const double dt = 0.05;
  for (int n = 0; n < 40; ++n) heun_step(x, dt, law, ws);
  for (std::size_t i = 0; i < x.size(); ++i) {
    const Eigen::Quaterniond exact = rotation_exp(law.omega[i] * 2.0) * x0.q[i];
    EXPECT_LT(misorientation_angle(x.q[i], exact), 1e-12);
    EXPECT_NEAR(x.q[i].norm(), 1.0, 1e-15);
  }
  EXPECT_EQ(x.step, 40u);
  EXPECT_NEAR(x.time, 2.0, 1e-14);
}

TEST(Heun, WrappedAndUnwrappedStayConsistentAndCellStaysSymmetric) {
  const State x0 = small_state(30, 5);
  const LinearRates law = make_rates(x0, 6);
  State x = x0;
  HeunWorkspace ws;
  for (int n = 0; n < 50; ++n) heun_step(x, 0.1, law, ws);
  for (std::size_t i = 0; i < x.size(); ++i) {
    const Vector3d d = x.s_unwrapped[i] - x.s[i];
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(d(k), std::round(d(k)), 1e-12);
      EXPECT_GE(x.s[i](k), 0.0);
      EXPECT_LT(x.s[i](k), 1.0);
    }
  }
  EXPECT_TRUE(x.cell.is_symmetric_gauge(0.0));
}

TEST(Heun, BitwiseIdenticalOnOneTwoAndFourThreads) {
  const State x0 = small_state(257, 7);
  const LinearRates law = make_rates(x0, 8);
  std::vector<State> out;
  for (int t : {1, 2, 4}) {
    omp_set_num_threads(t);
    State x = x0;
    HeunWorkspace ws;
    for (int n = 0; n < 10; ++n) heun_step(x, 0.1, law, ws);
    out.push_back(x);
  }
  omp_set_num_threads(1);
  EXPECT_TRUE(out[0] == out[1]);
  EXPECT_TRUE(out[0] == out[2]);
}

TEST(Heun, FailsClearlyWhenTheMetricLosesDefiniteness) {
  const State x0 = small_state(4, 9);
  LinearRates law = make_rates(x0, 10);
  law.g_inf = -x0.cell.metric();
  law.c = 1.0;
  State x = x0;
  HeunWorkspace ws;
  EXPECT_THAT([&] { heun_step(x, 5.0, law, ws); },
              ::testing::ThrowsMessage<std::domain_error>(::testing::HasSubstr("non-positive cell")));
  EXPECT_THROW(heun_step(x, -1.0, law, ws), std::invalid_argument);
}

#include "creepkit/core/contact/evaluate.hpp"
#include "creepkit/core/dynamics/jamming.hpp"

TEST(RotateToSymmetricGauge, IsARigidRotationThatKeepsTheEnergy) {
  State x = small_state(30, 21);
  Matrix3d h;
  h << 5.0, 0.7, 0.2, 0.1, 5.2, 0.4, -0.3, 0.2, 4.9;
  x.cell = Cell::from_h(h);
  const ContactModel m = ContactModel::octahedra();
  const Evaluation before = evaluate_configuration(x, m);
  State y = x;
  rotate_to_symmetric_gauge(y);
  EXPECT_TRUE(y.cell.is_symmetric_gauge(0.0));
  EXPECT_LT((y.cell.metric() - x.cell.metric()).norm(), 1e-12 * x.cell.metric().norm());
  const Evaluation after = evaluate_configuration(y, m);
  ASSERT_GT(before.energy, 0.0);
  EXPECT_NEAR(after.energy, before.energy, 1e-12 * before.energy);
  EXPECT_NEAR(after.pressure, before.pressure, 1e-12 * std::abs(before.pressure));
}
