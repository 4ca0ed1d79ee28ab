#include "creepkit/core/foreign_box.hpp"

#include "creepkit/core/format.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace creepkit::core {

LammpsBox lammps_box_from_bounds(const Eigen::Matrix<double, 3, 2>& b, const Eigen::Vector3d& tilts,
                                 double length_scale) {
  if (!b.allFinite() || !tilts.allFinite())
    throw std::invalid_argument("LAMMPS box: bounds and tilts must be finite");
  const double xy = tilts(0), xz = tilts(1), yz = tilts(2);
  const double xlo = b(0, 0) - std::min({0.0, xy, xz, xy + xz});
  const double xhi = b(0, 1) - std::max({0.0, xy, xz, xy + xz});
  const double ylo = b(1, 0) - std::min(0.0, yz);
  const double yhi = b(1, 1) - std::max(0.0, yz);
  const double zlo = b(2, 0), zhi = b(2, 1);
  const double ls = length_scale;
  return {Cell::from_lammps(ls * (xhi - xlo), ls * (yhi - ylo), ls * (zhi - zlo), ls * xy, ls * xz, ls * yz),
          Eigen::Vector3d(xlo, ylo, zlo)};
}

Cell cell_from_dimensions(const Eigen::Matrix<double, 6, 1>& d) {
  const auto fail = [&d](const std::string& why) {
    std::string s = "box dimensions [";
    for (int k = 0; k < 6; ++k) s += (k ? ", " : "") + format_number(d(k), 12);
    throw std::invalid_argument(s + "]: " + why);
  };
  for (int k = 0; k < 3; ++k)
    if (!std::isfinite(d(k)) || !(d(k) > 0.0)) fail("every length must be > 0");
  for (int k = 3; k < 6; ++k)
    if (!std::isfinite(d(k)) || !(d(k) > 0.0 && d(k) < 180.0)) fail("every angle must lie in (0, 180) degrees");
  const double deg = std::numbers::pi / 180.0;
  const double lx = d(0), ly = d(1), lz = d(2);
  const double cos_a = d(3) == 90.0 ? 0.0 : std::cos(d(3) * deg);
  const double cos_b = d(4) == 90.0 ? 0.0 : std::cos(d(4) * deg);
  const double cos_g = d(5) == 90.0 ? 0.0 : std::cos(d(5) * deg);
  const double sin_g = d(5) == 90.0 ? 1.0 : std::sin(d(5) * deg);
  const double cx = lz * cos_b, cy = lz * (cos_a - cos_b * cos_g) / sin_g;
  const double cz2 = lz * lz - cx * cx - cy * cy;
  if (!(cz2 > 0.0)) fail("the angles make no cell of positive volume");
  Eigen::Matrix3d h;
  h << lx, ly * cos_g, cx,  //
      0.0, ly * sin_g, cy,  //
      0.0, 0.0, std::sqrt(cz2);
  return Cell::from_h(h);
}

}  // namespace creepkit::core
