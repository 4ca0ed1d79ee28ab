#include "pair_candidates.hpp"

#include "creepkit/core/pair_search.hpp"

#include <algorithm>

namespace creepkit::analysis::detail {

namespace {

// O(N²) search, used only when the radius reaches w_min/2, where the cell list refuses (the caller has
// checked that radius <= w_min/2, so separations below it are still unique minimum images).
std::vector<PairHit> pairs_within_brute_force(const core::Cell& cell, std::span<const Eigen::Vector3d> s,
                                              double cutoff) {
  const std::int64_t n = static_cast<std::int64_t>(s.size());
  const double rc2 = cutoff * cutoff;
  const Eigen::Matrix3d g = cell.metric();
  constexpr std::int64_t kBlock = 64;
  const std::int64_t nb = (n + kBlock - 1) / kBlock;
  std::vector<std::vector<PairHit>> part(static_cast<std::size_t>(nb));
#pragma omp parallel for schedule(dynamic, 1)
  for (std::int64_t b = 0; b < nb; ++b) {
    std::vector<PairHit>& out = part[static_cast<std::size_t>(b)];
    const std::int64_t hi = std::min(n, (b + 1) * kBlock);
    for (std::int64_t i = b * kBlock; i < hi; ++i) {
      const Eigen::Vector3d si = s[static_cast<std::size_t>(i)];
      for (std::int64_t j = i + 1; j < n; ++j) {
        Eigen::Vector3d d = s[static_cast<std::size_t>(j)] - si;
        for (int k = 0; k < 3; ++k) d(k) -= round_nearest(d(k));
        const double r2 = d.dot(g * d);
        if (r2 < rc2) out.push_back({static_cast<std::int32_t>(i), static_cast<std::int32_t>(j), r2});
      }
    }
  }
  std::size_t total = 0;
  for (const auto& p : part) total += p.size();
  std::vector<PairHit> all;
  all.reserve(total);
  for (const auto& p : part) all.insert(all.end(), p.begin(), p.end());
  return all;
}

}  // namespace

std::vector<PairHit> pairs_within(const core::Cell& cell, std::span<const Eigen::Vector3d> s, double cutoff) {
  if (!(cutoff < 0.5 * cell.min_width())) return pairs_within_brute_force(cell, s, cutoff);
  const std::vector<core::PairSeparation> found = core::find_pairs(cell, s, cutoff);
  std::vector<PairHit> hits(found.size());
  for (std::size_t k = 0; k < found.size(); ++k)
    hits[k] = {static_cast<std::int32_t>(found[k].i), static_cast<std::int32_t>(found[k].j), found[k].d.squaredNorm()};
  return hits;
}

}  // namespace creepkit::analysis::detail
