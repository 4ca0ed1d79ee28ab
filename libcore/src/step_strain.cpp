#include "creepkit/core/step_strain.hpp"

#include "creepkit/core/format.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace creepkit::core {

void validate_step_strain(double eps) {
  if (!std::isfinite(eps) || !(std::abs(eps) < kMaxStepStrain))
    throw std::invalid_argument("step strain eps_xx = " + format_number(eps) + " must be finite with |eps_xx| < " +
                                format_number(kMaxStepStrain) + " (dimensionless; compressive < 0)");
}

Cell step_strained_cell(const Cell& cell, double eps) {
  validate_step_strain(eps);
  if (eps == 0.0) return cell;
  Eigen::Matrix3d h = cell.h();
  h.row(0) *= 1.0 + eps;
  return Cell::from_h(h);
}

State step_strain_xx(const State& state, double eps) {
  State out = state;
  out.cell = step_strained_cell(state.cell, eps);
  return out;
}

}  // namespace creepkit::core
