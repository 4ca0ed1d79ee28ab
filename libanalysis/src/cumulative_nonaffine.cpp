#include "creepkit/analysis/cumulative_nonaffine.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace creepkit::analysis {

std::vector<double> cumulative_nonaffine(std::span<const double> t, std::span<const double> mean_d2, double rel_tol) {
  if (mean_d2.empty() || t.size() != mean_d2.size() + 1)
    throw std::invalid_argument("cumulative_nonaffine: needs K+1 times for K >= 1 interval means, got " +
                                std::to_string(t.size()) + " times and " + std::to_string(mean_d2.size()) + " means");
  const std::size_t K = mean_d2.size();
  for (std::size_t k = 0; k <= K; ++k)
    if (!std::isfinite(t[k])) throw std::invalid_argument("cumulative_nonaffine: non-finite time " + std::to_string(k));
  const double dt = (t[K] - t[0]) / static_cast<double>(K);
  if (!(dt > 0.0)) throw std::invalid_argument("cumulative_nonaffine: times must increase");
  std::vector<double> S(K + 1, 0.0);
  for (std::size_t k = 1; k <= K; ++k) {
    const double step = t[k] - t[k - 1];
    if (!(std::abs(step - dt) <= rel_tol * dt))
      throw std::invalid_argument("cumulative_nonaffine: interval " + std::to_string(k - 1) + " [" +
                                  std::to_string(t[k - 1]) + ", " + std::to_string(t[k]) + "] has length " +
                                  std::to_string(step) + ", not the uniform spacing " + std::to_string(dt) +
                                  " (S(t) is only defined on uniformly spaced consecutive frames)");
    if (!std::isfinite(mean_d2[k - 1]))
      throw std::invalid_argument("cumulative_nonaffine: non-finite mean D2 of interval " + std::to_string(k - 1));
    S[k] = S[k - 1] + mean_d2[k - 1];
  }
  return S;
}

}  // namespace creepkit::analysis
