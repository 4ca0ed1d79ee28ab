#include "creepkit/analysis/affine_fit.hpp"
#include "creepkit/analysis/neighborhoods.hpp"
#include "creepkit/core/strain.hpp"

#include "analysis_test_support.hpp"
#include "support/random_draws.hpp"

#include <Eigen/Dense>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>

namespace creepkit::analysis {
namespace {

using test::triclinic_cell;
using test::uniform_lattice_points;

Eigen::Matrix3d some_affine_map() {
  Eigen::Matrix3d A;
  A << 1.013, 0.021, -0.007,  //
      -0.004, 0.991, 0.016,   //
      0.009, -0.012, 1.004;
  return A;
}

// Pair vectors of the definition (docs/model.md §7.1), computed independently of the library.
struct PairVectors {
  std::vector<Eigen::Vector3d> da, db;
};
PairVectors pair_vectors(const Neighborhoods& nl, std::size_t i, const core::Cell& ca,
                         const std::vector<Eigen::Vector3d>& sa, const core::Cell& cb,
                         const std::vector<Eigen::Vector3d>& sb) {
  PairVectors pv;
  for (const std::int32_t j : nl.row(i)) {
    const Eigen::Vector3d ds = sa[static_cast<std::size_t>(j)] - sa[i];
    const Eigen::Vector3d n = core::Cell::image_shift(ds);
    pv.da.push_back(ca.h() * (ds - n));
    pv.db.push_back(cb.h() * (sb[static_cast<std::size_t>(j)] - sb[i] - n));
  }
  return pv;
}

TEST(AffineFit, HomogeneousMapOfPointsAndCellIsRecoveredExactly) {
  const core::Cell ca = triclinic_cell(6.0);
  const Eigen::Matrix3d A = some_affine_map();
  const core::Cell cb = core::Cell::from_h(A * ca.h());
  const auto sa = uniform_lattice_points(300, 11);
  const Neighborhoods nl = neighbors_within(ca, sa, 1.6);
  const AffineFitResult r = fit_affine(nl, ca, sa, cb, sa);  // lattice coordinates move with the cell
  const Eigen::Matrix3d E = 0.5 * (A.transpose() * A - Eigen::Matrix3d::Identity());
  const core::StrainInvariants inv = core::strain_invariants(E);
  int checked = 0;
  for (std::size_t i = 0; i < sa.size(); ++i) {
    if (!r.valid[i]) continue;
    ++checked;
    EXPECT_LT((r.affine_map[i] - A).cwiseAbs().maxCoeff(), 1e-12) << "grain " << i;
    EXPECT_LT(r.D2[i], 1e-24);
    EXPECT_LT((r.strain[i] - E).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_NEAR(r.eps_xx[i], E(0, 0), 1e-12);
    EXPECT_NEAR(r.gamma[i], inv.gamma, 1e-12);
    EXPECT_EQ(r.n_neighbors[i], nl.count(i));
  }
  EXPECT_GT(checked, 250);
}

TEST(AffineFit, PairsCrossingTheBoundaryKeepTheirImageFixedAtTa) {
  // Small cell, strong shear: at t_b many pairs are closer to another image, and arbitrary integer
  // offsets are added to the unwrapped coordinates (grains that crossed the boundary several times).
  const core::Cell ca = core::Cell::from_h(4.2 * Eigen::Matrix3d::Identity());
  Eigen::Matrix3d A = Eigen::Matrix3d::Identity();
  A(0, 1) = 0.55;
  A(2, 0) = -0.3;
  const core::Cell cb = core::Cell::from_h(A * ca.h());
  auto sa = uniform_lattice_points(120, 5);
  std::mt19937_64 rng(3);
  std::uniform_int_distribution<int> k(-3, 3);
  auto sb = sa;
  for (std::size_t i = 0; i < sa.size(); ++i) {
    const Eigen::Vector3d off = creepkit::test::draw_vector3(k, rng);
    sa[i] += off;
    sb[i] += off;
  }
  const Neighborhoods nl = neighbors_within(ca, sa, 2.0);
  int crossing = 0, changed_image = 0;
  for (std::size_t i = 0; i < sa.size(); ++i)
    for (const std::int32_t j : nl.row(i)) {
      const Eigen::Vector3d ds = sa[static_cast<std::size_t>(j)] - sa[i];
      const Eigen::Vector3d dsw = ds - core::Cell::image_shift(ds);
      const Eigen::Vector3d wi = core::Cell::wrap(sa[i]), wj = core::Cell::wrap(sa[static_cast<std::size_t>(j)]);
      if ((wj - wi - dsw).cwiseAbs().maxCoeff() > 0.5) ++crossing;
      const Eigen::Vector3d dsb = sb[static_cast<std::size_t>(j)] - sb[i] - core::Cell::image_shift(ds);
      const double kept = (cb.h() * dsb).norm();
      double best = kept;
      for (int x = -1; x <= 1; ++x)
        for (int y = -1; y <= 1; ++y)
          for (int z = -1; z <= 1; ++z) best = std::min(best, (cb.h() * (dsb + Eigen::Vector3d(x, y, z))).norm());
      if (best < kept - 1e-9)  // at t_b another image is closer: the minimum image would change identity
        ++changed_image;
    }
  EXPECT_GT(crossing, 50);
  EXPECT_GT(changed_image, 10);
  const AffineFitResult r = fit_affine(nl, ca, sa, cb, sb);
  for (std::size_t i = 0; i < sa.size(); ++i) {
    ASSERT_TRUE(r.valid[i]) << i;
    EXPECT_LT((r.affine_map[i] - A).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT(r.D2[i], 1e-22);
  }
}

TEST(AffineFit, MatchesTheDefinitionOnNonAffineDisplacements) {
  const core::Cell ca = triclinic_cell(7.0);
  const core::Cell cb = core::Cell::from_h(some_affine_map() * ca.h());
  const auto sa = uniform_lattice_points(400, 21);
  std::mt19937_64 rng(8);
  std::normal_distribution<double> nd(0.0, 0.02);
  std::vector<Eigen::Vector3d> sb(sa.size());
  for (std::size_t i = 0; i < sa.size(); ++i)
    sb[i] = sa[i] + cb.h_inv() * creepkit::test::draw_vector3(nd, rng);
  const Neighborhoods nl = neighbors_within(ca, sa, 1.7);
  const AffineFitResult r = fit_affine(nl, ca, sa, cb, sb);
  int checked = 0;
  for (std::size_t i = 0; i < sa.size(); ++i) {
    if (!r.valid[i]) continue;
    const PairVectors pv = pair_vectors(nl, i, ca, sa, cb, sb);
    Eigen::Matrix3d X = Eigen::Matrix3d::Zero(), Y = Eigen::Matrix3d::Zero();
    for (std::size_t k = 0; k < pv.da.size(); ++k) {
      X += pv.db[k] * pv.da[k].transpose();
      Y += pv.da[k] * pv.da[k].transpose();
    }
    const Eigen::Matrix3d F = Y.fullPivLu().solve(X.transpose()).transpose();  // X Y⁻¹ (Y symmetric)
    double d2 = 0.0;
    for (std::size_t k = 0; k < pv.da.size(); ++k) d2 += (pv.db[k] - F * pv.da[k]).squaredNorm();
    EXPECT_LT((r.affine_map[i] - F).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_NEAR(r.D2[i], d2, 1e-12 * d2 + 1e-18);
    EXPECT_NEAR(r.D[i], std::sqrt(d2), 1e-10 * std::sqrt(d2));
    const Eigen::Matrix3d eps = 0.5 * (F.transpose() * F - Eigen::Matrix3d::Identity());
    EXPECT_LT((r.strain[i] - eps).cwiseAbs().maxCoeff(), 1e-12);
    ++checked;
  }
  EXPECT_GT(checked, 300);
}

TEST(AffineFit, ResidualIsTheProjectorOfTheStackedNoise) {
  // docs/d2-noise.md: with d_b = A d_a + η_j − η_i, D²_i = Σ_c n_cᵀ (I − P) n_c, P = Αᵀ(ΑΑᵀ)⁻¹Α.
  const core::Cell ca = triclinic_cell(6.0);
  const Eigen::Matrix3d A = some_affine_map();
  const core::Cell cb = core::Cell::from_h(A * ca.h());
  const auto sa = uniform_lattice_points(200, 31);
  std::mt19937_64 rng(2);
  std::normal_distribution<double> nd(0.0, 1e-3);
  std::vector<Eigen::Vector3d> eta(sa.size()), sb(sa.size());
  for (std::size_t i = 0; i < sa.size(); ++i) {
    eta[i] = creepkit::test::draw_vector3(nd, rng);
    sb[i] = sa[i] + cb.h_inv() * eta[i];
  }
  const Neighborhoods nl = neighbors_within(ca, sa, 1.6);
  const AffineFitResult r = fit_affine(nl, ca, sa, cb, sb);
  for (std::size_t i = 0; i < sa.size(); ++i) {
    if (!r.valid[i]) continue;
    const std::size_t n = static_cast<std::size_t>(nl.count(i));
    Eigen::MatrixXd Al(3, static_cast<Eigen::Index>(n)), N(3, static_cast<Eigen::Index>(n));
    std::size_t k = 0;
    for (const std::int32_t j : nl.row(i)) {
      const Eigen::Vector3d ds = sa[static_cast<std::size_t>(j)] - sa[i];
      Al.col(static_cast<Eigen::Index>(k)) = ca.h() * (ds - core::Cell::image_shift(ds));
      N.col(static_cast<Eigen::Index>(k)) = eta[static_cast<std::size_t>(j)] - eta[i];
      ++k;
    }
    const Eigen::MatrixXd Pm = Al.transpose() * (Al * Al.transpose()).ldlt().solve(Al);
    const Eigen::MatrixXd Q = Eigen::MatrixXd::Identity(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n)) - Pm;
    const double expected = (N * Q * N.transpose()).trace();
    EXPECT_NEAR(r.D2[i], expected, 1e-9 * expected);
  }
}

Neighborhoods star(const std::vector<std::array<std::int32_t, 2>>& pairs, std::size_t n) {
  return neighborhoods_from_pairs(n, pairs);
}

TEST(AffineFit, TooFewAndCoplanarNeighboursAreFlaggedWithNaN) {
  const core::Cell cell = core::Cell::from_h(20.0 * Eigen::Matrix3d::Identity());
  auto lat = [&](double x, double y, double z) { return cell.to_lattice(Eigen::Vector3d(x, y, z)); };
  // grain 0: 2 neighbours; grain 3: 4 coplanar neighbours; grain 8: 3 neighbours nearly coplanar with
  // λ_min/tr Y just below 1e-3; grain 12: the same just above.
  std::vector<Eigen::Vector3d> s = {lat(1, 1, 1), lat(2, 1, 1), lat(1, 2, 1),                                   // 0..2
                                    lat(5, 5, 5), lat(6, 5, 5), lat(5, 6, 5), lat(4, 5, 5), lat(5, 4, 5)};       // 3..7
  // λ(Y) for neighbours (1,0,0), (0,1,0), (0,0,z): {1, 1, z²}, tr = 2 + z².
  const double z_lo = std::sqrt(0.9e-3 * 2.0 / (1.0 - 0.9e-3)), z_hi = std::sqrt(1.1e-3 * 2.0 / (1.0 - 1.1e-3));
  for (const double z : {z_lo, z_hi}) {
    const double c = s.size() == 8 ? 10.0 : 15.0;
    s.push_back(lat(c, c, c));
    s.push_back(lat(c + 1, c, c));
    s.push_back(lat(c, c + 1, c));
    s.push_back(lat(c, c, c + z));
  }
  const Neighborhoods nl = star({{0, 1}, {0, 2}, {3, 4}, {3, 5}, {3, 6}, {3, 7}, {8, 9}, {8, 10}, {8, 11},
                                {12, 13}, {12, 14}, {12, 15}},
                               s.size());
  const AffineFitResult r = fit_affine(nl, cell, s, cell, s);
  EXPECT_FALSE(r.valid[0]);
  EXPECT_FALSE(r.valid[3]);
  EXPECT_FALSE(r.valid[8]);
  EXPECT_TRUE(r.valid[12]);
  EXPECT_EQ(r.n_neighbors[0], 2);
  EXPECT_EQ(r.n_neighbors[3], 4);
  for (const std::size_t i : {0u, 3u, 8u}) {
    EXPECT_TRUE(std::isnan(r.D2[i]));
    EXPECT_TRUE(std::isnan(r.gamma[i]));
    EXPECT_TRUE(std::isnan(r.eps_xx[i]));
    EXPECT_TRUE(r.affine_map[i].array().isNaN().all());
  }
  EXPECT_NEAR(r.D2[12], 0.0, 1e-24);
  // every leaf has a single neighbour: 16 grains, 1 valid.
  EXPECT_EQ(r.n_invalid, 15);
}

TEST(AffineFit, ScalarsWithoutTensorsEqualThoseWithTensors) {
  const core::Cell ca = triclinic_cell(6.0);
  const auto sa = uniform_lattice_points(200, 4);
  auto sb = sa;
  for (std::size_t i = 0; i < sb.size(); ++i) sb[i] += Eigen::Vector3d(1e-3 * std::sin(7.0 * i), 0.0, 2e-3 * std::cos(3.0 * i));
  const Neighborhoods nl = neighbors_within(ca, sa, 1.6);
  const AffineFitResult full = fit_affine(nl, ca, sa, ca, sb);
  AffineFitOptions o;
  o.store_tensors = false;
  const AffineFitResult lean = fit_affine(nl, ca, sa, ca, sb, o);
  EXPECT_TRUE(lean.affine_map.empty());
  EXPECT_TRUE(lean.strain.empty());
  for (std::size_t i = 0; i < sa.size(); ++i) {
    if (!full.valid[i]) continue;
    EXPECT_EQ(lean.D2[i], full.D2[i]);
    EXPECT_EQ(lean.gamma[i], full.gamma[i]);
  }
}

TEST(AffineFit, ResultsAreBitwiseIdenticalOnOneTwoAndFourThreads) {
  const core::Cell ca = triclinic_cell(9.0);
  const auto sa = uniform_lattice_points(1500, 77);
  std::mt19937_64 rng(1);
  std::normal_distribution<double> nd(0.0, 1e-3);
  auto sb = sa;
  for (auto& x : sb) x += creepkit::test::draw_vector3(nd, rng);
  const Neighborhoods nl = neighbors_within(ca, sa, 1.5);
  const int saved = omp_get_max_threads();
  std::vector<AffineFitResult> res;
  for (const int t : {1, 2, 4}) {
    omp_set_num_threads(t);
    res.push_back(fit_affine(nl, ca, sa, ca, sb));
  }
  omp_set_num_threads(saved);
  for (std::size_t k = 1; k < res.size(); ++k) {
    EXPECT_EQ(0, std::memcmp(res[0].D2.data(), res[k].D2.data(), sa.size() * sizeof(double)));
    EXPECT_EQ(0, std::memcmp(res[0].gamma.data(), res[k].gamma.data(), sa.size() * sizeof(double)));
    EXPECT_EQ(0, std::memcmp(res[0].affine_map.data(), res[k].affine_map.data(), sa.size() * sizeof(Eigen::Matrix3d)));
    EXPECT_EQ(res[0].n_invalid, res[k].n_invalid);
  }
}

TEST(AffineFit, RejectsMismatchedSizes) {
  const core::Cell c;
  const Neighborhoods nl = neighborhoods_from_pairs(3, std::vector<std::array<std::int32_t, 2>>{{0, 1}});
  const std::vector<Eigen::Vector3d> s3(3, Eigen::Vector3d::Zero()), s2(2, Eigen::Vector3d::Zero());
  EXPECT_THROW(fit_affine(nl, c, s3, c, s2), std::invalid_argument);
}

}  // namespace
}  // namespace creepkit::analysis
