#include "lammps_data.hpp"

#include "creepkit/core/format.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace creepkit::app::exporter {

namespace {

void put_data_number(std::string& out, double v) {
  if (v == 0.0) v = 0.0;  // no "-0"
  out += core::format_shortest(v);
}

void check_data_tilt(double tilt, double length, const char* tilt_name, const char* length_name) {
  if (std::abs(tilt) > 0.5 * length)
    throw std::runtime_error("lammps-data: tilt " + std::string(tilt_name) + " = " + core::format_shortest(tilt) +
                             " exceeds half of " + length_name + " = " + core::format_shortest(length) +
                             ", which LAMMPS refuses (its 'box tilt large' aside); the cell needs another basis");
}

}  // namespace

void append_lammps_data(std::string& out, const FileFrame& f, const core::ConvexPolyhedron& shape,
                        const std::string& title) {
  if (f.q.empty()) throw std::runtime_error("lammps-data: the frame has no orientations");
  const Eigen::Matrix3d& h = f.h_tri;
  const double lx = h(0, 0), ly = h(1, 1), lz = h(2, 2), xy = h(0, 1), xz = h(0, 2), yz = h(1, 2);
  check_data_tilt(xy, lx, "xy", "lx");
  check_data_tilt(xz, lx, "xz", "lx");
  check_data_tilt(yz, ly, "yz", "ly");
  const double d_p = 2.0 * shape.inradius();
  const double density = shape.volume() / (std::numbers::pi * d_p * d_p * d_p / 6.0);

  out += "LAMMPS data file: " + title + "\n\n";
  out += std::to_string(f.x.size()) + " atoms\n1 atom types\n\n";
  const char* bounds[3] = {" xlo xhi\n", " ylo yhi\n", " zlo zhi\n"};
  const double lengths[3] = {lx, ly, lz};
  for (int a = 0; a < 3; ++a) {
    out += "0 ";
    put_data_number(out, lengths[a]);
    out += bounds[a];
  }
  put_data_number(out, xy);
  out += ' ';
  put_data_number(out, xz);
  out += ' ';
  put_data_number(out, yz);
  out += " xy xz yz\n\nAtoms # sphere\n\n";
  for (std::size_t i = 0; i < f.x.size(); ++i) {
    out += std::to_string(f.id[i] + 1) + " 1 ";
    put_data_number(out, d_p);
    out += ' ';
    put_data_number(out, density);
    for (int a = 0; a < 3; ++a) {
      out += ' ';
      put_data_number(out, f.x[i][a]);
    }
    for (int a = 0; a < 3; ++a) out += ' ' + std::to_string(f.image[i][a]);
    out += '\n';
  }
  out += "\nQuaternions\n\n";
  for (std::size_t i = 0; i < f.x.size(); ++i) {
    out += std::to_string(f.id[i] + 1);
    for (double c : {f.q[i].w(), f.q[i].x(), f.q[i].y(), f.q[i].z()}) {
      out += ' ';
      put_data_number(out, c);
    }
    out += '\n';
  }
}

}  // namespace creepkit::app::exporter
