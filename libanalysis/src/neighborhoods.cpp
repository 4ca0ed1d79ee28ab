#include "creepkit/analysis/neighborhoods.hpp"

#include "pair_candidates.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace creepkit::analysis {

std::int64_t Neighborhoods::max_count() const {
  std::int64_t m = 0;
  for (std::size_t i = 0; i < size(); ++i) m = std::max(m, count(i));
  return m;
}

Neighborhoods neighborhoods_from_pairs(std::size_t n, std::span<const std::array<std::int32_t, 2>> pairs) {
  if (n >= static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max()))
    throw std::invalid_argument("neighborhoods_from_pairs: n = " + std::to_string(n) + " grains must be < 2^31");
  Neighborhoods nl;
  nl.offset.assign(n + 1, 0);
  for (const auto& p : pairs) {
    for (const std::int32_t k : p)
      if (k < 0 || static_cast<std::size_t>(k) >= n)
        throw std::invalid_argument("neighborhoods_from_pairs: index " + std::to_string(k) + " outside [0, " +
                                    std::to_string(n) + ")");
    if (p[0] == p[1])
      throw std::invalid_argument("neighborhoods_from_pairs: self-pair (" + std::to_string(p[0]) + ", " +
                                  std::to_string(p[1]) + ")");
    ++nl.offset[static_cast<std::size_t>(p[0]) + 1];
    ++nl.offset[static_cast<std::size_t>(p[1]) + 1];
  }
  for (std::size_t i = 0; i < n; ++i) nl.offset[i + 1] += nl.offset[i];
  std::vector<std::int64_t> fill(nl.offset.begin(), nl.offset.end() - 1);
  nl.index.resize(static_cast<std::size_t>(nl.offset[n]));
  for (const auto& p : pairs) {
    nl.index[static_cast<std::size_t>(fill[static_cast<std::size_t>(p[0])]++)] = p[1];
    nl.index[static_cast<std::size_t>(fill[static_cast<std::size_t>(p[1])]++)] = p[0];
  }
  // Sort each row, drop duplicates, compact.
  std::int64_t w = 0;
  std::int64_t row_start = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const std::int64_t b = row_start, e = nl.offset[i + 1];
    std::sort(nl.index.begin() + b, nl.index.begin() + e);
    const std::int64_t new_start = w;
    for (std::int64_t k = b; k < e; ++k)
      if (k == b || nl.index[static_cast<std::size_t>(k)] != nl.index[static_cast<std::size_t>(k - 1)])
        nl.index[static_cast<std::size_t>(w++)] = nl.index[static_cast<std::size_t>(k)];
    row_start = e;
    nl.offset[i] = new_start;
  }
  nl.offset[n] = w;
  nl.index.resize(static_cast<std::size_t>(w));
  return nl;
}

Neighborhoods neighbors_from_contacts(const core::Frame& a, const PairedFrames& paired) {
  if (!a.contacts)
    throw std::invalid_argument("neighbors_from_contacts: frame at step " + std::to_string(a.step) +
                                " has no contact list (use neighbours within a cutoff instead)");
  const std::size_t n = a.position.size();
  if (paired.index_a.size() != n || paired.step_a != a.step)
    throw std::invalid_argument("neighbors_from_contacts: the paired frames were not built from frame a (step " +
                                std::to_string(a.step) + ")");
  std::vector<std::int32_t> rank(n);  // frame index -> ascending-id index
  for (std::size_t k = 0; k < n; ++k) rank[paired.index_a[k]] = static_cast<std::int32_t>(k);
  std::vector<std::array<std::int32_t, 2>> pairs;
  pairs.reserve(a.contacts->size());
  for (const core::Contact& c : *a.contacts) {
    if (c.i < 0 || c.j < 0 || static_cast<std::size_t>(c.i) >= n || static_cast<std::size_t>(c.j) >= n)
      throw std::invalid_argument("neighbors_from_contacts: frame at step " + std::to_string(a.step) +
                                  ": contact (" + std::to_string(c.i) + ", " + std::to_string(c.j) +
                                  ") indexes outside [0, " + std::to_string(n) + ")");
    if (!std::isnan(c.volume) && !(c.volume > 0.0)) continue;  // not an overlap
    pairs.push_back({rank[static_cast<std::size_t>(c.i)], rank[static_cast<std::size_t>(c.j)]});
  }
  return neighborhoods_from_pairs(n, pairs);
}

Neighborhoods neighbors_within(const core::Cell& cell_a, std::span<const Eigen::Vector3d> s, double cutoff) {
  cell_a.check_cutoff(cutoff, "neighbors_within: cutoff");
  const std::vector<detail::PairHit> hits = detail::pairs_within(cell_a, s, cutoff);
  std::vector<std::array<std::int32_t, 2>> pairs(hits.size());
  for (std::size_t k = 0; k < hits.size(); ++k) pairs[k] = {hits[k].i, hits[k].j};
  return neighborhoods_from_pairs(s.size(), pairs);
}

Neighborhoods neighbors_within(const PairedFrames& paired, double cutoff) {
  return neighbors_within(paired.cell_a, paired.su_a, cutoff);
}

}  // namespace creepkit::analysis
