#pragma once
// Random vectors and quaternions drawn in a fixed order. `Eigen::Vector3d(u(rng), u(rng), u(rng))` leaves
// the order of the three draws to the compiler (GCC draws the last argument first, Clang the first), so a
// test's sample, and any tolerance tuned on it, would depend on the compiler. These draw in GCC's order
// (last component first), so the samples the tests were written against stay the same.
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace creepkit::test {

template <class Dist, class Rng>
Eigen::Vector3d draw_vector3(Dist& d, Rng& rng) {
  const double z = d(rng);
  const double y = d(rng);
  const double x = d(rng);
  return {x, y, z};
}

/// (w, x, y, z) drawn z first, as Eigen::Quaterniond(d(rng), d(rng), d(rng), d(rng)) under GCC; not normalised.
template <class Dist, class Rng>
Eigen::Quaterniond draw_quaternion(Dist& d, Rng& rng) {
  const double z = d(rng);
  const double y = d(rng);
  const double x = d(rng);
  const double w = d(rng);
  return Eigen::Quaterniond(w, x, y, z);
}

}  // namespace creepkit::test
