#include "creepkit/analysis/correlation_direct.hpp"
#include "creepkit/analysis/correlation_fft.hpp"
#include "creepkit/analysis/correlation_length.hpp"
#include "creepkit/analysis/radial_bins.hpp"

#include "analysis_test_support.hpp"
#include "correlation_test_fields.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <cstring>
#include <numbers>

namespace creepkit::analysis {
namespace {

using ::testing::HasSubstr;

void expect_close_curves(const CorrelationResult& a, const CorrelationResult& ref, double tol, double min_pairs,
                         double r_min = 0.0) {
  ASSERT_EQ(a.C.size(), ref.C.size());
  int compared = 0;
  for (std::size_t k = 0; k < ref.C.size(); ++k) {
    if (ref.pair_count[k] < min_pairs || ref.r[k] < r_min) continue;
    EXPECT_NEAR(a.C[k], ref.C[k], tol) << "bin " << k << " r = " << ref.r[k];
    ++compared;
  }
  EXPECT_GT(compared, static_cast<int>(ref.C.size()) / 2);
}

TEST(RadialBins, WholeBinsBelowRmax) {
  const RadialBins b = make_radial_bins(0.25, 3.0);
  EXPECT_EQ(b.count, 12);
  EXPECT_DOUBLE_EQ(b.centre(0), 0.125);
  EXPECT_EQ(make_radial_bins(0.25, 3.1).count, 12);
  EXPECT_THROW(make_radial_bins(0.0, 3.0), std::invalid_argument);
}

TEST(FftGridSize, SpacingAtMostAnEighthAndFftFriendly) {
  EXPECT_EQ(fft_grid_size(core::Cell::from_h(17.8 * Eigen::Matrix3d::Identity())), 144);
  EXPECT_EQ(fft_friendly_size(143), 144);
  EXPECT_EQ(fft_friendly_size(97), 98);
  const core::Cell c = test::triclinic_cell(9.0);
  const int m = fft_grid_size(c, 0.1);
  for (int k = 0; k < 3; ++k) EXPECT_LE(c.h().col(k).norm() / m, 0.1);
}

TEST(CorrelationLength, InterpolatesTheFirstCrossingAndFlagsItsAbsence) {
  const std::vector<double> r = {0.5, 1.5, 2.5, 3.5};
  const std::vector<double> C = {0.8, NAN, 0.2, -0.6};
  const CorrelationLength x = correlation_length(r, C, 4.0);
  EXPECT_TRUE(x.found);
  EXPECT_NEAR(x.xi, 2.5 + 0.2 * 1.0 / 0.8, 1e-15);  // between (2.5, 0.2) and (3.5, −0.6), skipping NaN
  const CorrelationLength y = correlation_length(r, std::vector<double>{0.9, 0.5, 0.3, 0.1}, 4.0);
  EXPECT_FALSE(y.found);
  EXPECT_EQ(y.xi, 4.0);
}

TEST(CorrelationDirect, HandPlacedPairsGiveExactBinAverages) {
  // Four grains on a line in a big cube: separations 1 (pairs 0-1, 2-3) and 2 (0-2, 1-3) and 3 (0-3).
  // (Side 16 and positions 4..7 are exact in binary, so the separations are exactly 1, 2, 3.)
  const core::Cell cell = core::Cell::from_h(16.0 * Eigen::Matrix3d::Identity());
  std::vector<Eigen::Vector3d> s;
  for (int k = 0; k < 4; ++k) s.push_back(Eigen::Vector3d((4.0 + k) / 16.0, 0.25, 0.25));
  const std::vector<double> g = {1.0, 2.0, 3.0, 4.0};
  const CorrelationResult r = correlation_direct(cell, s, g, std::vector<std::uint8_t>(4, 1), make_radial_bins(0.5, 4.0));
  const double mean = 2.5, var = 7.5 - 6.25;
  // bin [1, 1.5): pairs (1,2), (2,3), (3,4) → ⟨γγ⟩ = (2 + 6 + 12)/3.
  EXPECT_NEAR(r.C[2], ((2.0 + 6.0 + 12.0) / 3.0 - mean * mean) / var, 1e-14);
  EXPECT_NEAR(r.C[4], ((3.0 + 8.0) / 2.0 - mean * mean) / var, 1e-14);
  EXPECT_NEAR(r.C[6], (4.0 - mean * mean) / var, 1e-14);
  EXPECT_DOUBLE_EQ(r.pair_count[2], 6.0);  // ordered pairs
  EXPECT_TRUE(std::isnan(r.C[0]));
}

TEST(CorrelationDirect, RefusesRmaxBeyondHalfTheWidth) {
  const core::Cell cell = core::Cell::from_h(6.0 * Eigen::Matrix3d::Identity());
  const auto s = test::uniform_lattice_points(10, 1);
  const std::vector<double> g = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10};
  try {
    correlation_direct(cell, s, g, std::vector<std::uint8_t>(10, 1), make_radial_bins(0.25, 3.5));
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("w_min/2"));
  }
}

void check_smooth_field(const core::Cell& cell, std::uint64_t seed) {
  const auto s = test::uniform_lattice_points(1500, seed);
  const std::vector<test::Mode> modes = test::random_modes(4, 2, seed + 7);
  std::vector<double> g(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) g[i] = 1.0 + test::mode_sum(modes, s[i]);
  const std::vector<std::uint8_t> valid(s.size(), 1);
  const RadialBins bins = make_radial_bins(0.25, max_correlation_radius(cell));
  const CorrelationResult ref = correlation_direct(cell, s, g, valid, bins);
  CorrelationFft fft(fft_grid_size(cell), bins, 3.0);
  const CorrelationResult est = fft.compute(cell, s, g, valid);
  EXPECT_EQ(fft.direct_bins(), 12);
  expect_close_curves(est, ref, 0.02, 50.0);
  for (std::size_t k = 0; k < 12; ++k) {  // near-field bins are the direct pair sum itself
    EXPECT_EQ(est.direct[k], 1);
    if (!std::isnan(ref.C[k])) {
      EXPECT_NEAR(est.C[k], ref.C[k], 1e-12);
    }
  }
  // The pure FFT estimator too, away from contact where grid snapping (~0.1 d_p) is small against r.
  CorrelationFft pure(fft_grid_size(cell), bins, 0.0);
  expect_close_curves(pure.compute(cell, s, g, valid), ref, 0.02, 200.0, 1.0);
}

TEST(CorrelationFft, MatchesDirectPairSumOnSmoothFieldInCubicCell) {
  check_smooth_field(core::Cell::from_h(9.0 * Eigen::Matrix3d::Identity()), 41);
}

TEST(CorrelationFft, MatchesDirectPairSumOnSmoothFieldInTriclinicCell) {
  check_smooth_field(test::triclinic_cell(9.0), 43);
}

TEST(CorrelationFft, KnownZeroCrossingOfThreeCosineModes) {
  // γ = Σ_k cos(2π n s_k) in a cube of side L: the shell average of ⟨γ(x)γ(x + r)⟩ is
  // (3/2) sin(qr)/(qr), q = 2πn/L, so C(r) = sin(qr)/(qr) and ξ = L/(2n).
  const double L = 12.0;
  const core::Cell cell = core::Cell::from_h(L * Eigen::Matrix3d::Identity());
  const auto s = test::uniform_lattice_points(3000, 5);
  std::vector<double> g(s.size());
  for (std::size_t i = 0; i < s.size(); ++i)
    g[i] = std::cos(4.0 * std::numbers::pi * s[i](0)) + std::cos(4.0 * std::numbers::pi * s[i](1)) +
           std::cos(4.0 * std::numbers::pi * s[i](2));
  const std::vector<std::uint8_t> valid(s.size(), 1);
  const RadialBins bins = make_radial_bins(0.25, max_correlation_radius(cell));
  CorrelationFft fft(fft_grid_size(cell), bins);
  const CorrelationResult est = fft.compute(cell, s, g, valid);
  const CorrelationResult ref = correlation_direct(cell, s, g, valid, bins);
  ASSERT_TRUE(est.xi_found);
  ASSERT_TRUE(ref.xi_found);
  EXPECT_NEAR(est.xi, L / 4.0, 0.1);
  EXPECT_NEAR(ref.xi, L / 4.0, 0.1);
}

TEST(CorrelationFft, RealisticLocalFitFieldHasNoSpuriousZeroCrossing) {
  // Hard-core points (RSA of unit spheres, φ = 0.35), γ_i from local fits of a noisy smooth field.
  const double phi = 0.35;
  const std::size_t n = 1000;
  const double L = std::cbrt(static_cast<double>(n) * std::numbers::pi / 6.0 / phi);
  const core::Cell cell = core::Cell::from_h(L * Eigen::Matrix3d::Identity());
  const auto s = test::hard_core_points(cell, n, 1.0, 77);
  ASSERT_EQ(s.size(), n);
  const test::RealisticField f = test::realistic_gamma(cell, s, 1.7, 2e-3, 2e-4, 5);
  const RadialBins bins = make_radial_bins(0.25, max_correlation_radius(cell));
  const CorrelationResult ref = correlation_direct(cell, s, f.gamma, f.valid, bins);
  CorrelationFft fft(fft_grid_size(cell), bins);
  const CorrelationResult est = fft.compute(cell, s, f.gamma, f.valid);
  expect_close_curves(est, ref, 0.02, 50.0);
  EXPECT_EQ(est.xi_found, ref.xi_found);
  if (ref.xi_found) {
    EXPECT_NEAR(est.xi, ref.xi, 0.1);
  }
  EXPECT_GT(ref.xi, 1.0);  // the field is smooth on the scale of the box: no crossing at contact
}

TEST(CorrelationFft, BitwiseIdenticalOnOneTwoAndFourThreads) {
  const core::Cell cell = test::triclinic_cell(7.0);
  const auto s = test::uniform_lattice_points(700, 8);
  const std::vector<test::Mode> modes = test::random_modes(3, 2, 1);
  std::vector<double> g(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) g[i] = test::mode_sum(modes, s[i]);
  std::vector<std::uint8_t> valid(s.size(), 1);
  valid[5] = 0;
  const RadialBins bins = make_radial_bins(0.25, max_correlation_radius(cell));
  CorrelationFft fft(fft_grid_size(cell), bins);
  const int saved = omp_get_max_threads();
  std::vector<CorrelationResult> fr, dr;
  for (const int t : {1, 2, 4}) {
    omp_set_num_threads(t);
    fr.push_back(fft.compute(cell, s, g, valid));
    dr.push_back(correlation_direct(cell, s, g, valid, bins));
  }
  omp_set_num_threads(saved);
  for (std::size_t k = 1; k < fr.size(); ++k) {
    EXPECT_EQ(0, std::memcmp(fr[0].C.data(), fr[k].C.data(), fr[0].C.size() * sizeof(double)));
    EXPECT_EQ(0, std::memcmp(fr[0].pair_count.data(), fr[k].pair_count.data(), fr[0].C.size() * sizeof(double)));
    EXPECT_EQ(0, std::memcmp(dr[0].C.data(), dr[k].C.data(), dr[0].C.size() * sizeof(double)));
  }
}

TEST(CorrelationFft, PlansAreReusedAcrossFramePairs) {
  const core::Cell cell = core::Cell::from_h(6.0 * Eigen::Matrix3d::Identity());
  const RadialBins bins = make_radial_bins(0.25, 3.0);
  CorrelationFft fft(40, bins);
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    const auto s = test::uniform_lattice_points(400, seed);
    const std::vector<test::Mode> modes = test::random_modes(3, 2, seed);
    std::vector<double> g(s.size());
    for (std::size_t i = 0; i < s.size(); ++i) g[i] = test::mode_sum(modes, s[i]);
    const std::vector<std::uint8_t> valid(s.size(), 1);
    const CorrelationResult a = fft.compute(cell, s, g, valid);
    CorrelationFft fresh(40, bins);
    const CorrelationResult b = fresh.compute(cell, s, g, valid);
    EXPECT_EQ(0, std::memcmp(a.C.data(), b.C.data(), a.C.size() * sizeof(double)));
  }
}

}  // namespace
}  // namespace creepkit::analysis
