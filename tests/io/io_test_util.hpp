#pragma once
// Helpers shared by the creepkit::io tests: synthetic frames with fixed seeds, temp paths.
#include "creepkit/core/frame.hpp"
#include "support/random_draws.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <filesystem>
#include <random>
#include <string>
#include <unistd.h>

namespace creepkit::test {

/// A fresh path under the system temp dir, unique per process and name.
inline std::filesystem::path temp_path(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("creepkit_io_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto p = dir / name;
  std::filesystem::remove(p);
  return p;
}

/// A random symmetric positive-definite metric near a cube of side L.
inline Eigen::Matrix3d random_metric(std::mt19937_64& rng, double L) {
  std::uniform_real_distribution<double> u(-0.15, 0.15);
  Eigen::Matrix3d a = Eigen::Matrix3d::Identity() * L;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) a(r, c) += L * u(rng);
  return a.transpose() * a;
}

/// A general-gauge h: a random proper rotation times a random upper-triangular matrix.
inline Eigen::Matrix3d random_general_h(std::mt19937_64& rng, double L) {
  std::normal_distribution<double> g(0.0, 1.0);
  Eigen::Quaterniond q = creepkit::test::draw_quaternion(g, rng);
  q.normalize();
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  Eigen::Matrix3d t;
  t << L * (1 + u(rng)), L * u(rng), L * u(rng), 0, L * (1 + u(rng)), L * u(rng), 0, 0, L * (1 + u(rng));
  return q.toRotationMatrix() * t;
}

/// A frame of n grains with ids 10, 13, 16, … (sorted), random wrapped positions (a few unwrapped ones
/// outside the cell), random quaternions with one fixed asymmetric one, image counters in [-2, 2],
/// and (if with_contacts) random contacts with i < j.
inline core::Frame random_frame(std::mt19937_64& rng, const core::Cell& cell, int n, std::int64_t step,
                                bool with_contacts) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> g(0.0, 1.0);
  std::uniform_int_distribution<int> im(-2, 2);
  core::Frame f;
  f.step = step;
  f.time = 0.001 * static_cast<double>(step) + 0.1;
  f.cell = cell;
  f.kind = static_cast<std::uint8_t>(step % 16);
  for (int i = 0; i < n; ++i) {
    Eigen::Vector3d s = creepkit::test::draw_vector3(u, rng);
    if (i % 7 == 3) s += Eigen::Vector3d(1.5, -2.25, 0.75);  // unwrapped
    f.position.push_back(cell.to_cartesian(s));
    Eigen::Quaterniond q = creepkit::test::draw_quaternion(g, rng);
    if (i == 0) q = Eigen::Quaterniond(0.9, 0.3, -0.2, 0.25);  // asymmetric: every component distinct
    q.normalize();
    f.orientation.push_back(q);
    f.id.push_back(10 + 3 * i);
    {
      const int iz = im(rng), iy = im(rng), ix = im(rng);  // in order (GCC's order of the former arguments)
      f.image.emplace_back(ix, iy, iz);
    }
  }
  if (with_contacts) {
    std::vector<core::Contact> cs;
    std::uniform_int_distribution<int> pick(0, n - 1);
    for (int k = 0; k < 2 * n; ++k) {
      int i = pick(rng), j = pick(rng);
      if (i == j) continue;
      if (i > j) std::swap(i, j);
      core::Contact c;
      c.i = i;
      c.j = j;
      c.volume = 1e-4 * u(rng);
      c.force = creepkit::test::draw_vector3(g, rng);
      cs.push_back(c);
    }
    f.contacts = cs;
  }
  return f;
}

}  // namespace creepkit::test
