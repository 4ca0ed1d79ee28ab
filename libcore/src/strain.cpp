#include "creepkit/core/strain.hpp"

#include "creepkit/core/cell.hpp"

#include <cmath>

namespace creepkit::core {

StrainInvariants strain_invariants(const Eigen::Matrix3d& E_in) {
  StrainInvariants r;
  r.E = 0.5 * (E_in + E_in.transpose());
  r.eps_v = r.E.trace() / 3.0;
  r.deviator = r.E - r.eps_v * Eigen::Matrix3d::Identity();
  const double ee = r.deviator.squaredNorm();
  r.gamma = std::sqrt(1.5 * ee);
  r.von_mises = std::sqrt(ee * 2.0 / 3.0);
  r.eps_xx = r.E(0, 0);
  r.eps_transverse = r.E(1, 1) + r.E(2, 2);
  return r;
}

Eigen::Matrix3d green_lagrange(const Eigen::Matrix3d& F) {
  Eigen::Matrix3d C = F.transpose() * F;
  return 0.5 * (C - Eigen::Matrix3d::Identity());
}

CellStrain cell_strain(const Cell& cell, const Cell& ref) {
  CellStrain r;
  // C = h_ref⁻ᵀ g h_ref⁻¹ with g = hᵀh: gauge-independent in the current cell.
  const Eigen::Matrix3d C = ref.h_inv().transpose() * cell.metric() * ref.h_inv();
  const Eigen::Matrix3d E = 0.5 * (C - Eigen::Matrix3d::Identity());
  static_cast<StrainInvariants&>(r) = strain_invariants(E);
  r.F = cell.h() * ref.h_inv();
  r.volume_ratio = cell.volume() / ref.volume();
  return r;
}

}  // namespace creepkit::core
