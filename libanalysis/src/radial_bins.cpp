#include "creepkit/analysis/radial_bins.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace creepkit::analysis {

RadialBins make_radial_bins(double bin_width, double r_max) {
  if (!std::isfinite(bin_width) || !(bin_width > 0.0))
    throw std::invalid_argument("make_radial_bins: bin width = " + std::to_string(bin_width) + " [d_p] must be > 0");
  if (!std::isfinite(r_max) || !(r_max >= bin_width))
    throw std::invalid_argument("make_radial_bins: r_max = " + std::to_string(r_max) + " [d_p] must be >= the bin width " +
                                std::to_string(bin_width) + " [d_p]");
  RadialBins b;
  b.width = bin_width;
  b.count = static_cast<int>(std::floor(r_max / bin_width * (1.0 + 1e-9)));
  return b;
}

double max_correlation_radius(const core::Cell& cell) { return 0.5 * cell.min_width(); }

}  // namespace creepkit::analysis
