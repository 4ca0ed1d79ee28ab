// RKC2 integrator (rkc.hpp) on rate laws with exact or independent answers: second-order convergence
// (translations, cell, rotations with a q-dependent angular velocity), the stability interval β(s) on a
// stiff linear problem, the stability polynomial against the measured amplification, stages_for against
// stable_step, thread-count invariance, and make_integrator parsing.
#include "creepkit/core/dynamics/heun.hpp"
#include "creepkit/core/dynamics/integrator_factory.hpp"
#include "creepkit/core/dynamics/rkc.hpp"
#include "creepkit/core/orientation.hpp"
#include "support/random_draws.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <random>

using namespace creepkit::core;
using Eigen::Matrix3d;
using Eigen::Vector3d;
using ::testing::HasSubstr;

namespace {

State random_state(int n, std::uint64_t seed) {
  const auto [s, q] = creepkit::test::draw_lattice_grains(n, seed);
  Matrix3d g0;
  g0 << 16.0, 0.8, 0.3, 0.8, 15.0, -0.2, 0.3, -0.2, 17.0;
  return make_state(Cell::from_metric(g0), s, q);
}

// ṡ_i = −Λ_i (s^u_i − a_i) with Λ_i = diag(λ_i0, λ_i1, λ_i2) (known eigenvalues), ġ = −c (g − g∞),
// ω_i = constant. Exact solution: s^u_i(t) − a_i = exp(−Λ_i t)(s^u_i(0) − a_i), g likewise.
struct LinearRates {
  std::vector<Vector3d> target, lambda, omega;
  Matrix3d g_inf;
  double c = 0.3;
  void operator()(const State& x, StateRates& r) const {
    r.s_dot.resize(x.size());
    r.omega.resize(x.size());
    for (std::size_t i = 0; i < x.size(); ++i) {
      r.s_dot[i] = -lambda[i].cwiseProduct(x.s_unwrapped[i] - target[i]);
      r.omega[i] = omega[i];
    }
    r.g_dot = -c * (x.cell.metric() - g_inf);
  }
};

// Eigenvalues drawn log-uniformly in [lambda_lo, lambda_hi]; the extremes are always present.
LinearRates linear_rates(const State& x, std::uint64_t seed, double lambda_lo, double lambda_hi) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g;
  std::uniform_real_distribution<double> u(0.0, 1.0);
  LinearRates r;
  for (std::size_t i = 0; i < x.size(); ++i) {
    r.target.push_back(x.s_unwrapped[i] + creepkit::test::draw_vector3(g, rng));
    Vector3d l;
    for (int k = 0; k < 3; ++k) l(k) = lambda_lo * std::pow(lambda_hi / lambda_lo, u(rng));
    r.lambda.push_back(l);
    r.omega.push_back(creepkit::test::draw_vector3(g, rng));
  }
  r.lambda[0](0) = lambda_hi;
  r.lambda[0](1) = lambda_lo;
  r.g_inf = x.cell.metric() * 0.9;
  r.g_inf(0, 1) += 0.4;
  r.g_inf(1, 0) += 0.4;
  return r;
}

// Max error of s^u (absolute) and g (relative) against the exact solution at time T.
double linear_error(const State& x0, const State& x, const LinearRates& law, double T) {
  double err = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const Vector3d e(std::exp(-law.lambda[i](0) * T), std::exp(-law.lambda[i](1) * T), std::exp(-law.lambda[i](2) * T));
    const Vector3d exact = law.target[i] + e.cwiseProduct(x0.s_unwrapped[i] - law.target[i]);
    err = std::max(err, (x.s_unwrapped[i] - exact).norm());
  }
  const Matrix3d g_exact = law.g_inf + (x0.cell.metric() - law.g_inf) * std::exp(-law.c * T);
  return std::max(err, (x.cell.metric() - g_exact).norm() / g_exact.norm());
}

State integrate(Integrator& integ, const State& x0, const RateFunction& f, double T, int steps) {
  State x = x0;
  const double dt = T / steps;
  for (int n = 0; n < steps; ++n) integ.step(x, dt, f);
  return x;
}

// A q-dependent angular velocity with a non-coaxial part: ω_i = k (Q(q_i) e_x) × u_i + Ω_i aligns the body
// x axis with u_i while spinning about Ω_i, so successive rotation increments do not commute.
struct AligningRates {
  std::vector<Vector3d> u, spin;
  double k = 1.3;
  void operator()(const State& x, StateRates& r) const {
    r.s_dot.assign(x.size(), Vector3d::Zero());
    r.omega.resize(x.size());
    for (std::size_t i = 0; i < x.size(); ++i) {
      const Vector3d axis = x.q[i].toRotationMatrix().col(0);
      r.omega[i] = k * axis.cross(u[i]) + spin[i];
    }
    r.g_dot.setZero();
  }
};

double max_misorientation(const State& a, const State& b) {
  double m = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) m = std::max(m, misorientation_angle(a.q[i], b.q[i]));
  return m;
}

}  // namespace

class RkcOrder : public ::testing::TestWithParam<int> {};

TEST_P(RkcOrder, ConvergesAtSecondOrderOnLinearRelaxation) {
  const State x0 = random_state(12, 1);
  const LinearRates law = linear_rates(x0, 2, 0.2, 1.5);
  RkcIntegrator rkc(GetParam());
  const double T = 2.0;
  const double e1 = linear_error(x0, integrate(rkc, x0, law, T, 20), law, T);
  const double e2 = linear_error(x0, integrate(rkc, x0, law, T, 40), law, T);
  const double e3 = linear_error(x0, integrate(rkc, x0, law, T, 80), law, T);
  EXPECT_NEAR(e1 / e2, 4.0, 0.3) << e1 << " " << e2;
  EXPECT_NEAR(e2 / e3, 4.0, 0.3) << e2 << " " << e3;
  EXPECT_LT(e3, 1e-3);
}

TEST_P(RkcOrder, RotationsWithQDependentAngularVelocityConvergeAtSecondOrder) {
  const State x0 = random_state(8, 3);
  AligningRates law;
  std::mt19937_64 rng(4);
  std::normal_distribution<double> g;
  for (std::size_t i = 0; i < x0.size(); ++i) {
    law.u.push_back(creepkit::test::draw_vector3(g, rng).normalized());
    law.spin.push_back(0.8 * creepkit::test::draw_vector3(g, rng));
  }
  const double T = 2.0;
  // Independent reference: Heun with a step 200 times smaller than the finest RKC step.
  HeunIntegrator heun;
  const State ref = integrate(heun, x0, law, T, 8000);
  RkcIntegrator rkc(GetParam());
  const double e1 = max_misorientation(integrate(rkc, x0, law, T, 10), ref);
  const double e2 = max_misorientation(integrate(rkc, x0, law, T, 20), ref);
  const double e3 = max_misorientation(integrate(rkc, x0, law, T, 40), ref);
  EXPECT_NEAR(e1 / e2, 4.0, 0.6) << e1 << " " << e2;
  EXPECT_NEAR(e2 / e3, 4.0, 0.4) << e2 << " " << e3;
  EXPECT_LT(e3, 1e-2);
  EXPECT_GT(e3, 1e-5);  // the reference's own error (~(T/8000)² ≈ 6e−8) is far below what is measured
}

INSTANTIATE_TEST_SUITE_P(Stages, RkcOrder, ::testing::Values(2, 5, 16));

class RkcStability : public ::testing::TestWithParam<int> {};

// Stiff linear problem, eigenvalues in [1e−2, 50]: at dt = 0.9 β(s)/λ_max every mode decays over 10⁴ steps;
// at 1.2 β(s)/λ_max the stiffest mode grows by 10³ within 200 steps.
TEST_P(RkcStability, StableAtNineTenthsOfBetaAndUnstableBeyond) {
  const int s = GetParam();
  const State x0 = random_state(4, 5);
  LinearRates law = linear_rates(x0, 6, 1e-2, 50.0);
  law.c = 1e-2;
  RkcIntegrator rkc(s);
  const double lambda_max = 50.0;
  const double d0 = (x0.s_unwrapped[0] - law.target[0]).norm();
  {
    State x = x0;
    const double dt = 0.9 * rkc.stable_step(lambda_max);
    for (int n = 0; n < 10000; ++n) rkc.step(x, dt, law);
    for (std::size_t i = 0; i < x.size(); ++i)
      EXPECT_LE((x.s_unwrapped[i] - law.target[i]).norm(), (x0.s_unwrapped[i] - law.target[i]).norm()) << i;
    EXPECT_LT(std::abs(x.s_unwrapped[0](0) - law.target[0](0)), 1e-12 * d0);  // the stiffest mode is damped
    EXPECT_LT(linear_error(x0, x, law, x.time), 1e-3);  // and the slow ones follow the exact solution
  }
  {
    State x = x0;
    const double dt = 1.2 * rkc.stable_step(lambda_max);
    int n = 0;
    while (n < 200 && !(std::abs(x.s_unwrapped[0](0) - law.target[0](0)) > 1e3 * d0)) {
      rkc.step(x, dt, law);
      ++n;
    }
    EXPECT_GT(std::abs(x.s_unwrapped[0](0) - law.target[0](0)), 1e3 * d0) << "after " << n << " steps";
  }
}

// One step on ẏ = −λ y multiplies y by R_s(−λ dt); R_s matches 1 + z + z²/2 to O(z³) and |R_s| ≤ 1 on [−β, 0].
TEST_P(RkcStability, StepAmplificationIsTheStabilityPolynomial) {
  const int s = GetParam();
  const RkcCoefficients k = RkcCoefficients::make(s);
  RkcIntegrator rkc(s);
  const State x0 = random_state(1, 7);
  for (double frac : {0.05, 0.3, 0.7, 0.99}) {
    const double lambda = 1.0;
    const double dt = frac * k.beta / lambda;
    LinearRates law = linear_rates(x0, 8, lambda, lambda);
    law.lambda[0] = Vector3d::Constant(lambda);
    State x = x0;
    rkc.step(x, dt, law);
    const double y0 = x0.s_unwrapped[0](2) - law.target[0](2);
    const double y1 = x.s_unwrapped[0](2) - law.target[0](2);
    EXPECT_NEAR(y1 / y0, k.stability_polynomial(-lambda * dt), 1e-9 * std::max(1.0, std::abs(y1 / y0))) << frac;
  }
  for (int m = 0; m <= 1000; ++m) {
    const double z = -k.beta * m / 1000.0;
    EXPECT_LE(std::abs(k.stability_polynomial(z)), 1.0 + 1e-12) << z;
  }
  for (double z : {-1e-2, -2e-2}) {
    const double taylor = 1.0 + z + 0.5 * z * z;
    EXPECT_LT(std::abs(k.stability_polynomial(z) - taylor), 0.2 * std::abs(z * z * z)) << z;
  }
  EXPECT_GT(std::abs(k.stability_polynomial(-1.2 * k.beta)), 1.15);  // (for odd s, |R_s| < 1 a little beyond β)
}

INSTANTIATE_TEST_SUITE_P(Stages, RkcStability, ::testing::Values(2, 3, 10));

TEST(RkcCoefficients, StabilityBoundaryGrowsAsTwoThirdsSSquared) {
  // Verwer et al. 2004: β(s) ≈ (2/3)(s² − 1)(1 − 2ε/15) for the damped RKC2.
  for (int s : {20, 50, 200}) {
    const double beta = RkcCoefficients::make(s).beta;
    EXPECT_NEAR(beta, (2.0 / 3.0) * (s * s - 1.0) * (1.0 - 2.0 * kRkcDamping / 15.0), 2e-3 * beta) << s;
  }
  EXPECT_NEAR(RkcCoefficients::make(2).beta, 2.0, 0.05);  // s = 2: close to Heun's interval, slightly damped
  const RkcCoefficients k = RkcCoefficients::make(9);
  EXPECT_NEAR(k.c[9], 1.0, 1e-14);
  for (int j = 2; j <= 9; ++j) EXPECT_GT(k.c[j], k.c[j - 1]);
  EXPECT_THROW(RkcCoefficients::make(1), std::invalid_argument);
  EXPECT_THROW(RkcCoefficients::make(kRkcMaxStages + 1), std::invalid_argument);
}

TEST(RkcStagesFor, IsTheSmallestStageCountWhoseStableStepCoversDt) {
  const double lambda = 1.95;
  for (int s : {2, 3, 7, 16, 60, 199}) {
    const RkcIntegrator r(s);
    EXPECT_EQ(RkcIntegrator::stages_for(0.999 * r.stable_step(lambda), lambda, 1.0), s);
    EXPECT_EQ(RkcIntegrator::stages_for(1.001 * r.stable_step(lambda), lambda, 1.0), s + 1);
    EXPECT_EQ(RkcIntegrator::stages_for(0.5 * 0.999 * r.stable_step(lambda), lambda, 0.5), s);
    EXPECT_NEAR(r.stable_step(lambda) * lambda, r.coefficients().beta, 1e-12 * r.coefficients().beta);
  }
  EXPECT_EQ(RkcIntegrator::stages_for(1e-3, lambda, 0.8), 2);
  EXPECT_THAT([] { RkcIntegrator::stages_for(1e6, 1.95, 0.8); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("more than 200 stages")));
  EXPECT_THROW(RkcIntegrator::stages_for(-1.0, 1.0, 0.8), std::invalid_argument);
  EXPECT_THROW(RkcIntegrator::stages_for(1.0, 0.0, 0.8), std::invalid_argument);
  EXPECT_THROW(RkcIntegrator::stages_for(1.0, 1.0, 1.5), std::invalid_argument);
  EXPECT_THROW(RkcIntegrator(4).stable_step(-2.0), std::invalid_argument);
}

TEST(Rkc, WrappedAndUnwrappedStayConsistentAndCountersAdvance) {
  const State x0 = random_state(30, 9);
  const LinearRates law = linear_rates(x0, 10, 0.1, 2.0);
  RkcIntegrator rkc(6);
  State x = x0;
  for (int n = 0; n < 25; ++n) rkc.step(x, 0.2, law);
  for (std::size_t i = 0; i < x.size(); ++i) {
    const Vector3d d = x.s_unwrapped[i] - x.s[i];
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(d(k), std::round(d(k)), 1e-12);
      EXPECT_GE(x.s[i](k), 0.0);
      EXPECT_LT(x.s[i](k), 1.0);
    }
    EXPECT_NEAR(x.q[i].norm(), 1.0, 1e-15);
  }
  EXPECT_TRUE(x.cell.is_symmetric_gauge(0.0));
  EXPECT_EQ(x.step, 25u);
  EXPECT_NEAR(x.time, 5.0, 1e-13);
  EXPECT_EQ(rkc.evaluations_per_step(), 6);
  EXPECT_EQ(rkc.name(), "rkc2:6");
}

TEST(Rkc, ConstantAngularVelocityRotatesExactly) {
  const State x0 = random_state(10, 11);
  LinearRates law = linear_rates(x0, 12, 1.0, 1.0);
  for (auto& l : law.lambda) l.setZero();
  law.c = 0.0;
  RkcIntegrator rkc(7);
  const State x = integrate(rkc, x0, law, 2.0, 40);
  // Compare the quaternions themselves (up to sign): an angle from acos(|q_a·q_b|) cannot resolve
  // differences below ~1e-8 rad, whatever the integrator does.
  for (std::size_t i = 0; i < x.size(); ++i) {
    const Eigen::Quaterniond e = rotation_exp(law.omega[i] * 2.0) * x0.q[i];
    const double d = std::min((x.q[i].coeffs() - e.coeffs()).norm(), (x.q[i].coeffs() + e.coeffs()).norm());
    EXPECT_LT(d, 1e-12) << "grain " << i;
  }
}

TEST(Rkc, BitwiseIdenticalOnOneTwoAndFourThreads) {
  const State x0 = random_state(300, 13);
  const LinearRates law = linear_rates(x0, 14, 0.1, 5.0);
  std::vector<State> out;
  for (int t : {1, 2, 4}) {
    omp_set_num_threads(t);
    RkcIntegrator rkc(9);
    out.push_back(integrate(rkc, x0, law, 3.0, 10));
  }
  omp_set_num_threads(1);
  EXPECT_TRUE(out[0] == out[1]);
  EXPECT_TRUE(out[0] == out[2]);
}

TEST(Rkc, FailsClearlyWhenTheMetricLosesDefinitenessAndLeavesTheStateOnBadRates) {
  const State x0 = random_state(4, 15);
  LinearRates law = linear_rates(x0, 16, 0.5, 0.5);
  law.g_inf = -x0.cell.metric();
  law.c = 1.0;
  RkcIntegrator rkc(4);
  State x = x0;
  EXPECT_THAT([&] { rkc.step(x, 20.0, law); },
              ::testing::ThrowsMessage<std::domain_error>(HasSubstr("non-positive cell")));
  EXPECT_TRUE(x == x0);
  EXPECT_THROW(rkc.step(x, -1.0, law), std::invalid_argument);
  EXPECT_THROW(rkc.step(x, std::nan(""), law), std::invalid_argument);
  const RateFunction wrong_size = [](const State&, StateRates& r) {
    r.s_dot.assign(1, Vector3d::Zero());
    r.omega.assign(1, Vector3d::Zero());
  };
  EXPECT_THAT([&] { rkc.step(x, 0.1, wrong_size); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("rates for 1 grains, state has 4")));
  EXPECT_TRUE(x == x0);
  EXPECT_THROW(RkcIntegrator(1), std::invalid_argument);
}

TEST(MakeIntegrator, ParsesHeunAndRkcWithStageCounts) {
  EXPECT_EQ(make_integrator("heun")->name(), "heun");
  EXPECT_EQ(make_integrator("heun")->evaluations_per_step(), 2);
  for (int s : {2, 16, 200}) {
    const std::unique_ptr<Integrator> p = make_integrator("rkc2:" + std::to_string(s));
    EXPECT_EQ(p->name(), "rkc2:" + std::to_string(s));
    EXPECT_EQ(p->evaluations_per_step(), s);
    EXPECT_NEAR(p->stable_step(1.0), RkcCoefficients::make(s).beta, 1e-12 * s * s);
  }
  const std::vector<std::string> names = integrator_names();
  ASSERT_EQ(names.size(), 2u);
  EXPECT_EQ(names[0], "heun");
  EXPECT_THAT(names[1], ::testing::StartsWith("rkc2:S"));
}

TEST(MakeIntegrator, RejectsBadNamesAndStageCountsWithTheAllowedRange) {
  using ::testing::ThrowsMessage;
  EXPECT_THAT([] { make_integrator("rkc2:1"); }, ThrowsMessage<std::invalid_argument>(HasSubstr("must be in [2, 200]")));
  EXPECT_THAT([] { make_integrator("rkc2:201"); }, ThrowsMessage<std::invalid_argument>(HasSubstr("must be in [2, 200]")));
  EXPECT_THAT([] { make_integrator("rkc2:99999999999999999999"); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("must be in [2, 200]")));
  for (const char* bad : {"rkc2:", "rkc2:abc", "rkc2:16x", "rkc2:-3", "rkc2: 4", "rkc2:4.0"})
    EXPECT_THAT([&] { make_integrator(bad); }, ThrowsMessage<std::invalid_argument>(HasSubstr("not a whole number"))) << bad;
  for (const char* bad : {"", "Heun", "rkc3:4", "rkc2", "euler"})
    EXPECT_THAT([&] { make_integrator(bad); }, ThrowsMessage<std::invalid_argument>(HasSubstr("unknown integrator"))) << bad;
}
