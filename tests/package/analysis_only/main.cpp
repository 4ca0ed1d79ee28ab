// D² of synthetic fields with known answers, through the installed creepkit::analysis alone.
// 64 grains on a simple cubic lattice (spacing 1) in a 4×4×4 cell, neighbours within 1.2 at t_a: each grain
// has its 6 nearest neighbours ±e_k, Y_i = 2 I.
//  1. Cell h_b = F h_a, lattice coordinates unchanged: every displacement is affine, D²_i = 0 (to rounding).
//  2. The same, plus grain 0 moved by δ (lattice δ_s, Cartesian δ = h_b δ_s) at t_b: Σ_j d_ij = 0 for grain
//     0, so its fit keeps G = F − I and D²_0 = 6|δ|²; each of its 6 neighbours sees one neighbour off by δ
//     along ±e_k, fits half of it and keeps |δ/2|² from that one and |δ/2|² from the opposite one:
//     D²_j = |δ|²/2. Mean D² = (6 + 6/2)|δ|²/64 = 9|δ|²/64.
#include <creepkit/analysis/affine_fit.hpp>
#include <creepkit/analysis/neighborhoods.hpp>
#include <creepkit/core/cell.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <vector>

namespace {

double mean_d2(const std::vector<double>& d2) { return std::accumulate(d2.begin(), d2.end(), 0.0) / d2.size(); }

}  // namespace

int main() {
  namespace ca = creepkit::analysis;
  const auto cell_a = creepkit::core::Cell::from_h(4.0 * Eigen::Matrix3d::Identity());
  Eigen::Matrix3d f;
  f << 1.02, 0.01, -0.005, 0.003, 0.99, 0.02, 0.0, -0.01, 1.01;
  const auto cell_b = creepkit::core::Cell::from_h(f * cell_a.h());
  std::vector<Eigen::Vector3d> s;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      for (int k = 0; k < 4; ++k) s.emplace_back((i + 0.5) / 4.0, (j + 0.5) / 4.0, (k + 0.5) / 4.0);
  const ca::Neighborhoods neighbors = ca::neighbors_within(cell_a, s, 1.2);

  const ca::AffineFitResult affine = ca::fit_affine(neighbors, cell_a, s, cell_b, s);
  std::vector<Eigen::Vector3d> s_moved = s;
  const Eigen::Vector3d ds(0.01, -0.02, 0.015);
  s_moved[0] += ds;
  const ca::AffineFitResult moved = ca::fit_affine(neighbors, cell_a, s, cell_b, s_moved);
  const double expected = 9.0 * (cell_b.h() * ds).squaredNorm() / 64.0;

  const double max_affine = *std::max_element(affine.D2.begin(), affine.D2.end());
  const double rel = std::abs(mean_d2(moved.D2) - expected) / expected;
  std::printf("affine field: max D2 %.3g (invalid %lld); one grain moved: mean D2 %.17g, expected %.17g\n",
              max_affine, static_cast<long long>(affine.n_invalid), mean_d2(moved.D2), expected);
  const bool ok = affine.n_invalid == 0 && moved.n_invalid == 0 && max_affine < 1e-24 && rel < 1e-12;
  return ok ? 0 : 1;
}
