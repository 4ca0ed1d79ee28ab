#include "creepkit/analysis/local_rates.hpp"

#include "creepkit/analysis/rotation_measure.hpp"
#include "creepkit/analysis/statistics.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace creepkit::analysis {

MeanRates mean_rates(double t_a, double t_b, const AffineFitResult& fit, std::span<const Eigen::Quaterniond> q_a,
                     std::span<const Eigen::Quaterniond> q_b) {
  if (!(t_b > t_a))
    throw std::invalid_argument("mean_rates: t_b = " + std::to_string(t_b) + " must be > t_a = " + std::to_string(t_a));
  if (q_a.size() != q_b.size() || (!q_a.empty() && q_a.size() != fit.size()))
    throw std::invalid_argument("mean_rates: orientation arrays (" + std::to_string(q_a.size()) + ", " +
                                std::to_string(q_b.size()) + ") do not match the " + std::to_string(fit.size()) +
                                " fitted grains");
  MeanRates r;
  r.dt = t_b - t_a;
  r.t_mid = std::sqrt(t_a * t_b);
  r.rate_gamma = masked_mean(fit.gamma, fit.valid) / r.dt;
  r.rate_D = masked_mean(fit.D, fit.valid) / r.dt;
  for (const std::uint8_t v : fit.valid) r.n_valid += v ? 1 : 0;
  if (q_a.empty()) {
    r.rate_R = r.rate_misorientation = std::numeric_limits<double>::quiet_NaN();
  } else {
    r.rate_R = masked_mean(vertex_rotation_angles(q_a, q_b), fit.valid) / r.dt;
    r.rate_misorientation = masked_mean(misorientation_angles(q_a, q_b), fit.valid) / r.dt;
  }
  return r;
}

MeanRates mean_rates(const PairedFrames& p, const AffineFitResult& fit) {
  return mean_rates(p.t_a, p.t_b, fit, p.q_a, p.q_b);
}

}  // namespace creepkit::analysis
