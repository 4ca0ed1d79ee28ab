#pragma once
// The smallest rotation taking direction `from` onto direction `to`, for building test configurations.
//
// Eigen's Quaternion::FromTwoVectors does the same, but its branch for opposite vectors instantiates a
// JacobiSVD: measured with clang's -ftime-trace, that one instantiation was 4-5 CPU-seconds of each test
// translation unit that used it (about 15% of test_core's compile time in the sanitizer build).
#include <Eigen/Geometry>

#include <cmath>

namespace creepkit::test {

// Half-angle construction: for unit a, b with c = a·b, q = (cos θ/2, sin θ/2 n̂) with
// cos θ/2 = s/2, s = √(2(1 + c)), and sin θ/2 n̂ = (a × b)/s. For opposite directions (c ≈ −1) it turns by
// π about a direction perpendicular to `from`.
inline Eigen::Quaterniond rotation_between(const Eigen::Vector3d& from, const Eigen::Vector3d& to) {
  const Eigen::Vector3d a = from.normalized();
  const Eigen::Vector3d b = to.normalized();
  const double c = a.dot(b);
  if (c < -1.0 + 1e-12) {
    const Eigen::Vector3d n = a.unitOrthogonal();
    return Eigen::Quaterniond(0.0, n.x(), n.y(), n.z());
  }
  const double s = std::sqrt(2.0 * (1.0 + c));
  const Eigen::Vector3d v = a.cross(b) / s;
  return Eigen::Quaterniond(0.5 * s, v.x(), v.y(), v.z());
}

}  // namespace creepkit::test
