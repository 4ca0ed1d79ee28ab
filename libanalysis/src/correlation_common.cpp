#include "correlation_common.hpp"

#include "creepkit/analysis/correlation_field.hpp"
#include "creepkit/analysis/correlation_length.hpp"
#include "creepkit/core/format.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace creepkit::analysis::detail {

ValidField extract_valid_field(const char* who, const core::Cell& cell, std::span<const Eigen::Vector3d> s,
                               std::span<const double> gamma, std::span<const std::uint8_t> valid,
                               const RadialBins& bins) {
  if (s.size() != gamma.size() || s.size() != valid.size())
    throw std::invalid_argument(std::string(who) + ": " + std::to_string(s.size()) + " positions, " +
                                std::to_string(gamma.size()) + " field values, " + std::to_string(valid.size()) +
                                " mask entries");
  if (bins.count < 1) throw std::invalid_argument(std::string(who) + ": no output bins");
  const double half = 0.5 * cell.min_width();
  if (bins.r_max() > half * (1.0 + 1e-12))
    throw std::invalid_argument(std::string(who) + ": r_max = " + std::to_string(bins.r_max()) +
                                " [d_p] exceeds w_min/2 = " + std::to_string(half) +
                                " [d_p] of this cell (separations would not be unique minimum images)");
  ValidField f;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (!valid[i]) continue;
    if (!std::isfinite(gamma[i]) || !s[i].allFinite())
      throw std::invalid_argument(std::string(who) + ": non-finite value or position of valid grain " +
                                  std::to_string(i));
    f.s.push_back(s[i]);
    f.g.push_back(gamma[i]);
  }
  if (f.g.size() < 2)
    throw std::invalid_argument(std::string(who) + ": needs >= 2 valid grains, got " + std::to_string(f.g.size()));
  const FieldMoments m = field_moments(gamma, valid);
  if (!m.varies)
    throw std::invalid_argument(std::string(who) + ": the field has no variance above round-off over the valid grains "
                                "(variance " + core::format_number(m.variance, 3) + ", mean " + core::format_number(m.mean, 3) +
                                "; correlation_field.hpp)");
  double sum2 = 0.0;
  for (double g : f.g) sum2 += g * g;
  f.mean = m.mean;
  f.mean_square = sum2 / static_cast<double>(f.g.size());
  f.variance = m.variance;
  return f;
}

CorrelationResult finish_correlation(const RadialBins& bins, const ValidField& f, const std::vector<double>& sum_gg,
                                     const std::vector<double>& count, const std::vector<std::uint8_t>& direct) {
  CorrelationResult res;
  const std::size_t nb = static_cast<std::size_t>(bins.count);
  res.r.resize(nb);
  res.C.resize(nb);
  res.pair_count = count;
  res.direct = direct;
  res.mean = f.mean;
  res.mean_square = f.mean_square;
  res.n_valid = static_cast<std::int64_t>(f.g.size());
  res.r_max = bins.r_max();
  const double var = f.variance;
  for (std::size_t k = 0; k < nb; ++k) {
    res.r[k] = bins.centre(static_cast<int>(k));
    res.C[k] = count[k] > 0.5 ? (sum_gg[k] / count[k] - f.mean * f.mean) / var
                              : std::numeric_limits<double>::quiet_NaN();
  }
  const CorrelationLength xi = correlation_length(res.r, res.C, res.r_max);
  res.xi = xi.xi;
  res.xi_found = xi.found;
  return res;
}

}  // namespace creepkit::analysis::detail
