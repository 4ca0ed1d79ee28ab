#include "creepkit/analysis/correlation_field.hpp"
#include "creepkit/analysis/statistics.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace creepkit::analysis {

FieldMoments field_moments(std::span<const double> gamma, std::span<const std::uint8_t> valid) {
  if (gamma.size() != valid.size())
    throw std::invalid_argument("field_moments: " + std::to_string(gamma.size()) + " field values but " +
                                std::to_string(valid.size()) + " mask entries");
  FieldMoments m;
  for (std::size_t i = 0; i < gamma.size(); ++i)
    if (valid[i]) {
      m.finite = m.finite && std::isfinite(gamma[i]);
      ++m.n;
    }
  if (m.n == 0) return m;
  m.mean = masked_mean(gamma, valid);  // statistics.hpp: the same sum in index order
  double m2 = 0.0;
  for (std::size_t i = 0; i < gamma.size(); ++i)
    if (valid[i]) {
      const double y = gamma[i] - m.mean;
      m2 += y * y;
    }
  m.variance = m2 / static_cast<double>(m.n);
  const double floor = kCorrelationRoundOffFactor * std::numeric_limits<double>::epsilon() * m.mean * m.mean;
  m.varies = m.finite && m.n >= 2 && m.variance > 0.0 && m.variance > floor;
  return m;
}

}  // namespace creepkit::analysis
