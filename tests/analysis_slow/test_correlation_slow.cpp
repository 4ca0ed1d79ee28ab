// C_γ on realistic data at the paper's size: N = 4096 hard-core points, γ_i from local fits with noise,
// FFT (M from spacing d_p/8) + direct near field against the exact pair sum, cubic and triclinic cells.
#include "creepkit/analysis/correlation_direct.hpp"
#include "creepkit/analysis/correlation_fft.hpp"
#include "creepkit/analysis/radial_bins.hpp"

#include "../analysis/analysis_test_support.hpp"
#include "../analysis/correlation_test_fields.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace creepkit::analysis {
namespace {

// r_direct: local fits of grains closer than twice the neighbour cutoff (1.7 here, like contacts of
// octahedra, 2R = 1.73) share pairs, so C_γ has a kink near 3.4 d_p that grid snapping smears; the near
// field must reach beyond it (docs/analysis.md, "near field"): 4 d_p.
void check_realistic(const core::Cell& cell, std::uint64_t seed, double noise, double r_direct) {
  const std::size_t n = 4096;
  const auto s = test::hard_core_points(cell, n, 1.0, seed);
  ASSERT_EQ(s.size(), n);
  const test::RealisticField f = test::realistic_gamma(cell, s, 1.7, 2e-3, noise, seed + 1);
  const RadialBins bins = make_radial_bins(0.25, max_correlation_radius(cell));
  const CorrelationResult ref = correlation_direct(cell, s, f.gamma, f.valid, bins);
  CorrelationFft fft(fft_grid_size(cell), bins, r_direct);
  const CorrelationResult est = fft.compute(cell, s, f.gamma, f.valid);
  int compared = 0;
  for (std::size_t k = 0; k < ref.C.size(); ++k) {
    if (ref.pair_count[k] < 50) continue;
    EXPECT_NEAR(est.C[k], ref.C[k], 0.02) << "bin " << k << " r = " << ref.r[k];
    ++compared;
  }
  EXPECT_GT(compared, 25);
  ASSERT_EQ(est.xi_found, ref.xi_found);
  if (ref.xi_found) {
    EXPECT_NEAR(est.xi, ref.xi, 0.1);
  }
  EXPECT_GT(ref.xi, 1.0);
}

double side(std::size_t n, double phi) { return std::cbrt(static_cast<double>(n) * std::numbers::pi / 6.0 / phi); }

TEST(CorrelationFftSlow, RealisticHardCorePointsCubic) {
  check_realistic(core::Cell::from_h(side(4096, 0.35) * Eigen::Matrix3d::Identity()), 101, 2e-4, 4.0);
}

TEST(CorrelationFftSlow, RealisticHardCorePointsTriclinicStrongNoise) {
  const double L = side(4096, 0.35) / std::cbrt(test::triclinic_cell(1.0).volume());
  check_realistic(test::triclinic_cell(L), 202, 1e-3, 4.0);
}

}  // namespace
}  // namespace creepkit::analysis
