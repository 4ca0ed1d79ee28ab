// A LAMMPS data file's configuration in creepkit's symmetric gauge (lammps_data.hpp, docs/model.md §1.4).
#include "creepkit/io/lammps_data.hpp"

#include <cmath>
#include <stdexcept>

namespace creepkit::io {

LammpsImport state_from_lammps_data(const LammpsData& data, double length_scale) {
  if (!(length_scale > 0.0) || !std::isfinite(length_scale))
    throw std::invalid_argument("state_from_lammps_data: length_scale must be finite and > 0");
  const core::Cell box = core::Cell::from_h(length_scale * data.box.h());
  const core::Cell cell = box.symmetric_gauge();
  // R = h_sym h_L⁻¹ is orthogonal up to round-off (h_sym and h_L share the metric); its quaternion,
  // normalised, is the proper rotation applied to the orientations.
  const Eigen::Matrix3d r = cell.h() * box.h_inv();
  const Eigen::Quaterniond q_r = Eigen::Quaterniond(r).normalized();
  std::vector<Eigen::Vector3d> s_u;
  std::vector<Eigen::Quaterniond> q;
  s_u.reserve(data.id.size());
  q.reserve(data.id.size());
  for (std::size_t i = 0; i < data.id.size(); ++i) {
    s_u.push_back(box.to_lattice(length_scale * (data.position[i] - data.origin)) + data.image[i].cast<double>());
    q.push_back(q_r * data.orientation[i]);
  }
  return {core::make_state(cell, s_u, q), q_r.toRotationMatrix()};
}

}  // namespace creepkit::io
