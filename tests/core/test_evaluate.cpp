// Whole-configuration evaluation (docs/model.md §2.5, §3.1–3.2) against independent answers: finite
// differences of the total energy, an all-pairs loop written here, conservation laws, thread counts.
#include "creepkit/core/contact/evaluate.hpp"
#include "creepkit/core/orientation.hpp"
#include "creepkit/core/random_packing.hpp"
#include "support/models.hpp"
#include "support/random_draws.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <omp.h>

#include <Eigen/Dense>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

using namespace creepkit::core;
using Eigen::Matrix3d;
using Eigen::Vector3d;
using ::testing::HasSubstr;

namespace {

// A small dense packing (N = 64, φ = 0.55, relaxed; generated once), optionally in a general
// non-symmetric cell h = F0 h_cubic at fixed s, q.
State small_packing(bool general_cell) {
  static const State base = [] {
    RandomPackingParams p;
    p.n = 64;
    p.packing_fraction = 0.55;
    p.seed = 5;
    p.relaxation_steps = 100;
    return make_random_packing(p, creepkit::test::octahedra());
  }();
  State st = base;
  if (general_cell) {
    Matrix3d F0;
    F0 << 1.02, 0.03, -0.015,  //
        -0.01, 0.985, 0.025,   //
        0.02, -0.02, 1.01;
    st.cell = Cell::from_h(F0 * st.cell.h());
  }
  return st;
}

double energy_of(const State& st) { return evaluate_configuration(st, creepkit::test::octahedra()).energy; }

// Energy with the cell replaced (s and q fixed).
double energy_with_cell(const State& st, const Cell& c) {
  State t = st;
  t.cell = c;
  return energy_of(t);
}

// The evaluation on a half list must equal a plain all-pairs loop, gathered in ascending j
// (F_{j←i} = −F_{i←j}, M_{j←i} from the kernel): written here independently of the library's gather.
struct BruteForce {
  std::vector<Vector3d> force, moment;
  double energy = 0.0;
  Matrix3d virial = Matrix3d::Zero();  // Σ F_{i←j} ⊗ (−d_ij)
  int contacts = 0;
};

BruteForce brute_force(const State& st, const ContactModel& m) {
  const std::size_t n = st.size();
  std::vector<GrainGeometry> g(n);
  for (std::size_t i = 0; i < n; ++i) g[i] = make_grain_geometry(m.shapes[0], st.q[i]);
  // pair results for every i < j
  std::vector<std::vector<PairResult>> res(n, std::vector<PairResult>(n));
  std::vector<std::vector<Vector3d>> dd(n, std::vector<Vector3d>(n, Vector3d::Zero()));
  BruteForce b;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      Vector3d ds = st.s[j] - st.s[i];
      for (int k = 0; k < 3; ++k) ds(k) -= std::round(ds(k));
      const Vector3d d = st.cell.h() * ds;
      dd[i][j] = d;
      res[i][j] = evaluate_pair(g[i], g[j], d, m.law, false);
      if (res[i][j].volume > 0.0) {
        b.energy += res[i][j].energy;
        b.virial -= res[i][j].force_i * d.transpose();
        ++b.contacts;
      }
    }
  b.force.assign(n, Vector3d::Zero());
  b.moment.assign(n, Vector3d::Zero());
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j) {
      if (j == i) continue;
      const PairResult& r = j > i ? res[i][j] : res[j][i];
      if (!(r.volume > 0.0)) continue;
      if (j > i) {
        b.force[i] += r.force_i;
        b.moment[i] += r.moment_i;
      } else {
        b.force[i] -= r.force_i;
        b.moment[i] += r.moment_j;
      }
    }
  return b;
}

double max_norm(const std::vector<Vector3d>& v) {
  double m = 0.0;
  for (const auto& x : v) m = std::max(m, x.norm());
  return m;
}

std::vector<std::size_t> grains_with_contacts(const Evaluation& ev, std::size_t k) {
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < ev.force.size() && out.size() < k; i += 3)
    if (ev.contact_count[i] > 0) out.push_back(i);
  return out;
}

}  // namespace

TEST(EvaluateConfiguration, PackingIsDenseWithContactsOfSeveralTypes) {
  const State st = small_packing(false);
  const Evaluation ev = evaluate_configuration(st, creepkit::test::octahedra());
  ASSERT_TRUE(ev.ok());
  EXPECT_GT(ev.contacts_per_grain(), 4.0);
  EXPECT_GT(ev.energy, 0.0);
  EXPECT_GT(ev.pressure, 0.0);  // compressive-positive: a packing of repelling grains pushes outwards
  std::int64_t sum = 0, kinds = 0;
  for (std::int64_t c : ev.contact_type_counts) {
    sum += c;
    kinds += c > 0;
  }
  EXPECT_EQ(sum, ev.n_contacts);
  EXPECT_GE(kinds, 3);
  EXPECT_EQ(ev.contact_type_counts[0], 0);  // every contact classified
  ASSERT_EQ(static_cast<std::int64_t>(ev.contacts.size()), ev.n_contacts);
  double vmax = 0.0;
  for (std::size_t k = 0; k < ev.contacts.size(); ++k) {
    const ContactRecord& c = ev.contacts[k];
    EXPECT_LT(c.i, c.j);
    if (k > 0) {
      const ContactRecord& p = ev.contacts[k - 1];
      EXPECT_TRUE(p.i < c.i || (p.i == c.i && p.j < c.j));
    }
    EXPECT_GT(c.volume, 0.0);
    EXPECT_NEAR(c.energy, c.volume * c.volume / (2.0 * creepkit::test::octahedra().law.normalising_volume), 1e-15);
    vmax = std::max(vmax, c.volume);
  }
  EXPECT_EQ(vmax, ev.max_overlap_volume);
}

TEST(EvaluateConfiguration, LatticeForceIsMinusEnergyGradientInLatticeCoordinates) {
  const State st = small_packing(true);
  const Evaluation ev = evaluate_configuration(st, creepkit::test::octahedra());
  const double fscale = max_norm(ev.force);
  ASSERT_GT(fscale, 0.0);
  const double eps = 1e-7;  // in lattice units (L ≈ 4.7 d_p)
  for (std::size_t i : grains_with_contacts(ev, 6)) {
    for (int k = 0; k < 3; ++k) {
      State p = st, m = st;
      p.s[i](k) += eps;
      m.s[i](k) -= eps;
      p.s[i] = Cell::wrap(p.s[i]);
      m.s[i] = Cell::wrap(m.s[i]);
      const double fd = -(energy_of(p) - energy_of(m)) / (2.0 * eps);
      EXPECT_NEAR(fd, ev.lattice_force[i](k), 1e-7 * fscale * st.cell.h().norm()) << "grain " << i << " axis " << k;
    }
    EXPECT_LT((ev.lattice_force[i] - st.cell.h().transpose() * ev.force[i]).norm(), 1e-14 * fscale * 10.0);
  }
}

TEST(EvaluateConfiguration, MomentIsMinusEnergyGradientInRotationVector) {
  const State st = small_packing(false);
  const Evaluation ev = evaluate_configuration(st, creepkit::test::octahedra());
  const double mscale = max_norm(ev.moment);
  ASSERT_GT(mscale, 0.0);
  const double eps = 1e-6;  // [rad]
  for (std::size_t i : grains_with_contacts(ev, 6)) {
    for (int k = 0; k < 3; ++k) {
      State p = st, m = st;
      p.q[i] = apply_rotation_increment(st.q[i], eps * Vector3d::Unit(k));
      m.q[i] = apply_rotation_increment(st.q[i], -eps * Vector3d::Unit(k));
      const double fd = -(energy_of(p) - energy_of(m)) / (2.0 * eps);
      EXPECT_NEAR(fd, ev.moment[i](k), 1e-7 * mscale) << "grain " << i << " axis " << k;
    }
  }
}

TEST(EvaluateConfiguration, VirialIsMinusEnergyDerivativeUnderAffineStrainOfGeneralCell) {
  const State st = small_packing(true);  // non-symmetric h
  ASSERT_FALSE(st.cell.is_symmetric_gauge(1e-6));
  const Evaluation ev = evaluate_configuration(st, creepkit::test::octahedra());
  const double omega = st.cell.volume();
  const double scale = omega * ev.sigma_c.cwiseAbs().maxCoeff();
  ASSERT_GT(scale, 0.0);
  const double eps = 1e-7;
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) {
      Matrix3d E = Matrix3d::Zero();
      E(a, b) = eps;
      const double up = energy_with_cell(st, Cell::from_h((Matrix3d::Identity() + E) * st.cell.h()));
      const double dn = energy_with_cell(st, Cell::from_h((Matrix3d::Identity() - E) * st.cell.h()));
      const double fd = -(up - dn) / (2.0 * eps);
      EXPECT_NEAR(fd, omega * ev.sigma_c(a, b), 1e-7 * scale) << "component " << a << b;
    }
  // σ_int = sym(σ_c), σ̃_int = Ω h⁻¹ σ_int h⁻ᵀ.
  EXPECT_LT((ev.sigma_int - 0.5 * (ev.sigma_c + ev.sigma_c.transpose())).norm(), 1e-15 * scale);
  const Matrix3d hi = st.cell.h_inv();
  EXPECT_LT((ev.sigma_int_lattice - omega * hi * ev.sigma_int * hi.transpose()).norm(),
            1e-13 * ev.sigma_int_lattice.norm());
  EXPECT_NEAR(ev.pressure, ev.sigma_int.trace() / 3.0, 1e-18);
}

TEST(EvaluateConfiguration, LatticeStressIsMinusTwiceMetricGradientWithNetMomentTerm) {
  State st = small_packing(true);
  st.cell = st.cell.symmetric_gauge();  // h = sqrtm(g): U depends on g (and on the gauge only via spin)
  const Evaluation ev = evaluate_configuration(st, creepkit::test::octahedra());
  const double omega = st.cell.volume();
  const Matrix3d g = st.cell.metric();
  const Matrix3d hi = st.cell.h_inv();
  const Matrix3d A = 0.5 * (ev.sigma_c - ev.sigma_c.transpose());
  ASSERT_GT(A.norm(), 1e-3 * ev.sigma_c.norm()) << "configuration too close to equilibrium to test the moment term";
  const double scale = ev.sigma_int_lattice.cwiseAbs().maxCoeff();
  const double delta = 1e-6;  // [d_p²]
  double worst_without = 0.0;
  for (int a = 0; a < 3; ++a)
    for (int b = a; b < 3; ++b) {
      Matrix3d dg = Matrix3d::Zero();
      dg(a, b) += delta;
      if (a != b) dg(b, a) += delta;  // symmetric perturbation of g_ab and g_ba together
      const double up = energy_with_cell(st, Cell::from_metric(g + dg));
      const double dn = energy_with_cell(st, Cell::from_metric(g - dg));
      const double dU = (up - dn) / 2.0;  // first-order change for +dg
      const Matrix3d dh = hdot_from_gdot(st.cell, dg);
      // Full first-order form: dU = −Ω tr(σ_cᵀ dh h⁻¹) = −½ σ̃_int : dg − Ω tr(Aᵀ dh h⁻¹).
      const double sym_part = -0.5 * (ev.sigma_int_lattice.cwiseProduct(dg)).sum();
      const double moment_part = -omega * (A.transpose() * dh * hi).trace();
      EXPECT_NEAR(dU, sym_part + moment_part, 1e-6 * scale * delta) << "component " << a << b;
      EXPECT_NEAR(dU, -omega * (ev.sigma_c.transpose() * dh * hi).trace(), 1e-6 * scale * delta);
      // The symmetric gradient: ΔU = (∂U/∂g)_aa δ on the diagonal and 2 (∂U/∂g)_ab δ off it,
      // with ∂U/∂g = −σ̃_int/2 up to the moment term.
      const double mult = a == b ? 1.0 : 2.0;
      worst_without = std::max(worst_without, std::abs(dU - mult * (-0.5 * ev.sigma_int_lattice(a, b)) * delta));
      EXPECT_NEAR(dU - moment_part, mult * (-0.5 * ev.sigma_int_lattice(a, b)) * delta, 1e-6 * scale * delta);
    }
  // Without the moment term the identity fails measurably away from equilibrium.
  EXPECT_GT(worst_without, 1e-4 * scale * delta);
}

TEST(EvaluateConfiguration, AntisymmetricVirialEqualsNetMomentAndPairsConserveAngularMomentum) {
  const State st = small_packing(true);
  const Evaluation ev = evaluate_configuration(st, creepkit::test::octahedra());
  const double omega = st.cell.volume();
  const Matrix3d A = 0.5 * (ev.sigma_c - ev.sigma_c.transpose());
  const Vector3d a = -ev.net_moment / (2.0 * omega);
  Matrix3d ax;
  ax << 0.0, -a(2), a(1),  //
      a(2), 0.0, -a(0),    //
      -a(1), a(0), 0.0;    // A x = a × x
  EXPECT_LT((A - ax).norm(), 1e-12 * ev.sigma_c.norm());
  // Per contact: (r_i − r_j) × F_{i←j} + M_{i←j} + M_{j←i} = 0, and the sum over the moments.
  Vector3d sum_m = Vector3d::Zero();
  for (const auto& m : ev.moment) sum_m += m;
  EXPECT_LT((sum_m - ev.net_moment).norm(), 1e-14 * (1.0 + max_norm(ev.moment)) * 64);
  double torque_scale = 0.0;
  for (const ContactRecord& c : ev.contacts) torque_scale = std::max(torque_scale, c.moment_i.norm() + c.d.norm() * c.force.norm());
  for (const ContactRecord& c : ev.contacts)
    EXPECT_LT(((-c.d).cross(c.force) + c.moment_i + c.moment_j).norm(), 1e-9 * torque_scale);
}

TEST(EvaluateConfiguration, NewtonsThirdLawHoldsToRoundOff) {
  const State st = small_packing(true);
  const Evaluation ev = evaluate_configuration(st, creepkit::test::octahedra());
  double sum_abs = 0.0;
  for (const auto& f : ev.force) sum_abs += f.norm();
  ASSERT_GT(sum_abs, 0.0);
  EXPECT_LT(ev.net_force.norm(), 1e-14 * sum_abs);
  for (const ContactRecord& c : ev.contacts) {
    // repulsive: the force on i points away from j
    EXPECT_LT(c.force.dot(c.d), 0.0) << "contact " << c.i << "-" << c.j;
  }
}

TEST(EvaluateConfiguration, VerletListForcesEqualAllPairsBitwise) {
  const State st0 = small_packing(true);
  const BruteForce b0 = brute_force(st0, creepkit::test::octahedra());
  for (double skin : {0.0, 0.1, 0.3}) {
    VerletList nl(creepkit::test::octahedra().interaction_range(), skin);
    nl.build(st0.cell, st0.s);
    EvaluationOptions opt;
    opt.check_neighbor_list = skin > 0.0;
    const Evaluation ev = evaluate_configuration(st0, creepkit::test::octahedra(), nl, opt);
    ASSERT_EQ(ev.n_contacts, b0.contacts);
    for (std::size_t i = 0; i < st0.size(); ++i) {
      for (int k = 0; k < 3; ++k) {
        EXPECT_EQ(ev.force[i](k), b0.force[i](k)) << "grain " << i << " skin " << skin;
        EXPECT_EQ(ev.moment[i](k), b0.moment[i](k)) << "grain " << i << " skin " << skin;
      }
    }
    EXPECT_NEAR(ev.energy, b0.energy, 1e-14 * b0.energy);
    EXPECT_LT((ev.sigma_c * st0.cell.volume() - b0.virial).norm(), 1e-13 * b0.virial.norm());
  }
  // After moving grains within the allowed drift (no rebuild), the old list still gives the exact answer.
  VerletList nl(creepkit::test::octahedra().interaction_range(), 0.3);
  nl.build(st0.cell, st0.s);
  State st = st0;
  std::mt19937_64 rng(3);
  std::normal_distribution<double> gauss(0.0, 0.04);
  for (std::size_t i = 0; i < st.size(); ++i) {
    const Eigen::Vector3d du = creepkit::test::draw_vector3(gauss, rng);
    const Vector3d dd = du.norm() > 0.12 ? Vector3d(du * (0.12 / du.norm())) : du;
    st.s[i] = Cell::wrap(st.s[i] + st.cell.h_inv() * dd);
    st.q[i] = apply_rotation_increment(st.q[i], creepkit::test::draw_vector3(gauss, rng));
  }
  ASSERT_FALSE(nl.needs_rebuild(st.cell, st.s));
  const Evaluation ev = evaluate_configuration(st, creepkit::test::octahedra(), nl);
  const BruteForce b = brute_force(st, creepkit::test::octahedra());
  ASSERT_EQ(ev.n_contacts, b.contacts);
  for (std::size_t i = 0; i < st.size(); ++i) {
    EXPECT_TRUE(ev.force[i] == b.force[i]) << "grain " << i;
    EXPECT_TRUE(ev.moment[i] == b.moment[i]) << "grain " << i;
  }
}

namespace thread_count_test {
// N above the parallel threshold; unrelaxed random grains at φ = 0.4 overlap plenty.
State overlapping_random_grains(std::uint64_t seed) {
  RandomPackingParams p;
  p.n = 2048;
  p.packing_fraction = 0.4;
  p.seed = seed;
  p.relaxation_steps = 0;
  return make_random_packing(p, creepkit::test::octahedra());
}
}  // namespace thread_count_test

TEST(EvaluateConfiguration, ResultsBitwiseIndependentOfThreadCount) {
  const State st = thread_count_test::overlapping_random_grains(21);
  VerletList nl(creepkit::test::octahedra().interaction_range(), 0.3);
  nl.build(st.cell, st.s);
  const int saved = omp_get_max_threads();
  std::vector<Evaluation> ev;
  for (int t : {1, 2, 4}) {
    omp_set_num_threads(t);
    ev.push_back(evaluate_configuration(st, creepkit::test::octahedra(), nl));
  }
  omp_set_num_threads(saved);
  ASSERT_GT(ev[0].n_contacts, 1000);
  for (int k = 1; k < 3; ++k) {
    EXPECT_TRUE(ev[k].force == ev[0].force);
    EXPECT_TRUE(ev[k].lattice_force == ev[0].lattice_force);
    EXPECT_TRUE(ev[k].moment == ev[0].moment);
    EXPECT_EQ(ev[k].energy, ev[0].energy);
    EXPECT_TRUE(ev[k].sigma_c == ev[0].sigma_c);
    EXPECT_TRUE(ev[k].sigma_int_lattice == ev[0].sigma_int_lattice);
    EXPECT_TRUE(ev[k].net_moment == ev[0].net_moment);
    EXPECT_EQ(ev[k].n_contacts, ev[0].n_contacts);
    EXPECT_EQ(ev[k].contact_type_counts, ev[0].contact_type_counts);
    ASSERT_EQ(ev[k].contacts.size(), ev[0].contacts.size());
    for (std::size_t c = 0; c < ev[0].contacts.size(); ++c) {
      EXPECT_EQ(ev[k].contacts[c].i, ev[0].contacts[c].i);
      EXPECT_EQ(ev[k].contacts[c].j, ev[0].contacts[c].j);
      EXPECT_EQ(ev[k].contacts[c].volume, ev[0].contacts[c].volume);
    }
  }
}

// Without the contact list (the dynamics' options) one thread sums each pair straight into both grains and
// more threads gather from per-pair slots: the same order of additions, so the same bits.
TEST(EvaluateConfiguration, ForcesWithoutContactListBitwiseIndependentOfThreadCount) {
  const State st = thread_count_test::overlapping_random_grains(22);
  VerletList nl(creepkit::test::octahedra().interaction_range(), 0.3);
  nl.build(st.cell, st.s);
  EvaluationOptions lean;
  lean.collect_contacts = false;
  lean.classify_contacts = false;
  const int saved = omp_get_max_threads();
  std::vector<Evaluation> ev;
  for (int t : {1, 2, 4}) {
    omp_set_num_threads(t);
    ev.push_back(evaluate_configuration(st, creepkit::test::octahedra(), nl, lean));
  }
  omp_set_num_threads(1);
  const Evaluation full = evaluate_configuration(st, creepkit::test::octahedra(), nl);  // slots and gather
  omp_set_num_threads(saved);
  ASSERT_GT(ev[0].n_contacts, 1000);
  EXPECT_TRUE(ev[0].contacts.empty());
  ev.push_back(full);
  for (std::size_t k = 1; k < ev.size(); ++k) {
    EXPECT_TRUE(ev[k].force == ev[0].force) << k;
    EXPECT_TRUE(ev[k].lattice_force == ev[0].lattice_force) << k;
    EXPECT_TRUE(ev[k].moment == ev[0].moment) << k;
    EXPECT_TRUE(ev[k].contact_count == ev[0].contact_count) << k;
    EXPECT_TRUE(ev[k].grain_flags == ev[0].grain_flags) << k;
    EXPECT_EQ(ev[k].energy, ev[0].energy) << k;
    EXPECT_TRUE(ev[k].sigma_c == ev[0].sigma_c) << k;
    EXPECT_TRUE(ev[k].net_force == ev[0].net_force) << k;
    EXPECT_TRUE(ev[k].net_moment == ev[0].net_moment) << k;
    EXPECT_EQ(ev[k].n_contacts, ev[0].n_contacts) << k;
  }
}

TEST(EvaluateConfiguration, NonFiniteResultsAreFlaggedPerGrainNotThrown) {
  const State st = small_packing(false);
  ContactModel m = ContactModel::octahedra();
  m.law.modulus = 1e308;
  m.law.normalising_volume = 1e-10;  // p_c = Y V / V_p overflows to inf for every contact
  Evaluation ev;
  ASSERT_NO_THROW(ev = evaluate_configuration(st, m));
  std::int64_t touching = 0;
  for (std::size_t i = 0; i < st.size(); ++i) {
    const bool has = ev.contact_count[i] > 0;
    touching += has;
    EXPECT_EQ((ev.grain_flags[i] & kGrainNonFinite) != 0, has) << "grain " << i;
  }
  EXPECT_GT(touching, 0);
  EXPECT_EQ(ev.n_flagged_grains, touching);
  EXPECT_FALSE(ev.ok());
}

TEST(EvaluateConfiguration, RejectsStaleOrMismatchedVerletList) {
  State st = small_packing(false);
  VerletList nl(creepkit::test::octahedra().interaction_range(), 0.2);
  nl.build(st.cell, st.s);
  st.s[0] = Cell::wrap(st.s[0] + st.cell.h_inv() * Vector3d(0.15, 0.0, 0.0));  // > skin/2
  try {
    (void)evaluate_configuration(st, creepkit::test::octahedra(), nl);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("stale"));
  }
  VerletList short_range(1.0, 0.2);
  short_range.build(st.cell, st.s);
  EXPECT_THROW((void)evaluate_configuration(st, creepkit::test::octahedra(), short_range), std::invalid_argument);
  State fewer = st;
  fewer.s.pop_back();
  fewer.s_unwrapped.pop_back();
  fewer.q.pop_back();
  nl.build(st.cell, st.s);
  EXPECT_THROW((void)evaluate_configuration(fewer, creepkit::test::octahedra(), nl), std::invalid_argument);
}
