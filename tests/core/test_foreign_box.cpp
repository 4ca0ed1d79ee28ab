// Boxes of other programs (core/foreign_box.hpp) against answers built the other way round: the bounding
// box LAMMPS writes for a known cell, and the lengths and angles of known lattice vectors.
#include "creepkit/core/foreign_box.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <cmath>
#include <numbers>

using creepkit::core::Cell;
using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

namespace {

Eigen::Matrix<double, 6, 1> dims(double a, double b, double c, double al, double be, double ga) {
  Eigen::Matrix<double, 6, 1> d;
  d << a, b, c, al, be, ga;
  return d;
}

double angle_deg(const Eigen::Vector3d& u, const Eigen::Vector3d& v) {
  return std::acos(u.dot(v) / (u.norm() * v.norm())) * 180.0 / std::numbers::pi;
}

}  // namespace

TEST(LammpsBox, BoundingBoxOfAKnownCellGivesTheCellBack) {
  const double lx = 2.0, ly = 3.0, lz = 4.0, xy = 0.5, xz = -0.75, yz = 0.25;
  const Eigen::Vector3d lo(1.0, -2.0, 0.5);
  // LAMMPS writes the bounding box: xlo_bound = xlo + min(0, xy, xz, xy + xz), xhi_bound = xhi + max(...).
  Eigen::Matrix<double, 3, 2> b;
  b << lo(0) + std::min({0.0, xy, xz, xy + xz}), lo(0) + lx + std::max({0.0, xy, xz, xy + xz}),  //
      lo(1) + std::min(0.0, yz), lo(1) + ly + std::max(0.0, yz),                                //
      lo(2), lo(2) + lz;
  const creepkit::core::LammpsBox box = creepkit::core::lammps_box_from_bounds(b, {xy, xz, yz}, 2.0);
  Eigen::Matrix3d want;
  want << lx, xy, xz, 0.0, ly, yz, 0.0, 0.0, lz;
  EXPECT_LT((box.cell.h() - 2.0 * want).norm(), 1e-14);
  EXPECT_LT((box.origin - lo).norm(), 1e-15);
}

TEST(LammpsBox, OrthogonalBoundsAreTheCell) {
  Eigen::Matrix<double, 3, 2> b;
  b << -1.0, 1.0, 0.0, 3.0, 2.0, 6.0;
  const auto box = creepkit::core::lammps_box_from_bounds(b, Eigen::Vector3d::Zero());
  EXPECT_EQ(box.cell.h(), Eigen::Vector3d(2.0, 3.0, 4.0).asDiagonal().toDenseMatrix());
  EXPECT_EQ(box.origin, Eigen::Vector3d(-1.0, 0.0, 2.0));
  b(1, 1) = 0.0;
  EXPECT_THAT([&] { creepkit::core::lammps_box_from_bounds(b, Eigen::Vector3d::Zero()); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("ly")));
}

TEST(CellFromDimensions, RightAnglesGiveAnExactDiagonal) {
  const Cell c = creepkit::core::cell_from_dimensions(dims(2.0, 3.0, 4.0, 90.0, 90.0, 90.0));
  EXPECT_EQ(c.h(), Eigen::Vector3d(2.0, 3.0, 4.0).asDiagonal().toDenseMatrix());
}

TEST(CellFromDimensions, LengthsAndAnglesOfKnownVectorsGiveTheSameLattice) {
  Eigen::Matrix3d h;  // columns a1, a2, a3 in the triangular gauge
  h << 5.0, 1.2, -0.7, 0.0, 4.5, 0.9, 0.0, 0.0, 6.0;
  const Eigen::Vector3d a1 = h.col(0), a2 = h.col(1), a3 = h.col(2);
  const Cell c = creepkit::core::cell_from_dimensions(
      dims(a1.norm(), a2.norm(), a3.norm(), angle_deg(a2, a3), angle_deg(a1, a3), angle_deg(a1, a2)));
  EXPECT_LT((c.h() - h).norm(), 1e-12 * h.norm());
  EXPECT_EQ(c.h()(1, 0), 0.0);
  EXPECT_EQ(c.h()(2, 0), 0.0);
  EXPECT_EQ(c.h()(2, 1), 0.0);
}

TEST(CellFromDimensions, RefusesWhatIsNoCell) {
  using creepkit::core::cell_from_dimensions;
  EXPECT_THAT([] { cell_from_dimensions(dims(1.0, 0.0, 1.0, 90.0, 90.0, 90.0)); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("every length must be > 0")));
  EXPECT_THAT([] { cell_from_dimensions(dims(1.0, 1.0, 1.0, 90.0, 180.0, 90.0)); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("(0, 180) degrees")));
  EXPECT_THAT([] { cell_from_dimensions(dims(1.0, 1.0, std::nan(""), 90.0, 90.0, 90.0)); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("box dimensions [1, 1, nan")));
  EXPECT_THAT([] { cell_from_dimensions(dims(1.0, 1.0, 1.0, 10.0, 10.0, 170.0)); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("no cell of positive volume")));
}
