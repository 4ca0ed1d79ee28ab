#include "creepkit/analysis/statistics.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace creepkit::analysis {
namespace {
void check_sizes(std::span<const double> x, std::span<const std::uint8_t> valid, const char* who) {
  if (x.size() != valid.size())
    throw std::invalid_argument(std::string(who) + ": " + std::to_string(x.size()) + " values but " +
                                std::to_string(valid.size()) + " mask entries");
}
}  // namespace

double masked_mean(std::span<const double> x, std::span<const std::uint8_t> valid) {
  check_sizes(x, valid, "masked_mean");
  double s = 0.0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < x.size(); ++i)
    if (valid[i]) {
      s += x[i];
      ++n;
    }
  if (n == 0) throw std::invalid_argument("masked_mean: no valid entries");
  return s / static_cast<double>(n);
}

MeanStd masked_mean_std(std::span<const double> x, std::span<const std::uint8_t> valid) {
  check_sizes(x, valid, "masked_mean_std");
  MeanStd r;
  r.mean = masked_mean(x, valid);
  double m2 = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i)
    if (valid[i]) {
      const double y = x[i] - r.mean;
      m2 += y * y;
      ++r.n;
    }
  if (r.n < 2) throw std::invalid_argument("masked_mean_std: needs at least 2 valid entries, got " + std::to_string(r.n));
  r.std = std::sqrt(m2 / static_cast<double>(r.n - 1));
  return r;
}

double non_gaussian_alpha(std::span<const double> x, std::span<const std::uint8_t> valid) {
  check_sizes(x, valid, "non_gaussian_alpha");
  const double m = masked_mean(x, valid);
  double m2 = 0.0, m4 = 0.0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < x.size(); ++i)
    if (valid[i]) {
      const double y = x[i] - m, y2 = y * y;
      m2 += y2;
      m4 += y2 * y2;
      ++n;
    }
  if (n < 2) throw std::invalid_argument("non_gaussian_alpha: needs at least 2 valid entries");
  m2 /= static_cast<double>(n);
  m4 /= static_cast<double>(n);
  if (!(m2 > 0.0)) throw std::invalid_argument("non_gaussian_alpha: zero variance");
  return m4 / (3.0 * m2 * m2) - 1.0;
}

}  // namespace creepkit::analysis
