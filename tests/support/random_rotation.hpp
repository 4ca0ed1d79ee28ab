#pragma once
// A uniformly random rotation for geometric tests (normalised Gaussian quaternion).
#include "support/random_draws.hpp"

#include <Eigen/Geometry>

#include <random>

namespace creepkit::test {

inline Eigen::Matrix3d random_rotation(std::mt19937_64& rng) {
  std::normal_distribution<double> g;
  Eigen::Quaterniond q = creepkit::test::draw_quaternion(g, rng);
  q.normalize();
  return q.toRotationMatrix();
}

}  // namespace creepkit::test
