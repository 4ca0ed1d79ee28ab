#pragma once
// Private to libanalysis: all pairs closer than a cutoff in a periodic triclinic cell.
// Forwards to core::find_pairs (cell list in lattice coordinates, core/pair_search.hpp); a radius equal to
// w_min/2 (which the cell list refuses) falls back to a deterministic O(N²) search.
#include "creepkit/core/cell.hpp"

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <span>
#include <vector>

namespace creepkit::analysis::detail {

/// Nearest integer for |x| < 2⁵¹ (ties to even) without a libm call: (x + 1.5·2⁵²) − 1.5·2⁵². Exact under
/// IEEE round-to-nearest double arithmetic (x86-64 SSE2, no -ffast-math, which this project never uses).
inline double round_nearest(double x) {
  constexpr double kMagic = 6755399441055744.0;
  return (x + kMagic) - kMagic;
}

struct PairHit {
  std::int32_t i, j;  ///< i < j
  double r2;          ///< |d_ij|² [d_p²], d_ij = h (Δs − round Δs), Δs = s_j − s_i
};

/// All pairs i < j with |d_ij| < cutoff, in ascending (i, j) order. Pre: 0 < cutoff <= w_min/2 (checked by
/// the public callers).
std::vector<PairHit> pairs_within(const core::Cell& cell, std::span<const Eigen::Vector3d> s, double cutoff);

}  // namespace creepkit::analysis::detail
