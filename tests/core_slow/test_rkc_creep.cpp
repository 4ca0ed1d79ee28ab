// RKC2 against Heun on real creep (docs/model.md §5, docs/integrators.md): the N = 64 packing at P = 1e−3,
// tests/data/packings/oct_n64_p1e-3_s3.h5, Mode B, D_g = D_c = 1, D_r = d_p², σ_ext = 1e−2 P, over ≈ 3 τ_1.
// γ(t) of RKC at 10, 30, 100, 300 and 600 times Heun's default step must agree with Heun at the default step within
// 1% of max γ (the Δt-halving tolerance of docs/model.md §5.3), and H_app must be non-increasing step
// to step within the §5.1 bound. Evaluation counts and CPU times are printed for the report.
#include "creepkit/core/contact/evaluate.hpp"
#include "creepkit/core/dynamics/backend.hpp"
#include "creepkit/core/dynamics/heun.hpp"
#include "creepkit/core/dynamics/integrator.hpp"
#include "creepkit/core/dynamics/overdamped.hpp"
#include "creepkit/core/dynamics/rkc.hpp"
#include "creepkit/core/strain.hpp"
#include "creepkit/io/packing_file.hpp"
#include "support/random_draws.hpp"

#include <gtest/gtest.h>

#include <omp.h>

#include <algorithm>
#include <filesystem>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <map>
#include <random>

using namespace creepkit::core;
using Eigen::Matrix3d;
using Eigen::Vector3d;

namespace {

constexpr double kP = 1e-3;
constexpr double kSigmaExt = 1e-2 * kP;
constexpr double kSkin = 0.1;
constexpr int kHeunSteps = 18000;   // 18000 × 0.513 t_0 ≈ 9.2·10³ t_0 ≈ 3 τ_1 (τ_1 ≈ 3·10³ t_0, docs/model.md §8.4)

// The start packing: the committed tests/data/packings/oct_n64_p1e-3_s3.h5 (made by creepkit-jam
// --n 64 --pressure 1e-3 --seed 3 --skin 0.1), read with creepkit::io.
struct Packing {
  State state;
  ContactModel model;
};

const Packing& packing_and_report() {
  static const Packing p = [] {
    const std::filesystem::path file = std::filesystem::path(CREEPKIT_TEST_DATA_DIR) / "packings" / "oct_n64_p1e-3_s3.h5";
    const creepkit::io::Packing f = creepkit::io::read_packing(file);
    Packing out;
    out.state = f.state;
    out.model = f.model;
    out.state.step = 0;
    out.state.time = 0.0;
    return out;
  }();
  return p;
}

const State& packing() { return packing_and_report().state; }

OverdampedParams creep_params() {
  OverdampedParams p;
  p.mode = DissipationMode::kCartesianDrag;
  p.D_g = 1.0;
  p.D_r = 1.0;  // D_g d_p², d_p = 1
  p.D_c = 1.0;
  p.pressure = kP;
  p.sigma_ext = kSigmaExt;
  return p;
}

double heun_default_dt() {
  CreepProtocol cp;
  cp.sigma_ext = kSigmaExt;
  cp.pressure = kP;
  cp.duration = 1.0;
  return default_time_step(cp, ContactModel::octahedra(), packing().cell);
}

struct CreepRun {
  std::vector<double> gamma;        // γ after every step, from t = 0 (gamma[n] at t = n dt)
  std::int64_t evaluations = 0;     // rate evaluations by the integrator (diagnostic evaluations excluded)
  double cpu_seconds = 0.0;         // process CPU time of the integration (diagnostics included)
  double time = 0.0;                // final time [t_0]
  std::int64_t h_violations = 0;    // steps with H_app(n+1) − H_app(n) above the §5.1 bound
  double worst_h_excess = -1e300;   // max over steps of (ΔH_app − bound) [Y d_p³]
  double h_first = 0.0, h_last = 0.0;
};

// `steps` steps of size dt; γ recorded every step; H_app checked every step if asked.
CreepRun run_creep(Integrator& integ, double dt, int steps, bool check_h) {
  omp_set_num_threads(1);
  const OverdampedParams params = creep_params();
  OverdampedSystem sys(ContactModel::octahedra(), params, kSkin);
  State x = packing();
  const Cell start = x.cell;
  const double omega0 = start.volume();
  CreepRun out;
  const RateFunction f = [&](const State& s, StateRates& r) {
    ++out.evaluations;
    sys(s, r);
  };
  auto h_app = [&](const State& s) { return applied_enthalpy(sys.evaluate(s).energy, s.cell, start, params); };
  double h_prev = check_h ? h_app(x) : 0.0;
  Matrix3d e_prev = cell_strain(x.cell, start).E;
  out.h_first = h_prev;
  out.gamma.push_back(0.0);
  const std::clock_t c0 = std::clock();
  for (int n = 1; n <= steps; ++n) {
    integ.step(x, dt, f);
    const CellStrain cs = cell_strain(x.cell, start);
    out.gamma.push_back(cs.gamma);
    if (check_h) {
      const double h = h_app(x);
      // docs/model.md §5.1: H_app(n+1) − H_app(n) ≤ 1e−12 |H_app| + Ω_0 σ_ext ‖ΔE‖.
      const double bound = 1e-12 * std::abs(h) + omega0 * kSigmaExt * (cs.E - e_prev).norm();
      out.worst_h_excess = std::max(out.worst_h_excess, (h - h_prev) - bound);
      if (h - h_prev > bound) ++out.h_violations;
      h_prev = h;
      out.h_last = h;
    }
    e_prev = cs.E;
  }
  out.cpu_seconds = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
  out.time = x.time;
  return out;
}

const CreepRun& heun_reference() {
  static const CreepRun r = [] {
    HeunIntegrator heun;
    return run_creep(heun, heun_default_dt(), kHeunSteps, false);
  }();
  return r;
}

// Largest |rate eigenvalue| of the creep dynamics at the start state, by power iteration on the
// finite-difference Jacobian in the tangent space (Δs, θ, Δg) of X_0: v ← J v / ‖J v‖, J v ≈ (F(X_0 ⊕ εv) −
// F(X_0))/ε, λ ≈ ‖J v‖/‖v‖. The dynamics is a gradient flow, so J has real eigenvalues ≤ 0 (up to the
// σ_ext terms) and the dominant one is −λ_max.
double estimate_lambda_max(int iterations) {
  const OverdampedParams params = creep_params();
  OverdampedSystem sys(ContactModel::octahedra(), params, kSkin);
  const State& x0 = packing();
  const std::size_t n = x0.size();
  StateRates f0, f1;
  sys(x0, f0);
  std::mt19937_64 rng(17);
  std::normal_distribution<double> g;
  StateIncrement v;
  v.ds.resize(n);
  v.theta.resize(n);
  // Lattice increments scaled by 1/L so that every block is in d_p (or rad) units.
  const double inv_l = 1.0 / std::cbrt(x0.cell.volume());
  for (std::size_t i = 0; i < n; ++i) {
    v.ds[i] = inv_l * creepkit::test::draw_vector3(g, rng);
    v.theta[i] = creepkit::test::draw_vector3(g, rng);
  }
  v.dg.setZero();
  auto norm = [&](const StateIncrement& d) {
    double s2 = d.dg.squaredNorm();
    for (std::size_t i = 0; i < n; ++i) s2 += (d.ds[i] / inv_l).squaredNorm() + d.theta[i].squaredNorm();
    return std::sqrt(s2);
  };
  double lambda = 0.0;
  State y;
  for (int it = 0; it < iterations; ++it) {
    const double nv = norm(v);
    const double eps = 1e-7 / nv;
    StateIncrement d = v;
    for (std::size_t i = 0; i < n; ++i) {
      d.ds[i] *= eps;
      d.theta[i] *= eps;
    }
    d.dg *= eps;
    apply_increment(x0, d, 0.0, y);
    sys(y, f1);
    StateIncrement jv;
    jv.ds.resize(n);
    jv.theta.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      jv.ds[i] = (f1.s_dot[i] - f0.s_dot[i]) / eps;
      jv.theta[i] = (f1.omega[i] - f0.omega[i]) / eps;
    }
    jv.dg = (f1.g_dot - f0.g_dot) / eps;
    lambda = norm(jv) / nv;
    v = jv;
  }
  return lambda;
}

}  // namespace

TEST(RkcCreep, StartPackingIsJammedAtTheTargetPressure) {
  const Packing& p = packing_and_report();
  EXPECT_EQ(p.state.size(), 64u);
  EXPECT_TRUE(p.state.cell.is_symmetric_gauge(1e-12));
  const ContactModel m = ContactModel::octahedra();
  const Evaluation ev = evaluate_configuration(p.state, m);
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) EXPECT_NEAR(ev.sigma_int(a, b), a == b ? kP : 0.0, 1e-5 * kP) << a << b;
  const double phi = 64 * m.shapes[0].volume() / p.state.cell.volume();
  std::printf("[rkc-creep] start packing: phi = %.4f, Z = %.3f\n", phi, ev.contacts_per_grain());
  EXPECT_GT(phi, 0.6);
}

TEST(RkcCreep, LargestRateEigenvalueIsBelowTheFaceFaceChainEstimate) {
  const double lambda = estimate_lambda_max(300);
  std::printf("[rkc-creep] lambda_max (power iteration, 300 its) = %.4f /t_0; 4 k_ref/D_g = %.4f /t_0\n", lambda,
              4 * 0.48714);
  EXPECT_GT(lambda, 0.2);
  EXPECT_LT(lambda, 4 * 0.48714 * 1.05);  // docs/model.md §5.3: λ_max ≈ 4 k_ref/D_g ≈ 1.95/t_0 (Mode B)
}

// One test for the five step multiples, so that one process computes the Heun reference once (ctest runs
// every test in its own process; as five parameterised tests the reference was computed five times).
static void expect_rkc_agrees_with_heun(int k) {
  SCOPED_TRACE("k = " + std::to_string(k));
  const double dt_heun = heun_default_dt();
  const double dt = k * dt_heun;
  const int s = RkcIntegrator::stages_for(dt, 4 * 0.48714, 0.8);  // λ_max from docs/model.md §5.3, 20% margin
  RkcIntegrator rkc(s);
  const CreepRun& ref = heun_reference();
  ASSERT_EQ(kHeunSteps % k, 0);
  const CreepRun run = run_creep(rkc, dt, kHeunSteps / k, true);
  ASSERT_EQ(run.gamma.size(), ref.gamma.size() / k + 1);
  const double gmax = *std::max_element(ref.gamma.begin(), ref.gamma.end());
  ASSERT_GT(gmax, 0.0);
  double worst = 0.0;
  for (std::size_t m = 0; m < run.gamma.size(); ++m) {  // RKC step m is Heun step m k (same time)
    const double d = std::abs(run.gamma[m] - ref.gamma[m * k]);
    worst = std::max(worst, d);
    EXPECT_LE(d, 0.01 * gmax) << "RKC step " << m << ", t = " << m * dt;
  }
  EXPECT_NEAR(run.time, ref.time, 1e-9 * ref.time);
  EXPECT_EQ(run.h_violations, 0) << "worst excess " << run.worst_h_excess;
  EXPECT_LT(run.h_last, run.h_first);
  const double evals_per_t_heun = static_cast<double>(ref.evaluations) / ref.time;
  const double evals_per_t_rkc = static_cast<double>(run.evaluations) / run.time;
  std::printf(
      "[rkc-creep] k = %d: %s, dt = %.4f t_0, T = %.1f t_0, max gamma = %.4e, max |dgamma| = %.3e (%.3f%% of max); "
      "evals/t_0: heun %.4f, rkc %.4f (x%.2f fewer); cpu: heun %.2f s, rkc %.2f s (incl. one H_app evaluation per "
      "step); worst dH_app - bound = %.3e\n",
      k, rkc.name().c_str(), dt, run.time, gmax, worst, 100 * worst / gmax, evals_per_t_heun, evals_per_t_rkc,
      evals_per_t_heun / evals_per_t_rkc, ref.cpu_seconds, run.cpu_seconds, run.worst_h_excess);
}

TEST(RkcCreepStep, GammaAgreesWithHeunAtStepMultiples10To600WithinOnePercentOfMaxGamma) {
  for (int k : {10, 30, 100, 300, 600}) expect_rkc_agrees_with_heun(k);
}
