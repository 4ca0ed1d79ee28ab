// Large-N checks of the configuration evaluation and the neighbour list (Release only, label slow):
// N = 4096 packing against an O(N²) all-pairs loop (bitwise), thread-count independence, finite
// differences, and neighbour-list completeness under deformation against O(N²) brute force.
#include "creepkit/core/contact/evaluate.hpp"
#include "creepkit/core/verlet_list.hpp"
#include "creepkit/core/random_packing.hpp"
#include "support/random_draws.hpp"

#include <gtest/gtest.h>
#include <omp.h>

#include <Eigen/Dense>

#include <cmath>
#include <random>
#include <set>
#include <utility>
#include <vector>

using namespace creepkit::core;
using Eigen::Matrix3d;
using Eigen::Vector3d;

namespace {

const ContactModel& octahedra() {
  static const ContactModel m = ContactModel::octahedra();
  return m;
}

const State& large_packing() {
  static const State st = [] {
    RandomPackingParams p;
    p.n = 4096;
    p.seed = 2024;
    p.relaxation_steps = 80;
    State s = make_random_packing(p, octahedra());
    Matrix3d F0;  // a general, non-symmetric cell
    F0 << 1.01, 0.02, 0.0,  //
        -0.01, 0.99, 0.015,  //
        0.0, 0.01, 1.0;
    s.cell = Cell::from_h(F0 * s.cell.h());
    return s;
  }();
  return st;
}

Vector3d min_image_d(const State& st, std::size_t a, std::size_t b) {
  Vector3d ds = st.s[b] - st.s[a];
  for (int k = 0; k < 3; ++k) ds(k) -= std::round(ds(k));
  return st.cell.h() * ds;
}

}  // namespace

TEST(EvaluateLarge, ForcesEqualAllPairsLoopBitwise) {
  const State& st = large_packing();
  const std::size_t n = st.size();
  std::vector<GrainGeometry> g(n);
  for (std::size_t i = 0; i < n; ++i) g[i] = make_grain_geometry(octahedra().shapes[0], st.q[i]);
  VerletList nl(octahedra().interaction_range(), 0.3);
  nl.build(st.cell, st.s);
  const Evaluation ev = evaluate_configuration(st, octahedra(), nl);
  ASSERT_TRUE(ev.ok());
  const double rr = 4.0 * octahedra().shapes[0].circumradius() * octahedra().shapes[0].circumradius();
  std::int64_t contacts = 0;
  for (std::size_t i = 0; i < n; ++i) {
    Vector3d F = Vector3d::Zero(), M = Vector3d::Zero();
    for (std::size_t j = 0; j < n; ++j) {
      if (j == i) continue;
      const std::size_t a = std::min(i, j), b = std::max(i, j);
      const Vector3d d = min_image_d(st, a, b);
      if (!(d.squaredNorm() < rr)) continue;
      const PairResult r = evaluate_pair(g[a], g[b], d, octahedra().law, false);
      if (!(r.volume > 0.0)) continue;
      if (j > i) {
        F += r.force_i;
        M += r.moment_i;
        ++contacts;
      } else {
        F -= r.force_i;
        M += r.moment_j;
      }
    }
    ASSERT_TRUE(F == ev.force[i]) << "grain " << i;
    ASSERT_TRUE(M == ev.moment[i]) << "grain " << i;
  }
  EXPECT_EQ(contacts, ev.n_contacts);
  EXPECT_GT(ev.contacts_per_grain(), 5.0);
}

TEST(EvaluateLarge, BitwiseIdenticalOnOneTwoAndFourThreads) {
  const State& st = large_packing();
  VerletList nl(octahedra().interaction_range(), 0.3);
  nl.build(st.cell, st.s);
  const int saved = omp_get_max_threads();
  std::vector<Evaluation> ev;
  for (int t : {1, 2, 4}) {
    omp_set_num_threads(t);
    ev.push_back(evaluate_configuration(st, octahedra(), nl));
  }
  omp_set_num_threads(saved);
  for (int k = 1; k < 3; ++k) {
    EXPECT_TRUE(ev[k].force == ev[0].force);
    EXPECT_TRUE(ev[k].moment == ev[0].moment);
    EXPECT_TRUE(ev[k].lattice_force == ev[0].lattice_force);
    EXPECT_EQ(ev[k].energy, ev[0].energy);
    EXPECT_TRUE(ev[k].sigma_c == ev[0].sigma_c);
    EXPECT_TRUE(ev[k].sigma_int_lattice == ev[0].sigma_int_lattice);
    EXPECT_TRUE(ev[k].net_force == ev[0].net_force);
    EXPECT_TRUE(ev[k].net_moment == ev[0].net_moment);
    EXPECT_EQ(ev[k].contact_type_counts, ev[0].contact_type_counts);
    EXPECT_EQ(ev[k].contact_count, ev[0].contact_count);
  }
}

TEST(EvaluateLarge, ForcesAndVirialMatchFiniteDifferences) {
  const State& st = large_packing();
  const Evaluation ev = evaluate_configuration(st, octahedra());
  auto energy = [](const State& s) { return evaluate_configuration(s, octahedra()).energy; };
  double fscale = 0.0;
  for (const auto& f : ev.lattice_force) fscale = std::max(fscale, f.norm());
  int tested = 0;
  for (std::size_t i = 0; i < st.size() && tested < 4; i += 97) {
    if (ev.contact_count[i] == 0) continue;
    ++tested;
    for (int k = 0; k < 3; ++k) {
      const double eps = 2e-8;
      State p = st, m = st;
      p.s[i](k) += eps;
      m.s[i](k) -= eps;
      p.s[i] = Cell::wrap(p.s[i]);
      m.s[i] = Cell::wrap(m.s[i]);
      EXPECT_NEAR(-(energy(p) - energy(m)) / (2 * eps), ev.lattice_force[i](k), 1e-6 * fscale);
    }
  }
  EXPECT_EQ(tested, 4);
  const double omega = st.cell.volume();
  const double scale = omega * ev.sigma_c.cwiseAbs().maxCoeff();
  for (int a = 0; a < 3; ++a) {
    const int b = (a + 1) % 3;
    Matrix3d E = Matrix3d::Zero();
    E(a, b) = 1e-8;
    State p = st, m = st;
    p.cell = Cell::from_h((Matrix3d::Identity() + E) * st.cell.h());
    m.cell = Cell::from_h((Matrix3d::Identity() - E) * st.cell.h());
    EXPECT_NEAR(-(energy(p) - energy(m)) / 2e-8, omega * ev.sigma_c(a, b), 1e-6 * scale);
  }
}

TEST(VerletListLarge, StaysCompleteUnderDeformationAgainstBruteForce) {
  std::mt19937_64 rng(77);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> g(0.0, 1.0);
  const int n = 4096;
  std::vector<Vector3d> s(n);
  for (auto& x : s) x = creepkit::test::draw_vector3(u, rng);
  Matrix3d h;
  h << 18.0, 5.0, -3.0,  //
      0.0, 17.0, 4.0,    //
      0.0, 0.0, 19.0;
  const double r_c = 1.7320508075688772;
  VerletList nl(r_c, 0.3);
  nl.build(Cell::from_h(h), s);
  Matrix3d L;
  L << -0.001, 0.004, 0.0,  //
      0.0, 0.0005, -0.002,  //
      0.001, 0.0, 0.0005;
  for (int step = 0; step < 200; ++step) {
    h = (Matrix3d::Identity() + L) * h;
    const Cell cell = Cell::from_h(h);
    for (auto& x : s) x = Cell::wrap(x + cell.h_inv() * creepkit::test::draw_vector3(g, rng) * 0.008);
    nl.update(cell, s);
    if (step % 25 != 24) continue;
    std::set<std::pair<int, int>> listed;
    for (std::int64_t p = 0; p < nl.n_pairs(); ++p) listed.insert({nl.half_i()[p], nl.half_j()[p]});
    int within = 0;
    for (int i = 0; i < n; ++i)
      for (int j = i + 1; j < n; ++j) {
        Vector3d ds = s[j] - s[i];
        for (int k = 0; k < 3; ++k) ds(k) -= std::round(ds(k));
        if ((cell.h() * ds).norm() < r_c) {
          ++within;
          ASSERT_TRUE(listed.count({i, j})) << "pair " << i << "," << j << " missing at step " << step;
        }
      }
    EXPECT_GT(within, 1000);
  }
  EXPECT_GT(nl.n_builds(), 5u);
}
