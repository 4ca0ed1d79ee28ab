#pragma once
// Fields for the C_γ tests: smooth periodic fields (sums of Fourier modes in lattice coordinates) and
// "realistic" per-grain γ from actual local affine fits of a noisy affine + smooth displacement field on a
// hard-core point set.
#include "creepkit/analysis/affine_fit.hpp"
#include "creepkit/analysis/neighborhoods.hpp"
#include "creepkit/core/cell.hpp"
#include "support/random_draws.hpp"

#include <Eigen/Core>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

namespace creepkit::analysis::test {

struct Mode {
  Eigen::Vector3d k;  // integer wave vector in lattice coordinates
  double amp, phase;
};

inline double mode_sum(const std::vector<Mode>& modes, const Eigen::Vector3d& s) {
  double v = 0.0;
  for (const Mode& m : modes) v += m.amp * std::cos(2.0 * std::numbers::pi * m.k.dot(s) + m.phase);
  return v;
}

inline std::vector<Mode> random_modes(int count, int kmax, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<int> ki(-kmax, kmax);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Mode> m;
  while (static_cast<int>(m.size()) < count) {
    const Eigen::Vector3d k = creepkit::test::draw_vector3(ki, rng);
    if (k.squaredNorm() == 0) continue;
    m.push_back({k, 0.5 + u(rng), 2.0 * std::numbers::pi * u(rng)});
  }
  return m;
}

struct RealisticField {
  std::vector<double> gamma;
  std::vector<std::uint8_t> valid;
};

/// γ_i from local fits: s_b = s_a + h⁻¹ (u_smooth(s_a) + noise), u_smooth a sum of long-wavelength modes
/// per Cartesian component, cell mapped by a small affine strain.
inline RealisticField realistic_gamma(const core::Cell& cell, const std::vector<Eigen::Vector3d>& s, double cutoff,
                                      double amp, double noise, std::uint64_t seed) {
  const std::vector<Mode> mx = random_modes(3, 2, seed + 1), my = random_modes(3, 2, seed + 2),
                          mz = random_modes(3, 2, seed + 3);
  Eigen::Matrix3d A = Eigen::Matrix3d::Identity();
  A(0, 0) = 1.0 - 2e-4;
  A(1, 1) = A(2, 2) = 1.0 + 1e-4;
  const core::Cell cb = core::Cell::from_h(A * cell.h());
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> nd(0.0, noise);
  std::vector<Eigen::Vector3d> sb(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) {
    const Eigen::Vector3d noise = creepkit::test::draw_vector3(nd, rng);
    const Eigen::Vector3d u(amp * mode_sum(mx, s[i]) + noise.x(), amp * mode_sum(my, s[i]) + noise.y(),
                            amp * mode_sum(mz, s[i]) + noise.z());
    sb[i] = s[i] + cb.h_inv() * u;
  }
  const AffineFitResult fit = fit_affine(neighbors_within(cell, s, cutoff), cell, s, cb, sb);
  return {fit.gamma, fit.valid};
}

}  // namespace creepkit::analysis::test
