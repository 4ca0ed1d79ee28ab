#pragma once
// A small Levenberg–Marquardt least-squares solver on Eigen (Marquardt's diagonal scaling):
// minimise Σ_k r_k(x)² by steps (JᵀJ + λ diag(JᵀJ)) δ = −Jᵀr, solved with Eigen's LDLT. λ is divided by
// 10 after an accepted step and multiplied by 10 after a rejected one. Units are the caller's.
// Used by the Gaussian fit (gaussian_fit.hpp) and the creep-law fit (creep_fit.hpp).
#include <Eigen/Core>

#include <functional>

namespace creepkit::analysis {

struct LmOptions {
  int max_iterations = 500;   ///< accepted + rejected steps
  double x_tol = 1e-12;       ///< converged when |δ| ≤ x_tol (|x| + x_tol)
  double f_tol = 1e-14;       ///< converged when an accepted step lowers the cost by ≤ f_tol relative
  double lambda_init = 1e-3;  ///< initial damping (relative to diag(JᵀJ))
};

enum class LmStatus { kSmallStep, kSmallCostChange, kZeroResidual, kStalled, kMaxIterations, kNonFinite };

struct LmResult {
  Eigen::VectorXd x;          ///< parameters at the optimum
  Eigen::VectorXd residual;   ///< r(x)
  Eigen::MatrixXd jacobian;   ///< J(x) = ∂r/∂x
  double cost = 0.0;          ///< Σ r² at x
  int iterations = 0;
  LmStatus status = LmStatus::kMaxIterations;
  bool converged = false;     ///< true for kSmallStep, kSmallCostChange, kZeroResidual, and kStalled with
                              ///< a gradient |Jᵀr| ≤ 1e-6 |J| |r| (no descent possible at round-off)
};

/// Residual model: fill r (size m) and J (m × n) at x. Must not throw for finite x; non-finite values
/// make the step be rejected.
using LmModel = std::function<void(const Eigen::VectorXd& x, Eigen::VectorXd& r, Eigen::MatrixXd& J)>;

/// Throws std::invalid_argument if x0 is empty or not finite, or the model returns r, J of
/// inconsistent size or non-finite values at x0.
LmResult levenberg_marquardt(const LmModel& model, const Eigen::VectorXd& x0, const LmOptions& options = {});

}  // namespace creepkit::analysis
