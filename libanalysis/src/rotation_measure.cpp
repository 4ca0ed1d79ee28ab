#include "creepkit/analysis/rotation_measure.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace creepkit::analysis {

double vertex_rotation_angle(const Eigen::Quaterniond& q_a, const Eigen::Quaterniond& q_b) {
  const Eigen::Vector3d ua = q_a.normalized() * Eigen::Vector3d::UnitX();
  const Eigen::Vector3d ub = q_b.normalized() * Eigen::Vector3d::UnitX();
  return std::atan2(ua.cross(ub).norm(), ua.dot(ub));
}

double misorientation_angle(const Eigen::Quaterniond& q_a, const Eigen::Quaterniond& q_b) {
  const Eigen::Quaterniond a = q_a.normalized(), b = q_b.normalized();
  const Eigen::Quaterniond rel = b * a.conjugate();
  return 2.0 * std::atan2(rel.vec().norm(), std::abs(rel.w()));
}

namespace {
void check_same(std::size_t a, std::size_t b, const char* who) {
  if (a != b)
    throw std::invalid_argument(std::string(who) + ": " + std::to_string(a) + " orientations at t_a but " +
                                std::to_string(b) + " at t_b");
}
}  // namespace

std::vector<double> vertex_rotation_angles(std::span<const Eigen::Quaterniond> q_a,
                                           std::span<const Eigen::Quaterniond> q_b) {
  check_same(q_a.size(), q_b.size(), "vertex_rotation_angles");
  std::vector<double> out(q_a.size());
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = vertex_rotation_angle(q_a[i], q_b[i]);
  return out;
}

std::vector<double> misorientation_angles(std::span<const Eigen::Quaterniond> q_a,
                                          std::span<const Eigen::Quaterniond> q_b) {
  check_same(q_a.size(), q_b.size(), "misorientation_angles");
  std::vector<double> out(q_a.size());
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = misorientation_angle(q_a[i], q_b[i]);
  return out;
}

}  // namespace creepkit::analysis
