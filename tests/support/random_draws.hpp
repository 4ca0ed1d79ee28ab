#pragma once
// Random vectors and quaternions drawn in a fixed order. `Eigen::Vector3d(u(rng), u(rng), u(rng))` leaves
// the order of the three draws to the compiler (GCC draws the last argument first, Clang the first), so a
// test's sample, and any tolerance tuned on it, would depend on the compiler. These draw in GCC's order
// (last component first), so the samples the tests were written against stay the same.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstdint>
#include <random>
#include <vector>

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

/// Lattice coordinates in [−0.2, 1.2)³ (some outside the cell) and unit quaternions of n grains, drawn
/// from one mt19937_64(seed) grain after grain: the grains of the small dynamics tests.
struct LatticeGrains {
  std::vector<Eigen::Vector3d> s;
  std::vector<Eigen::Quaterniond> q;
};
inline LatticeGrains draw_lattice_grains(int n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-0.2, 1.2);
  std::normal_distribution<double> g;
  LatticeGrains out{std::vector<Eigen::Vector3d>(static_cast<std::size_t>(n)),
                    std::vector<Eigen::Quaterniond>(static_cast<std::size_t>(n))};
  for (std::size_t i = 0; i < out.s.size(); ++i) {
    out.s[i] = draw_vector3(u, rng);
    out.q[i] = draw_quaternion(g, rng).normalized();
  }
  return out;
}

}  // namespace creepkit::test
