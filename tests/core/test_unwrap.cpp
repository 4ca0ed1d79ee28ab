// creepkit::core::unwrap_images: the minimum image of the lattice displacement between two stored frames,
// in a cell that strains between them; refusals instead of undefined behaviour for every bad number.
#include "creepkit/core/unwrap.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <cmath>
#include <limits>

using creepkit::core::Cell;
using creepkit::core::unwrap_images;
using Eigen::Matrix3d;
using Eigen::Vector3d;
using Eigen::Vector3i;
using ::testing::HasSubstr;

namespace {

Cell sheared_cell(double shear) {
  Matrix3d h;
  h << 10.0, shear, 1.0, 0.5, 9.0, -0.8, 0.3, 0.7, 11.0;  // general: neither triangular nor symmetric
  return Cell::from_h(h);
}

}  // namespace

TEST(UnwrapImages, CountsBoundaryCrossingsInLatticeCoordinatesOfTheNewCell) {
  // The cell shears by 4 between the frames: lattice coordinates do not see it, only the grains' own motion.
  const Cell c1 = sheared_cell(5.0);
  const std::vector<Vector3d> s0 = {{0.95, 0.5, 0.02}, {0.5, 0.5, 0.5}, {0.01, 0.99, 0.6}};
  const std::vector<Vector3d> s1 = {{0.03, 0.5, 0.98}, {0.52, 0.49, 0.5}, {0.97, 0.02, 0.6}};
  const std::vector<Vector3i> i0 = {{1, 0, -2}, {0, 0, 0}, {-1, 3, 0}};
  const auto u = unwrap_images(s0, i0, s1, c1);
  ASSERT_FALSE(u.failure.has_value()) << u.failure->problem;
  EXPECT_EQ(u.image, (std::vector<Vector3i>{{2, 0, -3}, {0, 0, 0}, {-2, 4, 0}}));
  for (std::size_t i = 0; i < s0.size(); ++i) {
    const Vector3d step = (s1[i] + u.image[i].cast<double>()) - (s0[i] + i0[i].cast<double>());
    EXPECT_LT(step.cwiseAbs().maxCoeff(), 0.1) << "unwrapped coordinates move by the minimum image, grain " << i;
  }
}

TEST(UnwrapImages, RefusesAMinimumImageDisplacementAboveAQuarterOfTheSmallestWidth) {
  const Cell c = sheared_cell(0.0);
  const double w = c.min_width();
  // Grain 1 moves 0.24 w (accepted), grains 2 and 3 move 0.26 w (refused: the first one is reported).
  int a = 0;
  c.widths().minCoeff(&a);
  const Vector3d dir = c.h_inv().row(a).transpose().normalized();  // across the narrowest pair of faces
  auto moved = [&](double f) -> Vector3d { return Vector3d(0.5, 0.5, 0.5) + c.to_lattice(f * w * dir); };
  const std::vector<Vector3d> s0(4, Vector3d(0.5, 0.5, 0.5));
  const std::vector<Vector3d> s1 = {s0[0], moved(0.24), moved(0.26), moved(0.3)};
  const std::vector<Vector3i> zero(4, Vector3i::Zero());
  const auto ok = unwrap_images({s0[0], s0[1]}, {zero[0], zero[1]}, {s1[0], s1[1]}, c);
  EXPECT_FALSE(ok.failure.has_value());
  const auto u = unwrap_images(s0, zero, s1, c);
  ASSERT_TRUE(u.failure.has_value());
  EXPECT_EQ(u.failure->grain, 2u);
  EXPECT_THAT(u.failure->problem, HasSubstr("w_min/4"));
  EXPECT_THAT(u.failure->problem, HasSubstr("minimum image"));
  EXPECT_TRUE(u.image.empty());
}

TEST(UnwrapImages, BadNumbersAreRefusedBeforeAnyConversionToInt) {
  const Cell c = sheared_cell(2.0);
  const double inf = std::numeric_limits<double>::infinity(), nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<Vector3d> s0 = {{0.5, 0.5, 0.5}};
  const std::vector<Vector3i> i0 = {Vector3i::Zero()};
  for (const Vector3d& bad : {Vector3d(nan, 0.5, 0.5), Vector3d(0.5, inf, 0.5), Vector3d(0.5, 0.5, -inf)}) {
    const auto u = unwrap_images(s0, i0, {bad}, c);
    ASSERT_TRUE(u.failure.has_value());
    EXPECT_THAT(u.failure->problem, HasSubstr("non-finite"));
  }
  for (double huge : {1e300, -3e9, 2.5e6}) {  // round(Δs) would overflow int, or come close to it
    const auto u = unwrap_images(s0, i0, {Vector3d(0.5, huge, 0.5)}, c);
    ASSERT_TRUE(u.failure.has_value()) << huge;
    EXPECT_THAT(u.failure->problem, HasSubstr("lattice vectors"));
  }
  // A counter pushed past the int32 range by one more crossing.
  const int top = std::numeric_limits<int>::max();
  const auto u = unwrap_images({{0.02, 0.5, 0.5}}, {Vector3i(top, 0, 0)}, {{0.98, 0.5, 0.5}}, c);
  EXPECT_FALSE(u.failure.has_value()) << "down across the boundary: top − 1 fits";
  const auto v = unwrap_images({{0.98, 0.5, 0.5}}, {Vector3i(top, 0, 0)}, {{0.02, 0.5, 0.5}}, c);
  ASSERT_TRUE(v.failure.has_value());
  EXPECT_THAT(v.failure->problem, HasSubstr("int32"));
  EXPECT_THROW(unwrap_images(s0, {}, s0, c), std::invalid_argument);
  EXPECT_THROW(unwrap_images(s0, i0, {}, c), std::invalid_argument);
}
