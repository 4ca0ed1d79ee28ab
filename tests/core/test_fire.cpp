// FIRE on functions with known minima.
#include "creepkit/core/dynamics/fire.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

using creepkit::core::FireParams;

namespace {
// Runs FIRE on H(x) with gradient grad(x) until |∇H|_∞ < tol; returns iterations (or -1).
template <class Grad>
int minimise(Eigen::VectorXd& x, Grad grad, const FireParams& p, double tol, int cap) {
  auto st = creepkit::core::make_fire_state(x.size(), p);
  const Eigen::VectorXd inv_m = Eigen::VectorXd::Ones(x.size());
  for (int it = 0; it < cap; ++it) {
    const Eigen::VectorXd f = -grad(x);
    if (f.cwiseAbs().maxCoeff() < tol) return it;
    x += creepkit::core::fire_iteration(st, f, inv_m, p);
  }
  return -1;
}
}  // namespace

TEST(Fire, FindsMinimumOfAnisotropicQuadratic) {
  const Eigen::Vector3d k(1.0, 10.0, 100.0), x0(0.3, -0.2, 0.1);
  Eigen::VectorXd x = Eigen::Vector3d(0.05, 0.04, -0.03);
  FireParams p;
  p.dt_max = 0.1;  // stable for the stiffest mode k = 100 (Δt < 2/sqrt(k))
  const int it = minimise(x, [&](const Eigen::VectorXd& y) -> Eigen::VectorXd { return k.cwiseProduct(y - x0); }, p,
                          1e-12, 100000);
  ASSERT_GT(it, 0);
  EXPECT_LT((x - x0).norm(), 1e-12);
}

TEST(Fire, FindsRosenbrockMinimum) {
  Eigen::VectorXd x = Eigen::Vector2d(-1.2, 1.0);
  FireParams p;
  p.dt_max = 0.002;
  p.dt_init = 0.001;
  p.max_step = 0.05;
  auto grad = [](const Eigen::VectorXd& y) -> Eigen::VectorXd {
    Eigen::Vector2d g;
    g << -2.0 * (1.0 - y[0]) - 400.0 * y[0] * (y[1] - y[0] * y[0]), 200.0 * (y[1] - y[0] * y[0]);
    return g;
  };
  ASSERT_GT(minimise(x, grad, p, 1e-9, 2000000), 0);
  EXPECT_NEAR(x[0], 1.0, 1e-8);
  EXPECT_NEAR(x[1], 1.0, 1e-8);
}

TEST(Fire, StepIsCappedAndRestartZeroesVelocity) {
  FireParams p;
  p.max_step = 0.01;
  auto st = creepkit::core::make_fire_state(2, p);
  const Eigen::VectorXd inv_m = Eigen::VectorXd::Ones(2);
  // A huge force: the proposed step must be scaled to max_step along its own direction.
  const Eigen::VectorXd dx = creepkit::core::fire_iteration(st, Eigen::Vector2d(1e6, 5e5), inv_m, p);
  EXPECT_NEAR(dx.cwiseAbs().maxCoeff(), 0.01, 1e-15);
  EXPECT_NEAR(dx[1] / dx[0], 0.5, 1e-12);
  // Reverse the force: P < 0, velocity zeroed, Δt cut, α reset.
  const double dt_before = st.dt;
  const Eigen::VectorXd dx2 = creepkit::core::fire_iteration(st, Eigen::Vector2d(-1e-3, 0.0), inv_m, p);
  EXPECT_EQ(st.velocity.norm(), 0.0);
  EXPECT_EQ(dx2.norm(), 0.0);
  EXPECT_DOUBLE_EQ(st.dt, dt_before * p.f_dec);
  EXPECT_DOUBLE_EQ(st.alpha, p.alpha_start);
  EXPECT_EQ(st.n_restarts, 1);
}

TEST(Fire, RejectsBadParametersAndSizes) {
  FireParams p;
  p.f_dec = 1.5;
  EXPECT_THAT([&] { p.validate(); }, ::testing::ThrowsMessage<std::invalid_argument>(::testing::HasSubstr("f_dec")));
  FireParams q;
  auto st = creepkit::core::make_fire_state(3, q);
  EXPECT_THROW(creepkit::core::fire_iteration(st, Eigen::Vector2d(1, 1), Eigen::Vector2d(1, 1), q),
               std::invalid_argument);
}
