// compare_trajectories: checks that two creepkit H5MD trajectories of the same creep protocol (e.g. the
// built-in engine and `creepkit-creep --backend lammps`) hold the same frames at the same times and agree
// frame by frame to a relative tolerance. Exit status 0 when every check holds; the measured maxima are
// printed either way.
//
//   compare_trajectories A.h5 B.h5 TOLERANCE
//
// Checks, every frame, each relative, at TOLERANCE:
//  * positions: max_i |r_i^A − r_i^B| / L (unwrapped positions; L the longest lattice vector of A);
//  * orientations: max_i |q_i^A − q_i^B| (unit quaternions, the sign of q^B taken nearest q^A);
//  * cell: max_ab |h^A − h^B| / max_ab |h^A|;
//  * strains: |γ^A − γ^B| and |ε_v^A − ε_v^B| (Green–Lagrange against frame 0's cell) over the largest
//    |γ^A| and |ε_v^A| of the run (the "to 1e-6 of their maxima" of docs/lammps.md).
// Also printed, not checked: the position difference over the largest displacement since frame 0.
#include "creepkit/core/frame.hpp"
#include "creepkit/core/strain.hpp"
#include "creepkit/io/trajectory_reader.hpp"

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

namespace ck = creepkit::core;

struct Maxima {
  double position = 0.0, orientation = 0.0, cell = 0.0, gamma = 0.0, eps_v = 0.0, position_over_displacement = 0.0;
};

struct Strains {
  std::vector<double> gamma, eps_v;
};

Strains strains_of(creepkit::io::TrajectoryReader& r) {
  Strains s;
  const ck::Cell h0 = r.read_frame(0).cell;
  for (std::int64_t k = 0; k < r.n_frames(); ++k) {
    const ck::CellStrain e = ck::cell_strain(r.read_frame(k).cell, h0);
    s.gamma.push_back(e.gamma);
    s.eps_v.push_back(e.eps_v);
  }
  return s;
}

double max_abs(const std::vector<double>& v) {
  double m = 0.0;
  for (double x : v) m = std::max(m, std::abs(x));
  return m;
}

void compare_frame(const ck::Frame& a, const ck::Frame& b, const ck::Frame& a0, Maxima& m) {
  if (a.id != b.id) throw std::runtime_error("frame at t = " + std::to_string(a.time) + ": the grain ids differ");
  const std::vector<Eigen::Vector3d> ra = a.unwrapped_position(), rb = b.unwrapped_position(), r0 = a0.unwrapped_position();
  const double L = a.cell.h().colwise().norm().maxCoeff();
  double dmax = 0.0, umax = 0.0;
  for (std::size_t i = 0; i < ra.size(); ++i) {
    dmax = std::max(dmax, (ra[i] - rb[i]).norm());
    umax = std::max(umax, (ra[i] - r0[i]).norm());
    const Eigen::Vector4d qa = a.orientation[i].coeffs(), qb = b.orientation[i].coeffs();
    m.orientation = std::max(m.orientation, std::min((qa - qb).norm(), (qa + qb).norm()));
  }
  m.position = std::max(m.position, dmax / L);
  if (umax > 0.0) m.position_over_displacement = std::max(m.position_over_displacement, dmax / umax);
  m.cell = std::max(m.cell, (a.cell.h() - b.cell.h()).cwiseAbs().maxCoeff() / a.cell.h().cwiseAbs().maxCoeff());
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: compare_trajectories A.h5 B.h5 TOLERANCE\n");
    return 2;
  }
  try {
    const double tol = std::stod(argv[3]);
    auto ra = creepkit::io::open_trajectory(argv[1]);
    auto rb = creepkit::io::open_trajectory(argv[2]);
    if (ra->n_frames() != rb->n_frames())
      throw std::runtime_error(std::to_string(ra->n_frames()) + " frames against " + std::to_string(rb->n_frames()));
    Maxima m;
    const ck::Frame a0 = ra->read_frame(0);
    for (std::int64_t k = 0; k < ra->n_frames(); ++k) {
      const ck::Frame a = ra->read_frame(k), b = rb->read_frame(k);
      if (a.time != b.time || a.step != b.step)
        throw std::runtime_error("frame " + std::to_string(k) + ": t = " + std::to_string(a.time) + " step " +
                                 std::to_string(a.step) + " against t = " + std::to_string(b.time) + " step " +
                                 std::to_string(b.step));
      compare_frame(a, b, a0, m);
    }
    const Strains sa = strains_of(*ra), sb = strains_of(*rb);
    for (std::size_t k = 0; k < sa.gamma.size(); ++k) {
      m.gamma = std::max(m.gamma, std::abs(sa.gamma[k] - sb.gamma[k]) / max_abs(sa.gamma));
      m.eps_v = std::max(m.eps_v, std::abs(sa.eps_v[k] - sb.eps_v[k]) / max_abs(sa.eps_v));
    }
    std::printf("%lld frames to t = %.6g: positions %.3e (of the box; %.3e of the largest displacement), "
                "orientations %.3e, cell %.3e, gamma %.3e, eps_v %.3e (of their maxima %.4e, %.4e)\n",
                static_cast<long long>(ra->n_frames()), ra->read_frame(ra->n_frames() - 1).time, m.position,
                m.position_over_displacement, m.orientation, m.cell, m.gamma, m.eps_v, max_abs(sa.gamma), max_abs(sa.eps_v));
    const bool ok = m.position <= tol && m.orientation <= tol && m.cell <= tol && m.gamma <= tol && m.eps_v <= tol;
    if (!ok) std::printf("FAILED: a difference exceeds %.3e\n", tol);
    return ok ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "compare_trajectories: %s\n", e.what());
    return 2;
  }
}
