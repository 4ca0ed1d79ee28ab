#include "frame_export.hpp"

#include "creepkit/core/format.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

namespace creepkit::app::exporter {

namespace {

void put(std::string& out, double v) {
  if (std::isnan(v)) {
    out += "nan";
    return;
  }
  if (v == 0.0) v = 0.0;  // no "-0"
  out += core::format_shortest(v);
}

void put(std::string& out, std::int64_t v) { out += std::to_string(v); }

// The per-grain analysis columns (gamma, D2, eps_xx, valid) of grain i, each after a space; nothing when the
// export carries no analysis. Same order in both formats (their headers name them).
void put_grain_columns(std::string& out, const GrainColumns& extra, std::size_t i) {
  if (extra.empty()) return;
  for (double c : {extra.gamma[i], extra.d2[i], extra.eps_xx[i]}) {
    out += ' ';
    put(out, c);
  }
  out += ' ';
  put(out, extra.valid[i]);
}

}  // namespace

FileFrame to_file_frame(const core::Frame& frame) {
  FileFrame f;
  f.step = frame.step;
  f.time = frame.time;
  const Eigen::Matrix3d Q = frame.cell.rotation_from_triangular();
  f.h_tri = frame.cell.triangular_gauge().h();
  const std::vector<Eigen::Vector3d> su = frame.unwrapped_lattice();
  const std::size_t n = su.size();
  f.id = frame.id;
  f.x.resize(n);
  f.image.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d s = core::Cell::wrap(su[i]);
    const Eigen::Vector3d shift = su[i] - s;
    f.image[i] = Eigen::Vector3i(static_cast<int>(std::lround(shift.x())), static_cast<int>(std::lround(shift.y())),
                                 static_cast<int>(std::lround(shift.z())));
    f.x[i] = f.h_tri * s;
  }
  if (frame.has_orientation()) {
    const Eigen::Quaterniond qt(Eigen::Matrix3d(Q.transpose()));
    f.q.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      Eigen::Quaterniond q = qt * frame.orientation[i];
      q.normalize();
      if (q.w() < 0.0) q.coeffs() *= -1.0;
      f.q[i] = q;
    }
  }
  return f;
}

void append_lammps_frame(std::string& out, const FileFrame& f, const GrainColumns& extra, bool with_time) {
  const Eigen::Matrix3d& h = f.h_tri;
  const double lx = h(0, 0), ly = h(1, 1), lz = h(2, 2), xy = h(0, 1), xz = h(0, 2), yz = h(1, 2);
  if (with_time) {
    out += "ITEM: TIME\n";
    put(out, f.time);
    out += "\n";
  }
  out += "ITEM: TIMESTEP\n";
  put(out, f.step);
  out += "\nITEM: NUMBER OF ATOMS\n";
  put(out, static_cast<std::int64_t>(f.x.size()));
  out += "\nITEM: BOX BOUNDS xy xz yz pp pp pp\n";
  const double xlo_b = std::min({0.0, xy, xz, xy + xz}), xhi_b = lx + std::max({0.0, xy, xz, xy + xz});
  const double ylo_b = std::min(0.0, yz), yhi_b = ly + std::max(0.0, yz);
  for (const auto& row : {std::array<double, 3>{xlo_b, xhi_b, xy}, std::array<double, 3>{ylo_b, yhi_b, xz},
                          std::array<double, 3>{0.0, lz, yz}}) {
    put(out, row[0]);
    out += ' ';
    put(out, row[1]);
    out += ' ';
    put(out, row[2]);
    out += '\n';
  }
  out += "ITEM: ATOMS id type x y z ix iy iz";
  if (!f.q.empty()) out += " quatw quati quatj quatk";
  if (!extra.empty()) out += " gamma D2 eps_xx valid";
  out += '\n';
  for (std::size_t i = 0; i < f.x.size(); ++i) {
    put(out, f.id[i]);
    out += " 1";
    for (int a = 0; a < 3; ++a) {
      out += ' ';
      put(out, f.x[i][a]);
    }
    for (int a = 0; a < 3; ++a) {
      out += ' ';
      put(out, static_cast<std::int64_t>(f.image[i][a]));
    }
    if (!f.q.empty()) {
      for (double c : {f.q[i].w(), f.q[i].x(), f.q[i].y(), f.q[i].z()}) {
        out += ' ';
        put(out, c);
      }
    }
    put_grain_columns(out, extra, i);
    out += '\n';
  }
}

void append_extxyz_frame(std::string& out, const FileFrame& f, const GrainColumns& extra, const std::string& species) {
  put(out, static_cast<std::int64_t>(f.x.size()));
  out += "\nLattice=\"";
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r) {
      if (c || r) out += ' ';
      put(out, f.h_tri(r, c));
    }
  out += "\" Origin=\"0 0 0\" pbc=\"T T T\" Time=";
  put(out, f.time);
  out += " Timestep=";
  put(out, f.step);
  out += " Properties=species:S:1:pos:R:3";
  if (!f.q.empty()) out += ":orientation:R:4";
  out += ":id:I:1:map_shift:I:3";
  if (!extra.empty()) out += ":gamma:R:1:D2:R:1:eps_xx:R:1:valid:I:1";
  out += '\n';
  for (std::size_t i = 0; i < f.x.size(); ++i) {
    out += species;
    for (int a = 0; a < 3; ++a) {
      out += ' ';
      put(out, f.x[i][a]);
    }
    if (!f.q.empty()) {
      for (double c : {f.q[i].x(), f.q[i].y(), f.q[i].z(), f.q[i].w()}) {  // OVITO's order X Y Z W
        out += ' ';
        put(out, c);
      }
    }
    out += ' ';
    put(out, f.id[i]);
    for (int a = 0; a < 3; ++a) {
      out += ' ';
      put(out, static_cast<std::int64_t>(f.image[i][a]));
    }
    put_grain_columns(out, extra, i);
    out += '\n';
  }
}

std::string shape_obj(const core::ConvexPolyhedron& shape) {
  std::string out = "# creepkit grain shape '" + shape.name() +
                    "' in its body frame, in-sphere diameter d_p = 1 (lengths in d_p); faces counter-clockwise "
                    "seen from outside\n# OVITO: Particle types -> the grain type -> user-defined shape -> load this file\n";
  for (const Eigen::Vector3d& v : shape.vertices()) {
    out += "v";
    for (int a = 0; a < 3; ++a) {
      out += ' ';
      put(out, v[a]);
    }
    out += '\n';
  }
  for (const std::vector<int>& face : shape.faces()) {
    out += "f";
    for (int k : face) {
      out += ' ';
      out += std::to_string(k + 1);
    }
    out += '\n';
  }
  return out;
}

}  // namespace creepkit::app::exporter
