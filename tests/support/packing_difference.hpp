#pragma once
// How far apart two states of the same grains are: the cell, the unwrapped positions and the orientations
// (a quaternion and its negative are one rotation). For round trips through other programs' files.
// Positions are compared relative to the packing's largest length (its cell or its farthest unwrapped
// grain): a cell that comes back to 1 ulp moves a grain at r^u by about 1 ulp of |r^u|.
#include "creepkit/core/state.hpp"

#include <Eigen/Core>

#include <algorithm>
#include <stdexcept>

namespace creepkit::test {

struct PackingDifference {
  double cell = 0.0;         ///< ‖h_a − h_b‖ / ‖h_a‖ (Frobenius)
  double position = 0.0;     ///< max_i |h_a s^u_a,i − h_b s^u_b,i| / L, L = max(‖h_a‖, max_i |h_a s^u_a,i|)
  double position_abs = 0.0; ///< max_i |h_a s^u_a,i − h_b s^u_b,i| [d_p]
  double orientation = 0.0;  ///< max_i min(‖q_a,i − q_b,i‖, ‖q_a,i + q_b,i‖)
};

inline PackingDifference packing_difference(const core::State& a, const core::State& b) {
  if (a.size() != b.size()) throw std::invalid_argument("packing_difference: the states differ in size");
  PackingDifference d;
  d.cell = (a.cell.h() - b.cell.h()).norm() / a.cell.h().norm();
  double length = a.cell.h().norm();
  for (std::size_t i = 0; i < a.size(); ++i) {
    const Eigen::Vector3d ra = a.cell.to_cartesian(a.s_unwrapped[i]), rb = b.cell.to_cartesian(b.s_unwrapped[i]);
    d.position_abs = std::max(d.position_abs, (ra - rb).norm());
    length = std::max(length, ra.norm());
    d.orientation = std::max(d.orientation, std::min((a.q[i].coeffs() - b.q[i].coeffs()).norm(),
                                                     (a.q[i].coeffs() + b.q[i].coeffs()).norm()));
  }
  d.position = d.position_abs / length;
  return d;
}

}  // namespace creepkit::test
