#pragma once
// Test-only helpers for the libanalysis suites: random cells and point sets, an O(N²) pair search to
// check the library's against, hard-core point sets, and frames built from lattice coordinates.
#include "creepkit/core/cell.hpp"
#include "creepkit/core/frame.hpp"
#include "support/random_draws.hpp"

#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

namespace creepkit::analysis::test {

/// A triclinic cell with edges ~L and tilts up to ~0.2 L (columns = lattice vectors).
inline core::Cell triclinic_cell(double L) {
  Eigen::Matrix3d h;
  h << L, 0.17 * L, -0.11 * L,  //
      0.05 * L, 0.93 * L, 0.13 * L,  //
      -0.07 * L, 0.09 * L, 1.08 * L;
  return core::Cell::from_h(h);
}

inline std::vector<Eigen::Vector3d> uniform_lattice_points(std::size_t n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Eigen::Vector3d> s(n);
  for (auto& x : s) x = creepkit::test::draw_vector3(u, rng);
  return s;
}

/// O(N²) reference: all pairs i<j with |h(Δs − round Δs)| < rc, ascending (i, j).
inline std::vector<std::array<std::int32_t, 2>> brute_force_pairs(const core::Cell& cell,
                                                                  const std::vector<Eigen::Vector3d>& s, double rc) {
  std::vector<std::array<std::int32_t, 2>> out;
  for (std::size_t i = 0; i < s.size(); ++i)
    for (std::size_t j = i + 1; j < s.size(); ++j)
      if (cell.min_image(s[j] - s[i]).norm() < rc)
        out.push_back({static_cast<std::int32_t>(i), static_cast<std::int32_t>(j)});
  return out;
}

/// Random sequential addition of n hard spheres of diameter `dmin` in `cell` (lattice coordinates
/// returned), with a bucket grid of ≥ 3 buckets per axis so each attempt checks 27 buckets only.
/// Stops after 2000·n attempts (RSA saturates near φ ≈ 0.38), so check the returned size.
inline std::vector<Eigen::Vector3d> hard_core_points(const core::Cell& cell, std::size_t n, double dmin,
                                                     std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Eigen::Vector3d> s;
  s.reserve(n);
  const Eigen::Matrix3d g = cell.metric();
  const double d2 = dmin * dmin;
  const Eigen::Vector3d w = cell.widths();
  int nb[3];
  for (int k = 0; k < 3; ++k) nb[k] = std::max(3, static_cast<int>(std::floor(w(k) / dmin)));
  std::vector<std::vector<std::size_t>> bucket(static_cast<std::size_t>(nb[0] * nb[1] * nb[2]));
  auto cell_of = [&](const Eigen::Vector3d& x, int k) { return std::min(nb[k] - 1, static_cast<int>(x(k) * nb[k])); };
  std::size_t attempts = 0;
  while (s.size() < n && attempts < 2000 * n) {
    ++attempts;
    const Eigen::Vector3d c = creepkit::test::draw_vector3(u, rng);
    const int b0 = cell_of(c, 0), b1 = cell_of(c, 1), b2 = cell_of(c, 2);
    bool ok = true;
    for (int x = -1; x <= 1 && ok; ++x)
      for (int y = -1; y <= 1 && ok; ++y)
        for (int z = -1; z <= 1 && ok; ++z) {
          const int i0 = (b0 + x + nb[0]) % nb[0], i1 = (b1 + y + nb[1]) % nb[1], i2 = (b2 + z + nb[2]) % nb[2];
          for (const std::size_t q : bucket[static_cast<std::size_t>(i0 + nb[0] * (i1 + nb[1] * i2))]) {
            Eigen::Vector3d d = s[q] - c;
            for (int k = 0; k < 3; ++k) d(k) -= std::round(d(k));
            if (d.dot(g * d) < d2) {
              ok = false;
              break;
            }
          }
        }
    if (!ok) continue;
    bucket[static_cast<std::size_t>(b0 + nb[0] * (b1 + nb[1] * b2))].push_back(s.size());
    s.push_back(c);
  }
  return s;
}

/// Jittered simple-cubic lattice of k³ points (spacing L/k) with uniform jitter ±jitter·spacing per axis.
inline std::vector<Eigen::Vector3d> jittered_lattice(int k, double jitter, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-jitter, jitter);
  std::vector<Eigen::Vector3d> s;
  for (int a = 0; a < k; ++a)
    for (int b = 0; b < k; ++b)
      for (int c = 0; c < k; ++c) {
        const Eigen::Vector3d dj = creepkit::test::draw_vector3(u, rng);
        s.emplace_back((a + 0.5 + dj.x()) / k, (b + 0.5 + dj.y()) / k, (c + 0.5 + dj.z()) / k);
      }
  return s;
}

/// A frame with Cartesian positions h s (s may be unwrapped; no image counters), ids as given.
inline core::Frame make_frame(const core::Cell& cell, const std::vector<Eigen::Vector3d>& s,
                              const std::vector<std::int64_t>& ids, double time, std::int64_t step) {
  core::Frame f;
  f.cell = cell;
  f.time = time;
  f.step = step;
  f.id = ids;
  f.position.resize(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) f.position[i] = cell.to_cartesian(s[i]);
  return f;
}

}  // namespace creepkit::analysis::test
