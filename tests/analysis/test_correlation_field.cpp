// When C_γ(r) is defined (analysis/correlation_field.hpp): the two-pass variance against long double, a
// field equal up to round-off (as an exactly affine deformation gives) is undefined whatever the rounding,
// a small physical spread is defined, masked and non-finite entries, and the estimators' refusal.
#include "creepkit/analysis/correlation_direct.hpp"
#include "creepkit/analysis/correlation_field.hpp"
#include "creepkit/analysis/radial_bins.hpp"

#include "analysis_test_support.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

namespace creepkit::analysis {
namespace correlation_field_test {

constexpr double kEps = std::numeric_limits<double>::epsilon();

// n values mean·(1 + rel·z_i), z_i standard normal (seeded).
std::vector<double> spread_field(std::size_t n, double mean, double rel, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> z(0.0, 1.0);
  std::vector<double> g(n);
  for (double& x : g) x = mean * (1.0 + rel * z(rng));
  return g;
}

TEST(FieldMoments, TwoPassVarianceMatchesLongDoubleOnAFieldWithALargeMean) {
  // Mean 1e3, spread 1e−2: ⟨γ²⟩ − γ̄² would carry ~ε·1e6 = 2e−10 of error on a variance of 1e−4 (2e−6
  // relative); the two-pass variance agrees with long double to 1e−10.
  std::vector<double> g = spread_field(5000, 1e3, 1e-5, 11);
  std::vector<std::uint8_t> valid(g.size(), 1);
  for (std::size_t i = 0; i < g.size(); i += 7) {
    valid[i] = 0;
    g[i] = std::numeric_limits<double>::quiet_NaN();  // masked entries are never read
  }
  long double sum = 0.0L, n = 0.0L;
  for (std::size_t i = 0; i < g.size(); ++i)
    if (valid[i]) {
      sum += g[i];
      n += 1.0L;
    }
  const long double mean = sum / n;
  long double m2 = 0.0L;
  for (std::size_t i = 0; i < g.size(); ++i)
    if (valid[i]) m2 += (g[i] - mean) * (g[i] - mean);
  const double var = static_cast<double>(m2 / n);
  const FieldMoments m = field_moments(g, valid);
  EXPECT_EQ(m.n, static_cast<std::int64_t>(n));
  EXPECT_NEAR(m.mean, static_cast<double>(mean), 1e3 * 4 * kEps);
  EXPECT_NEAR(m.variance, var, 1e-10 * var);
  EXPECT_NEAR(var, 1e-4, 0.1e-4);  // the field is what the comment says
  EXPECT_TRUE(m.finite);
  EXPECT_TRUE(m.varies);
}

TEST(FieldMoments, AFieldEqualUpToRoundOffIsUndefinedAndAPhysicalSpreadIsDefined) {
  const std::vector<std::uint8_t> valid(2000, 1);
  // Equal γ_i up to a few ulps (an exactly affine deformation through the local fits): never defined,
  // whether the round-off happens to leave a positive variance or not.
  std::mt19937_64 rng(5);
  std::uniform_int_distribution<int> ulps(-4, 4);
  for (double c : {3.7e-6, -2.0e-7, 1.0}) {
    std::vector<double> g(valid.size());
    for (double& x : g) x = c * (1.0 + ulps(rng) * kEps);
    const FieldMoments m = field_moments(g, valid);
    EXPECT_GT(m.variance, 0.0) << c;  // round-off alone: positive, yet far below the floor
    EXPECT_FALSE(m.varies) << c;
    EXPECT_FALSE(field_moments(std::vector<double>(valid.size(), c), valid).varies) << c;
  }
  // The limit is a relative spread of sqrt(1e3 ε) ≈ 4.7e−7: 1e−5 is defined, 1e−8 is not.
  for (double c : {3.7e-6, -2.0e-7, 1.0}) {
    EXPECT_TRUE(field_moments(spread_field(valid.size(), c, 1e-5, 7), valid).varies) << c;
    EXPECT_FALSE(field_moments(spread_field(valid.size(), c, 1e-8, 7), valid).varies) << c;
  }
  // A zero-mean field with any spread is defined; a single valid grain is not.
  EXPECT_TRUE(field_moments(spread_field(valid.size(), 1.0, 1.0, 3), valid).varies);
  std::vector<std::uint8_t> one(valid.size(), 0);
  one[17] = 1;
  EXPECT_FALSE(field_moments(spread_field(valid.size(), 1.0, 1.0, 3), one).varies);
}

TEST(FieldMoments, ANonFiniteValidValueIsFlaggedAndSizesAreChecked) {
  std::vector<double> g = spread_field(100, 1.0, 0.1, 9);
  std::vector<std::uint8_t> valid(g.size(), 1);
  g[40] = std::numeric_limits<double>::infinity();
  FieldMoments m = field_moments(g, valid);
  EXPECT_FALSE(m.finite);
  EXPECT_FALSE(m.varies);
  valid[40] = 0;
  m = field_moments(g, valid);
  EXPECT_TRUE(m.finite);
  EXPECT_TRUE(m.varies);
  EXPECT_THROW((void)field_moments(g, std::vector<std::uint8_t>(99, 1)), std::invalid_argument);
}

TEST(FieldMoments, TheEstimatorRefusesAFieldEqualUpToRoundOff) {
  const core::Cell cell = core::Cell::from_h(8.0 * Eigen::Matrix3d::Identity());
  const auto s = test::uniform_lattice_points(400, 21);
  std::vector<double> g(s.size());
  for (std::size_t i = 0; i < g.size(); ++i) g[i] = 2.5e-6 * (1.0 + static_cast<double>(i % 3) * kEps);
  const std::vector<std::uint8_t> valid(s.size(), 1);
  try {
    (void)correlation_direct(cell, s, g, valid, make_radial_bins(0.5, 3.5));
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("no variance above round-off"));
  }
  // The same points with a physical spread: C is computed, and its first bins are finite.
  for (std::size_t i = 0; i < g.size(); ++i) g[i] = 2.5e-6 * (1.0 + 1e-3 * static_cast<double>(i % 5));
  const CorrelationResult r = correlation_direct(cell, s, g, valid, make_radial_bins(0.5, 3.5));
  EXPECT_EQ(r.n_valid, 400);
  EXPECT_TRUE(std::isfinite(r.C.back()));
}

}  // namespace correlation_field_test
}  // namespace creepkit::analysis
