#include "creepkit/analysis/levenberg_marquardt.hpp"

#include <Eigen/Cholesky>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace creepkit::analysis {

LmResult levenberg_marquardt(const LmModel& model, const Eigen::VectorXd& x0, const LmOptions& opt) {
  if (x0.size() == 0 || !x0.allFinite())
    throw std::invalid_argument("levenberg_marquardt: start point must be non-empty and finite");
  LmResult res;
  res.x = x0;
  model(res.x, res.residual, res.jacobian);
  const Eigen::Index m = res.residual.size(), n = x0.size();
  if (m < n || res.jacobian.rows() != m || res.jacobian.cols() != n)
    throw std::invalid_argument("levenberg_marquardt: model returned " + std::to_string(m) + " residuals and a " +
                                std::to_string(res.jacobian.rows()) + "x" + std::to_string(res.jacobian.cols()) +
                                " Jacobian for " + std::to_string(n) + " parameters (need m >= n)");
  if (!res.residual.allFinite() || !res.jacobian.allFinite())
    throw std::invalid_argument("levenberg_marquardt: non-finite residual or Jacobian at the start point");
  res.cost = res.residual.squaredNorm();
  double lambda = opt.lambda_init;
  Eigen::VectorXd r_new;
  Eigen::MatrixXd J_new;
  for (res.iterations = 0; res.iterations < opt.max_iterations; ++res.iterations) {
    if (res.cost == 0.0) {
      res.status = LmStatus::kZeroResidual;
      res.converged = true;
      return res;
    }
    const Eigen::MatrixXd A = res.jacobian.transpose() * res.jacobian;
    const Eigen::VectorXd g = res.jacobian.transpose() * res.residual;
    Eigen::VectorXd diag = A.diagonal();
    const double dmax = std::max(diag.maxCoeff(), 1e-300);
    for (Eigen::Index k = 0; k < n; ++k) diag(k) = std::max(diag(k), 1e-12 * dmax);
    Eigen::MatrixXd Ad = A;
    Ad.diagonal() += lambda * diag;
    const Eigen::LDLT<Eigen::MatrixXd> ldlt(Ad);
    Eigen::VectorXd step;
    bool ok = ldlt.info() == Eigen::Success;
    if (ok) {
      step = ldlt.solve(-g);
      ok = step.allFinite();
    }
    if (ok) {
      const Eigen::VectorXd x_new = res.x + step;
      model(x_new, r_new, J_new);
      const double c_new = r_new.allFinite() && J_new.allFinite() ? r_new.squaredNorm() : INFINITY;
      if (c_new < res.cost) {
        const double drop = (res.cost - c_new) / res.cost;
        res.x = x_new;
        res.residual = r_new;
        res.jacobian = J_new;
        res.cost = c_new;
        lambda = std::max(lambda / 10.0, 1e-15);
        if (step.norm() <= opt.x_tol * (res.x.norm() + opt.x_tol)) {
          res.status = LmStatus::kSmallStep;
          res.converged = true;
          ++res.iterations;
          return res;
        }
        if (drop <= opt.f_tol) {
          res.status = LmStatus::kSmallCostChange;
          res.converged = true;
          ++res.iterations;
          return res;
        }
        continue;
      }
      if (step.norm() <= opt.x_tol * (res.x.norm() + opt.x_tol)) {
        res.status = LmStatus::kSmallStep;  // even the shortest step cannot lower the cost: at the optimum
        res.converged = true;
        ++res.iterations;
        return res;
      }
    }
    lambda *= 10.0;
    if (lambda > 1e16) {
      res.status = LmStatus::kStalled;
      const double gn = (res.jacobian.transpose() * res.residual).norm();
      res.converged = gn <= 1e-6 * res.jacobian.norm() * res.residual.norm();
      ++res.iterations;
      return res;
    }
  }
  res.status = LmStatus::kMaxIterations;
  res.converged = false;
  return res;
}

}  // namespace creepkit::analysis
