#include "creepkit/analysis/density_histogram.hpp"
#include "creepkit/analysis/gaussian_fit.hpp"
#include "creepkit/analysis/statistics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <random>
#include <vector>

namespace creepkit::analysis {
namespace {

std::vector<std::uint8_t> all_valid(std::size_t n) { return std::vector<std::uint8_t>(n, 1); }

TEST(MaskedMean, IgnoresInvalidEntriesIncludingNaN) {
  const std::vector<double> x = {1.0, NAN, 3.0, 100.0};
  const std::vector<std::uint8_t> v = {1, 0, 1, 0};
  EXPECT_DOUBLE_EQ(masked_mean(x, v), 2.0);
  const MeanStd ms = masked_mean_std(x, v);
  EXPECT_DOUBLE_EQ(ms.std, std::sqrt(2.0));  // (1 + 1)/(2 − 1)
  EXPECT_EQ(ms.n, 2);
  EXPECT_THROW(masked_mean(x, std::vector<std::uint8_t>(4, 0)), std::invalid_argument);
}

TEST(NonGaussianAlpha, HandComputedSample) {
  // y = ±1, ±3 (mean 0): ⟨y²⟩ = 5, ⟨y⁴⟩ = 41 → α = 41/75 − 1.
  const std::vector<double> x = {-3, -1, 1, 3};
  EXPECT_NEAR(non_gaussian_alpha(x, all_valid(4)), 41.0 / 75.0 - 1.0, 1e-15);
}

// Sampling error of α from n draws: α̂ ≈ m4/(3 m2²) − 1; delta method with the central moments.
double alpha_sampling_sd(double mu2, double mu4, double mu6, double mu8, std::size_t n) {
  const double var_m4 = mu8 - mu4 * mu4, var_m2 = mu4 - mu2 * mu2, cov = mu6 - mu2 * mu4;
  const double da = 1.0 / (3.0 * mu2 * mu2), db = -2.0 * mu4 / (3.0 * mu2 * mu2 * mu2);
  return std::sqrt((da * da * var_m4 + db * db * var_m2 + 2.0 * da * db * cov) / static_cast<double>(n));
}

TEST(NonGaussianAlpha, GaussianSampleIsZeroWithinSamplingError) {
  const std::size_t n = 40000;
  std::mt19937_64 rng(123);
  std::normal_distribution<double> g(0.3, 2.0);
  std::vector<double> x(n);
  for (auto& v : x) v = g(rng);
  const double sd = alpha_sampling_sd(1, 3, 15, 105, n);  // moments of a unit Gaussian (α is scale-free)
  EXPECT_NEAR(non_gaussian_alpha(x, all_valid(n)), 0.0, 4.0 * sd);
}

TEST(NonGaussianAlpha, LaplaceSampleIsOneWithinSamplingError) {
  const std::size_t n = 40000;
  std::mt19937_64 rng(321);
  std::exponential_distribution<double> e(1.0);
  std::bernoulli_distribution sign(0.5);
  std::vector<double> x(n);
  for (auto& v : x) {
    const double sg = sign(rng) ? 1.0 : -1.0;  // drawn first, as both compilers did when unsequenced
    v = sg * e(rng);
  }
  // Laplace(b = 1) central moments: E y^(2k) = (2k)!.
  const double sd = alpha_sampling_sd(2, 24, 720, 40320, n);
  EXPECT_NEAR(non_gaussian_alpha(x, all_valid(n)), 1.0, 4.0 * sd);
}

TEST(DensityHistogram, SixtyBinsOverFiveSigmaIntegrateToTheFractionInside) {
  const std::vector<double> x = {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 1000};
  std::vector<std::uint8_t> v(x.size(), 1);
  v.back() = 0;  // the outlier is invalid
  const DensityHistogram h = density_histogram(x, v);
  ASSERT_EQ(h.bins(), 60u);
  const MeanStd ms = masked_mean_std(x, v);
  EXPECT_DOUBLE_EQ(h.edges.front(), ms.mean - 5.0 * ms.std);
  EXPECT_DOUBLE_EQ(h.edges.back(), ms.mean + 5.0 * ms.std);
  double integral = 0.0;
  std::int64_t total = 0;
  for (std::size_t b = 0; b < h.bins(); ++b) {
    integral += h.density[b] * h.width();
    total += h.count[b];
  }
  EXPECT_NEAR(integral, 1.0, 1e-12);
  EXPECT_EQ(total, 10);
  EXPECT_EQ(h.n_outside, 0);
  EXPECT_THROW(density_histogram(std::vector<double>{1, 1, 1}, all_valid(3)), std::invalid_argument);
}

TEST(GaussianFit, RecoversCentreAndWidthOfAGaussianSample) {
  const std::size_t n = 50000;
  const double mu = -2.5e-5, w = 4e-6;  // strain-like magnitudes
  std::mt19937_64 rng(99);
  std::normal_distribution<double> g(mu, w);
  std::vector<double> x(n);
  for (auto& v : x) v = g(rng);
  const DensityHistogram h = density_histogram(x, all_valid(n));
  const GaussianFit f = fit_gaussian(h);
  EXPECT_TRUE(f.converged);
  // Sampling errors of the sample mean and width are w/√n and w/√(2n); the binned fit is within a few.
  EXPECT_NEAR(f.mu, mu, 5.0 * w / std::sqrt(static_cast<double>(n)));
  EXPECT_NEAR(f.w, w, 5.0 * w / std::sqrt(2.0 * static_cast<double>(n)));
}

TEST(GaussianFit, ExactDensityIsFittedExactly) {
  // A histogram whose densities are the model itself (at bin centres) returns the model parameters.
  DensityHistogram h;
  const double mu = 1.5, w = 0.7;
  for (int b = 0; b <= 60; ++b) h.edges.push_back(mu - 5 * 0.8 + b * (10 * 0.8) / 60.0);
  for (int b = 0; b < 60; ++b) {
    h.density.push_back(gaussian_density(0.5 * (h.edges[b] + h.edges[b + 1]), mu, w));
    h.count.push_back(100);
  }
  h.mean = 1.4;
  h.std = 0.8;
  h.n = 6000;
  const GaussianFit f = fit_gaussian(h);
  EXPECT_TRUE(f.converged);
  EXPECT_NEAR(f.mu, mu, 1e-9);
  EXPECT_NEAR(f.w, w, 1e-9);
  EXPECT_LT(f.rms, 1e-10);
}

}  // namespace
}  // namespace creepkit::analysis
