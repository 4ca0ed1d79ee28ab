#include "creepkit/analysis/correlation_length.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace creepkit::analysis {

CorrelationLength correlation_length(std::span<const double> r, std::span<const double> C, double r_limit) {
  if (r.size() != C.size())
    throw std::invalid_argument("correlation_length: " + std::to_string(r.size()) + " radii but " +
                                std::to_string(C.size()) + " values");
  double r_prev = 0.0, c_prev = 1.0;
  for (std::size_t k = 0; k < r.size(); ++k) {
    if (std::isnan(C[k])) continue;
    if (C[k] <= 0.0) {
      return {r_prev + c_prev * (r[k] - r_prev) / (c_prev - C[k]), true};
    }
    r_prev = r[k];
    c_prev = C[k];
  }
  return {r_limit, false};
}

}  // namespace creepkit::analysis
