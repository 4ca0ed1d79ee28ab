// Fixed-cell stress relaxation after an affine step strain on the committed N = 64 packing
// (support/relaxation_run.hpp; docs/relaxation.md), over 3000 t_0: long enough for the monotone decay to be
// tested over three decades of the stress jump, and too long for the sanitizer build (Release only).
#include "support/relaxation_run.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>

using namespace creepkit;

// At fixed cell the dynamics are a gradient flow of U alone (Mode B: dU/dt = −Σ|F|²/D_g − Σ|M|²/D_r), so U
// never increases; and in the linear regime the stress relaxation is a sum of decaying exponentials with
// positive weights, so |σ_xx − σ_xx(∞)| decreases monotonically (σ∞ from the run's last sample).
TEST(Relaxation, EnergyIsALyapunovFunctionAndTheStressRelaxesMonotonically) {
  const test::RelaxationCase c = test::relaxation_case(-1e-5, 3000.0, "rkc2:8", 5.0);
  const test::RelaxationRecorder r = test::run_relaxation(c);
  ASSERT_GT(r.samples.size(), 1000u);
  for (std::size_t k = 1; k < r.samples.size(); ++k)
    EXPECT_LE(r.samples[k].energy, r.samples[k - 1].energy + 1e-15 * std::abs(r.samples[k - 1].energy)) << "t = " << r.samples[k].time;
  EXPECT_LT(r.samples.back().energy, r.samples.front().energy);
  const double s_inf = r.samples.back().sigma_int(0, 0);
  const double jump = r.samples.front().sigma_int(0, 0) - s_inf;
  EXPECT_GT(jump, 0.0);  // the compressive step raised σ_xx above its relaxed value
  for (std::size_t k = 1; k + 1 < r.samples.size(); ++k) {
    const double a = std::abs(r.samples[k].sigma_int(0, 0) - s_inf), b = std::abs(r.samples[k - 1].sigma_int(0, 0) - s_inf);
    if (b < 1e-3 * jump) break;  // below this, the residual of σ∞'s own estimate dominates
    EXPECT_LE(a, b) << "t = " << r.samples[k].time;
  }
}

