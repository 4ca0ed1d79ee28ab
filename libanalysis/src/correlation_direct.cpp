#include "creepkit/analysis/correlation_direct.hpp"

#include "correlation_common.hpp"
#include "pair_candidates.hpp"

#include <algorithm>
#include <cmath>

namespace creepkit::analysis {

CorrelationResult correlation_direct(const core::Cell& cell, std::span<const Eigen::Vector3d> s,
                                     std::span<const double> gamma, std::span<const std::uint8_t> valid,
                                     const RadialBins& bins) {
  const detail::ValidField f = detail::extract_valid_field("correlation_direct", cell, s, gamma, valid, bins);
  const std::int64_t n = static_cast<std::int64_t>(f.g.size());
  const int nbins = bins.count;
  const double rmax2 = bins.r_max() * bins.r_max();
  const double inv_w = 1.0 / bins.width;
  const Eigen::Matrix3d g = cell.metric();
  constexpr std::int64_t kBlock = 64;
  const std::int64_t nblk = (n + kBlock - 1) / kBlock;
  std::vector<double> part_gg(static_cast<std::size_t>(nblk * nbins), 0.0);
  std::vector<double> part_n(static_cast<std::size_t>(nblk * nbins), 0.0);
#pragma omp parallel for schedule(dynamic, 1)
  for (std::int64_t b = 0; b < nblk; ++b) {
    double* pg = part_gg.data() + b * nbins;
    double* pn = part_n.data() + b * nbins;
    const std::int64_t hi = std::min(n, (b + 1) * kBlock);
    for (std::int64_t i = b * kBlock; i < hi; ++i) {
      const Eigen::Vector3d si = f.s[static_cast<std::size_t>(i)];
      const double gi = f.g[static_cast<std::size_t>(i)];
      for (std::int64_t j = i + 1; j < n; ++j) {
        Eigen::Vector3d d = f.s[static_cast<std::size_t>(j)] - si;
        for (int k = 0; k < 3; ++k) d(k) -= detail::round_nearest(d(k));
        const double r2 = d.dot(g * d);
        if (!(r2 < rmax2)) continue;
        const int k = std::min(nbins - 1, static_cast<int>(std::sqrt(r2) * inv_w));
        pg[k] += 2.0 * gi * f.g[static_cast<std::size_t>(j)];  // ordered pairs (i,j) and (j,i)
        pn[k] += 2.0;
      }
    }
  }
  std::vector<double> sum_gg(static_cast<std::size_t>(nbins), 0.0), cnt(static_cast<std::size_t>(nbins), 0.0);
  for (std::int64_t b = 0; b < nblk; ++b)
    for (int k = 0; k < nbins; ++k) {
      sum_gg[static_cast<std::size_t>(k)] += part_gg[static_cast<std::size_t>(b * nbins + k)];
      cnt[static_cast<std::size_t>(k)] += part_n[static_cast<std::size_t>(b * nbins + k)];
    }
  return detail::finish_correlation(bins, f, sum_gg, cnt, std::vector<std::uint8_t>(static_cast<std::size_t>(nbins), 1));
}

}  // namespace creepkit::analysis
