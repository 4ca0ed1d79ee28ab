#include "creepkit/core/dynamics/rkc.hpp"

#include "creepkit/core/orientation.hpp"
#include "parallel_threshold.hpp"

#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <utility>

namespace creepkit::core {
namespace {

using detail::kParallelMinGrains;
void check_stages(int s) {
  if (s < kRkcMinStages || s > kRkcMaxStages)
    throw std::invalid_argument("RkcIntegrator: stages = " + std::to_string(s) + " must be in [" +
                                std::to_string(kRkcMinStages) + ", " + std::to_string(kRkcMaxStages) + "]");
}

void check_stage_rates(const State& x, const StateRates& r) {
  if (r.s_dot.size() != x.size() || r.omega.size() != x.size())
    throw std::invalid_argument("RkcIntegrator: rates for " + std::to_string(r.s_dot.size()) + " grains, state has " +
                                std::to_string(x.size()));
}

Cell cell_from_metric_checked(const Eigen::Matrix3d& g, const State& x, int stage) {
  const Eigen::Matrix3d gs = 0.5 * (g + g.transpose());
  try {
    return Cell::from_metric(gs);
  } catch (const std::invalid_argument& e) {
    throw std::domain_error("step " + std::to_string(x.step) + " (t = " + std::to_string(x.time) + "), RKC stage " +
                            std::to_string(stage) + ": cell update failed: " + e.what() + " (time step too large?)");
  }
}

void resize(StateIncrement& d, std::size_t n) {
  d.ds.resize(n);
  d.theta.resize(n);
}

void apply_increment_impl(const State& x0, const StateIncrement& d, double tau, int stage, State& out) {
  if (d.ds.size() != x0.size() || d.theta.size() != x0.size())
    throw std::invalid_argument("apply_increment: increment for " + std::to_string(d.ds.size()) +
                                " grains, state has " + std::to_string(x0.size()));
  const std::int64_t n = static_cast<std::int64_t>(x0.size());
  const Cell cell = d.cell_fixed ? x0.cell : cell_from_metric_checked(x0.cell.metric() + d.dg, x0, stage);
  out.s.resize(x0.size());
  out.s_unwrapped.resize(x0.size());
  out.q.resize(x0.size());
  out.species = x0.species;
#pragma omp parallel for schedule(static) if (n >= kParallelMinGrains)
  for (std::int64_t i = 0; i < n; ++i) {
    out.s_unwrapped[i] = x0.s_unwrapped[i] + d.ds[i];
    out.s[i] = Cell::wrap(x0.s[i] + d.ds[i]);
    out.q[i] = apply_rotation_increment(x0.q[i], d.theta[i]);
  }
  out.cell = cell;
  out.step = x0.step;
  out.time = x0.time + tau;
}

// T_j(x), T_j'(x), T_j''(x) for j = 0..s (Chebyshev polynomials of the first kind, three-term recurrences).
struct Chebyshev {
  std::vector<double> t, dt, ddt;
};

Chebyshev chebyshev(int s, double x) {
  Chebyshev c;
  c.t.assign(s + 1, 0.0);
  c.dt.assign(s + 1, 0.0);
  c.ddt.assign(s + 1, 0.0);
  c.t[0] = 1.0;
  c.t[1] = x;
  c.dt[1] = 1.0;
  for (int j = 2; j <= s; ++j) {
    c.t[j] = 2.0 * x * c.t[j - 1] - c.t[j - 2];
    c.dt[j] = 2.0 * c.t[j - 1] + 2.0 * x * c.dt[j - 1] - c.dt[j - 2];
    c.ddt[j] = 4.0 * c.dt[j - 1] + 2.0 * x * c.ddt[j - 1] - c.ddt[j - 2];
  }
  return c;
}

}  // namespace

RkcCoefficients RkcCoefficients::make(int s) {
  check_stages(s);
  RkcCoefficients k;
  k.stages = s;
  k.w0 = 1.0 + kRkcDamping / (static_cast<double>(s) * s);
  const Chebyshev T = chebyshev(s, k.w0);
  k.w1 = T.dt[s] / T.ddt[s];
  std::vector<double> b(s + 1), a(s + 1);
  for (int j = 2; j <= s; ++j) b[j] = T.ddt[j] / (T.dt[j] * T.dt[j]);
  b[0] = b[1] = b[2];
  for (int j = 0; j <= s; ++j) a[j] = 1.0 - b[j] * T.t[j];
  k.mu.assign(s + 1, 0.0);
  k.nu.assign(s + 1, 0.0);
  k.mu_tilde.assign(s + 1, 0.0);
  k.gamma_tilde.assign(s + 1, 0.0);
  k.c.assign(s + 1, 0.0);
  k.mu_tilde[1] = b[1] * k.w1;
  for (int j = 2; j <= s; ++j) {
    k.mu[j] = 2.0 * b[j] * k.w0 / b[j - 1];
    k.nu[j] = -b[j] / b[j - 2];
    k.mu_tilde[j] = 2.0 * b[j] * k.w1 / b[j - 1];
    k.gamma_tilde[j] = -a[j - 1] * k.mu_tilde[j];
    k.c[j] = k.w1 * T.ddt[j] / T.dt[j];
  }
  k.c[1] = k.c[2] / T.dt[2];
  k.beta = (1.0 + k.w0) / k.w1;
  k.a_s_ = a[s];
  k.b_s_ = b[s];
  return k;
}

double RkcCoefficients::stability_polynomial(double z) const {
  const double x = w0 + w1 * z;
  // T_s(x) by the recurrence (valid for any real x).
  double tm2 = 1.0, tm1 = x;
  for (int j = 2; j <= stages; ++j) {
    const double t = 2.0 * x * tm1 - tm2;
    tm2 = tm1;
    tm1 = t;
  }
  return a_s_ + b_s_ * tm1;
}

void apply_increment(const State& x0, const StateIncrement& delta, double tau, State& out) {
  apply_increment_impl(x0, delta, tau, 0, out);
}

RkcIntegrator::RkcIntegrator(int stages) : coeffs_(RkcCoefficients::make(stages)) {}

double RkcIntegrator::stable_step(double lambda_max) const {
  if (!(lambda_max > 0.0) || !std::isfinite(lambda_max))
    throw std::invalid_argument("RkcIntegrator::stable_step: lambda_max = " + std::to_string(lambda_max) +
                                " [1/t_0] must be > 0 and finite");
  return coeffs_.beta / lambda_max;
}

std::string RkcIntegrator::name() const { return "rkc2:" + std::to_string(coeffs_.stages); }

int RkcIntegrator::stages_for(double dt, double lambda_max, double safety) {
  if (!(dt > 0.0) || !std::isfinite(dt))
    throw std::invalid_argument("RkcIntegrator::stages_for: dt = " + std::to_string(dt) + " [t_0] must be > 0");
  if (!(lambda_max > 0.0) || !std::isfinite(lambda_max))
    throw std::invalid_argument("RkcIntegrator::stages_for: lambda_max = " + std::to_string(lambda_max) +
                                " [1/t_0] must be > 0 and finite");
  if (!(safety > 0.0 && safety <= 1.0))
    throw std::invalid_argument("RkcIntegrator::stages_for: safety = " + std::to_string(safety) + " must be in (0, 1]");
  const double need = dt * lambda_max;
  for (int s = kRkcMinStages; s <= kRkcMaxStages; ++s)
    if (need <= safety * RkcCoefficients::make(s).beta) return s;
  throw std::invalid_argument("RkcIntegrator::stages_for: dt lambda_max = " + std::to_string(need) + " needs more than " +
                              std::to_string(kRkcMaxStages) + " stages at safety " + std::to_string(safety) +
                              " (beta(" + std::to_string(kRkcMaxStages) + ") = " +
                              std::to_string(RkcCoefficients::make(kRkcMaxStages).beta) + ")");
}

void RkcIntegrator::step(State& x, double dt, const RateFunction& rates) {
  if (!(dt > 0.0) || !std::isfinite(dt))
    throw std::invalid_argument("RkcIntegrator::step: dt = " + std::to_string(dt) + " [t_0] must be > 0");
  const RkcCoefficients& k = coeffs_;
  const std::size_t n = x.size();
  const std::int64_t ni = static_cast<std::int64_t>(n);
  resize(d_prev2_, n);
  resize(d_prev_, n);
  resize(d_cur_, n);

  rates(x, f0_);
  check_stage_rates(x, f0_);
  // δ_0 = 0, δ_1 = μ̃_1 Δt F_0.
  const double m1 = k.mu_tilde[1] * dt;
#pragma omp parallel for schedule(static) if (ni >= kParallelMinGrains)
  for (std::int64_t i = 0; i < ni; ++i) {
    d_prev2_.ds[i].setZero();
    d_prev2_.theta[i].setZero();
    d_prev_.ds[i] = m1 * f0_.s_dot[i];
    d_prev_.theta[i] = m1 * f0_.omega[i];
  }
  d_prev2_.dg.setZero();
  d_prev_.dg = m1 * f0_.g_dot;
  d_prev_.cell_fixed = f0_.cell_fixed;

  for (int j = 2; j <= k.stages; ++j) {
    apply_increment_impl(x, d_prev_, k.c[j - 1] * dt, j - 1, stage_);
    rates(stage_, fj_);
    check_stage_rates(x, fj_);
    const double mu = k.mu[j], nu = k.nu[j], mt = k.mu_tilde[j] * dt, gt = k.gamma_tilde[j] * dt;
#pragma omp parallel for schedule(static) if (ni >= kParallelMinGrains)
    for (std::int64_t i = 0; i < ni; ++i) {
      d_cur_.ds[i] = mu * d_prev_.ds[i] + nu * d_prev2_.ds[i] + mt * fj_.s_dot[i] + gt * f0_.s_dot[i];
      d_cur_.theta[i] = mu * d_prev_.theta[i] + nu * d_prev2_.theta[i] + mt * fj_.omega[i] + gt * f0_.omega[i];
    }
    d_cur_.dg = mu * d_prev_.dg + nu * d_prev2_.dg + mt * fj_.g_dot + gt * f0_.g_dot;
    d_cur_.cell_fixed = d_prev_.cell_fixed && fj_.cell_fixed;
    std::swap(d_prev2_, d_prev_);  // δ_{j−2} ← δ_{j−1}
    std::swap(d_prev_, d_cur_);    // δ_{j−1} ← δ_j
  }

  // X_{n+1} = X_0 ⊕ δ_s (d_prev_ now holds δ_s).
  const Cell cell = d_prev_.cell_fixed ? x.cell : cell_from_metric_checked(x.cell.metric() + d_prev_.dg, x, k.stages);
#pragma omp parallel for schedule(static) if (ni >= kParallelMinGrains)
  for (std::int64_t i = 0; i < ni; ++i) {
    x.s_unwrapped[i] += d_prev_.ds[i];
    x.s[i] = Cell::wrap(x.s[i] + d_prev_.ds[i]);
    x.q[i] = apply_rotation_increment(x.q[i], d_prev_.theta[i]);
  }
  x.cell = cell;
  x.step += 1;
  x.time += dt;
}

}  // namespace creepkit::core
