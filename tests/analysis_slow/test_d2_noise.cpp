// Statistical check of E[D²_i] under Gaussian position noise at t_b (docs/d2-noise.md):
//   E[D²_i] = 3σ² (2 n_i − 3 − sᵀ Y⁻¹ s),   s = Σ_j d_ij(t_a),  Y = Σ_j d_ij(t_a) d_ij(t_a)ᵀ.
#include "creepkit/analysis/affine_fit.hpp"
#include "creepkit/analysis/neighborhoods.hpp"

#include "../analysis/analysis_test_support.hpp"
#include "support/random_draws.hpp"

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace creepkit::analysis {
namespace {

struct GrainGeometry {
  double expected_over_sigma2 = 0.0;  // 3 (2n − 3 − sᵀY⁻¹s)
  double naive_over_sigma2 = 0.0;     // 3 (n − 3): what one gets ignoring the shared noise of grain i
  double shared = 0.0;                // sᵀY⁻¹s / n ∈ [0, 1]
};

TEST(D2Noise, ExpectationMatchesTheDerivationOverManyRealisations) {
  const core::Cell ca = test::triclinic_cell(8.0);
  Eigen::Matrix3d A = Eigen::Matrix3d::Identity();
  A(0, 0) = 0.998;
  A(1, 2) = 0.004;
  const core::Cell cb = core::Cell::from_h(A * ca.h());
  const auto sa = test::hard_core_points(ca, 420, 0.9, 3);
  ASSERT_EQ(sa.size(), 420u);
  const Neighborhoods nl = neighbors_within(ca, sa, 1.55);
  const std::size_t n = sa.size();

  std::vector<GrainGeometry> geo(n);
  std::vector<std::uint8_t> ok(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const std::int64_t m = nl.count(i);
    if (m < 3) continue;
    Eigen::Matrix3d Y = Eigen::Matrix3d::Zero();
    Eigen::Vector3d ssum = Eigen::Vector3d::Zero();
    for (const std::int32_t j : nl.row(i)) {
      const Eigen::Vector3d ds = sa[static_cast<std::size_t>(j)] - sa[i];
      const Eigen::Vector3d d = ca.h() * (ds - core::Cell::image_shift(ds));
      Y += d * d.transpose();
      ssum += d;
    }
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(Y);
    if (!(es.eigenvalues()(0) > 1e-3 * Y.trace())) continue;
    const double q = ssum.dot(Y.ldlt().solve(ssum));
    geo[i] = {3.0 * (2.0 * static_cast<double>(m) - 3.0 - q), 3.0 * (static_cast<double>(m) - 3.0),
              q / static_cast<double>(m)};
    ok[i] = 1;
  }

  const double sigma = 1e-3;
  const int R = 400;
  std::mt19937_64 rng(2026);
  std::normal_distribution<double> nd(0.0, sigma);
  // Pooled ratios per realisation, for all grains and for the grains with a small / large shared term.
  std::vector<double> t_all, t_lo, t_hi, t_naive;
  std::vector<double> sum_d2(n, 0.0);
  std::vector<Eigen::Vector3d> sb(n);
  for (int r = 0; r < R; ++r) {
    for (std::size_t i = 0; i < n; ++i) sb[i] = sa[i] + cb.h_inv() * creepkit::test::draw_vector3(nd, rng);
    AffineFitOptions o;
    o.store_tensors = false;
    const AffineFitResult fit = fit_affine(nl, ca, sa, cb, sb, o);
    double d_all = 0, e_all = 0, d_lo = 0, e_lo = 0, d_hi = 0, e_hi = 0, e_naive = 0;
    for (std::size_t i = 0; i < n; ++i) {
      if (!ok[i]) continue;
      EXPECT_TRUE(fit.valid[i]);
      const double e = geo[i].expected_over_sigma2 * sigma * sigma;
      d_all += fit.D2[i];
      e_all += e;
      e_naive += geo[i].naive_over_sigma2 * sigma * sigma;
      (geo[i].shared < 0.1 ? d_lo : d_hi) += fit.D2[i];
      (geo[i].shared < 0.1 ? e_lo : e_hi) += e;
      sum_d2[i] += fit.D2[i];
    }
    t_all.push_back(d_all / e_all);
    t_lo.push_back(d_lo / e_lo);
    t_hi.push_back(d_hi / e_hi);
    t_naive.push_back(d_all / e_naive);
  }
  auto mean_se = [](const std::vector<double>& x) {
    double m = 0, v = 0;
    for (const double a : x) m += a;
    m /= static_cast<double>(x.size());
    for (const double a : x) v += (a - m) * (a - m);
    v /= static_cast<double>(x.size() - 1);
    return std::pair<double, double>{m, std::sqrt(v / static_cast<double>(x.size()))};
  };
  const auto [m_all, se_all] = mean_se(t_all);
  const auto [m_lo, se_lo] = mean_se(t_lo);
  const auto [m_hi, se_hi] = mean_se(t_hi);
  const auto [m_naive, se_naive] = mean_se(t_naive);
  EXPECT_NEAR(m_all, 1.0, 4.0 * se_all);
  EXPECT_NEAR(m_lo, 1.0, 4.0 * se_lo);
  EXPECT_NEAR(m_hi, 1.0, 4.0 * se_hi);
  // The test has the power to reject the formula without the shared-noise term (3σ²(n − 3)).
  EXPECT_GT(std::abs(m_naive - 1.0), 50.0 * se_naive);
  // Per grain, against the exact sampling error: Var(D²_i) = 6σ⁴ tr((Q Σ')²), Σ' = I + 11ᵀ, Q = I − P.
  int checked = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!ok[i]) continue;
    const Eigen::Index m = static_cast<Eigen::Index>(nl.count(i));
    Eigen::MatrixXd Al(3, m);
    Eigen::Index k = 0;
    for (const std::int32_t j : nl.row(i)) {
      const Eigen::Vector3d ds = sa[static_cast<std::size_t>(j)] - sa[i];
      Al.col(k++) = ca.h() * (ds - core::Cell::image_shift(ds));
    }
    const Eigen::MatrixXd P = Al.transpose() * (Al * Al.transpose()).ldlt().solve(Al);
    const Eigen::MatrixXd Q = Eigen::MatrixXd::Identity(m, m) - P;
    const Eigen::MatrixXd S = Eigen::MatrixXd::Identity(m, m) + Eigen::MatrixXd::Ones(m, m);
    const Eigen::MatrixXd QS = Q * S;
    const double expected = sigma * sigma * QS.trace() * 3.0;
    EXPECT_NEAR(expected, geo[i].expected_over_sigma2 * sigma * sigma, 1e-9 * expected);  // trace form = closed form
    const double var = 6.0 * std::pow(sigma, 4) * (QS * QS).trace();
    EXPECT_NEAR(sum_d2[i] / R, expected, 5.0 * std::sqrt(var / R)) << "grain " << i;
    ++checked;
  }
  EXPECT_GT(checked, 350);
}

}  // namespace
}  // namespace creepkit::analysis
