#include "creepkit/analysis/density_histogram.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace creepkit::analysis {

DensityHistogram density_histogram(std::span<const double> x, std::span<const std::uint8_t> valid, int bins,
                                   double half_width_std) {
  if (bins < 1) throw std::invalid_argument("density_histogram: bins = " + std::to_string(bins) + " must be >= 1");
  if (!(half_width_std > 0.0))
    throw std::invalid_argument("density_histogram: half width = " + std::to_string(half_width_std) +
                                " standard deviations must be > 0");
  const MeanStd ms = masked_mean_std(x, valid);
  if (!(ms.std > 0.0)) throw std::invalid_argument("density_histogram: zero standard deviation (constant sample)");
  DensityHistogram h;
  h.mean = ms.mean;
  h.std = ms.std;
  h.n = ms.n;
  const double lo = ms.mean - half_width_std * ms.std, hi = ms.mean + half_width_std * ms.std;
  const double dx = (hi - lo) / bins;
  h.edges.resize(static_cast<std::size_t>(bins) + 1);
  for (int b = 0; b <= bins; ++b) h.edges[static_cast<std::size_t>(b)] = lo + dx * b;
  h.edges.back() = hi;
  h.count.assign(static_cast<std::size_t>(bins), 0);
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!valid[i]) continue;
    if (!(x[i] >= lo && x[i] <= hi)) {
      ++h.n_outside;
      continue;
    }
    int b = static_cast<int>(std::floor((x[i] - lo) / dx));
    if (b >= bins) b = bins - 1;  // x == hi
    if (b < 0) b = 0;
    ++h.count[static_cast<std::size_t>(b)];
  }
  h.density.resize(static_cast<std::size_t>(bins));
  for (std::size_t b = 0; b < h.count.size(); ++b)
    h.density[b] = static_cast<double>(h.count[b]) / (static_cast<double>(h.n) * dx);
  return h;
}

}  // namespace creepkit::analysis
