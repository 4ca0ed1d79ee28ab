#include "creepkit/analysis/gaussian_fit.hpp"

#include "creepkit/analysis/levenberg_marquardt.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace creepkit::analysis {

double gaussian_density(double x, double mu, double w) {
  const double z = (x - mu) / w;
  return std::exp(-0.5 * z * z) / (std::sqrt(2.0 * std::numbers::pi) * w);
}

GaussianFit fit_gaussian(const DensityHistogram& h) {
  const Eigen::Index m = static_cast<Eigen::Index>(h.bins());
  if (m < 3) throw std::invalid_argument("fit_gaussian: histogram has " + std::to_string(m) + " bins, needs >= 3");
  Eigen::VectorXd xc(m), rho(m), sw(m);
  for (Eigen::Index b = 0; b < m; ++b) {
    const std::size_t k = static_cast<std::size_t>(b);
    xc(b) = h.centre(k);
    rho(b) = h.density[k];
    sw(b) = 1.0 / std::sqrt(static_cast<double>(std::max<std::int64_t>(h.count[k], 1)));
  }
  const LmModel model = [&](const Eigen::VectorXd& p, Eigen::VectorXd& r, Eigen::MatrixXd& J) {
    const double mu = p(0), w = std::exp(p(1));
    r.resize(m);
    J.resize(m, 2);
    for (Eigen::Index b = 0; b < m; ++b) {
      const double z = (xc(b) - mu) / w;
      const double pb = gaussian_density(xc(b), mu, w);
      r(b) = sw(b) * (pb - rho(b));
      J(b, 0) = sw(b) * pb * z / w;           // ∂p/∂μ
      J(b, 1) = sw(b) * pb * (z * z - 1.0);   // ∂p/∂ln w
    }
  };
  Eigen::VectorXd x0(2);
  x0 << h.mean, std::log(h.std);
  const LmResult lm = levenberg_marquardt(model, x0);
  GaussianFit f;
  f.mu = lm.x(0);
  f.w = std::exp(lm.x(1));
  f.converged = lm.converged;
  f.iterations = lm.iterations;
  double ss = 0.0;
  for (Eigen::Index b = 0; b < m; ++b) {
    const double d = gaussian_density(xc(b), f.mu, f.w) - rho(b);
    ss += d * d;
  }
  f.rms = std::sqrt(ss / static_cast<double>(m));
  return f;
}

}  // namespace creepkit::analysis
