#pragma once
// Independent reference for the pair-kernel tests: the overlap volume of two convex polyhedra as the
// intersection of all their face half-spaces, by brute-force vertex enumeration (every triple of planes,
// solved by a pivoted LU, kept if inside every half-space), then the volume of the convex hull of those
// points by faces grouped by plane (points sorted by angle in each plane) and pyramids from an interior
// point. Shares no code with the clipping kernel. Also: random-configuration helpers for the tests.
#include "creepkit/core/contact/pair_kernel.hpp"
#include "creepkit/core/orientation.hpp"
#include "creepkit/core/shapes/convex_polyhedron.hpp"
#include "support/random_draws.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

namespace creepkit_test {

// The reference works in long double (64-bit mantissa) so its own round-off is far below the tolerance.
using Real = long double;
using Vec = Eigen::Matrix<Real, 3, 1>;
using Mat = Eigen::Matrix<Real, 3, 3>;

struct Plane {
  Vec n;   // unit outward
  Real c;  // n·x ≤ c
};

// Lab-frame planes of a shape at centre r with orientation q.
inline std::vector<Plane> lab_planes(const creepkit::core::ConvexPolyhedron& s, const Eigen::Quaterniond& q,
                                     const Eigen::Vector3d& r) {
  const Eigen::Matrix3d rot = q.normalized().toRotationMatrix();
  std::vector<Plane> out;
  for (int f = 0; f < s.n_faces(); ++f) {
    const Vec n = (rot * s.face_normals()[static_cast<std::size_t>(f)]).cast<Real>();
    out.push_back({n, static_cast<Real>(s.face_offsets()[static_cast<std::size_t>(f)]) + n.dot(r.cast<Real>())});
  }
  return out;
}

// Volume of {x : n_k·x ≤ c_k for all k} (bounded), by vertex enumeration.
inline double halfspace_intersection_volume(const std::vector<Plane>& planes, Real tol = 1e-13L) {
  const int np = static_cast<int>(planes.size());
  std::vector<Vec> pts;
  for (int a = 0; a < np; ++a) {
    for (int b = a + 1; b < np; ++b) {
      for (int c = b + 1; c < np; ++c) {
        Mat m;
        m.row(0) = planes[static_cast<std::size_t>(a)].n.transpose();
        m.row(1) = planes[static_cast<std::size_t>(b)].n.transpose();
        m.row(2) = planes[static_cast<std::size_t>(c)].n.transpose();
        if (std::abs(m.determinant()) < 1e-9L) continue;
        const Vec rhs(planes[static_cast<std::size_t>(a)].c, planes[static_cast<std::size_t>(b)].c,
                                  planes[static_cast<std::size_t>(c)].c);
        const Vec x = m.fullPivLu().solve(rhs);
        bool inside = true;
        for (const Plane& p : planes) {
          if (p.n.dot(x) - p.c > tol) {
            inside = false;
            break;
          }
        }
        if (!inside) continue;
        bool dup = false;
        for (const Vec& y : pts) {
          if ((x - y).norm() < 1e-12L) {
            dup = true;
            break;
          }
        }
        if (!dup) pts.push_back(x);
      }
    }
  }
  if (pts.size() < 4) return 0.0;
  Vec o = Vec::Zero();
  for (const Vec& p : pts) o += p;
  o /= static_cast<double>(pts.size());
  Real vol = 0.0;
  std::vector<Vec> used_normals;
  for (const Plane& pl : planes) {
    // A plane shared by both bodies (same normal) must be counted once.
    bool seen = false;
    for (const Vec& un : used_normals) seen = seen || (un - pl.n).norm() < 1e-12L;
    std::vector<Vec> face;
    for (const Vec& p : pts) {
      if (std::abs(pl.n.dot(p) - pl.c) <= tol) face.push_back(p);
    }
    if (face.size() < 3 || seen) continue;
    used_normals.push_back(pl.n);
    Vec fc = Vec::Zero();
    for (const Vec& p : face) fc += p;
    fc /= static_cast<Real>(face.size());
    const Vec e1 = (face[0] - fc).normalized();
    const Vec e2 = pl.n.cross(e1);
    std::sort(face.begin(), face.end(), [&](const Vec& p, const Vec& q) {
      return std::atan2((p - fc).dot(e2), (p - fc).dot(e1)) < std::atan2((q - fc).dot(e2), (q - fc).dot(e1));
    });
    Real area = 0.0;
    for (std::size_t k = 0; k < face.size(); ++k) {
      const Vec& p = face[k];
      const Vec& q = face[(k + 1) % face.size()];
      area += 0.5 * pl.n.dot((p - fc).cross(q - fc));
    }
    vol += area * (pl.n.dot(fc - o)) / 3.0;
  }
  return static_cast<double>(vol);
}

inline double reference_overlap_volume(const creepkit::core::ConvexPolyhedron& si, const Eigen::Quaterniond& qi,
                                       const creepkit::core::ConvexPolyhedron& sj, const Eigen::Quaterniond& qj,
                                       const Eigen::Vector3d& d) {
  std::vector<Plane> planes = lab_planes(si, qi, Eigen::Vector3d::Zero());
  const std::vector<Plane> pj = lab_planes(sj, qj, d);
  planes.insert(planes.end(), pj.begin(), pj.end());
  return halfspace_intersection_volume(planes);
}

inline Eigen::Quaterniond random_quaternion(std::mt19937_64& rng) {
  std::normal_distribution<double> n;
  Eigen::Quaterniond q = creepkit::test::draw_quaternion(n, rng);
  q.normalize();
  return q;
}

inline Eigen::Vector3d random_unit(std::mt19937_64& rng) {
  std::normal_distribution<double> n;
  return creepkit::test::draw_vector3(n, rng).normalized();
}

struct RandomPair {
  Eigen::Quaterniond qi, qj;
  Eigen::Vector3d d;
  double depth;  // how far j was moved in from first contact along the ray [d_p]
};

// Random orientations and direction; the touching distance along the ray by bisection on V > 0 (with the
// kernel's own predicate: only the sampling uses it), then j moved in by a log-uniform depth.
inline RandomPair random_overlapping_pair(std::mt19937_64& rng, const creepkit::core::ConvexPolyhedron& si,
                                          const creepkit::core::ConvexPolyhedron& sj, double depth_lo = 1e-3,
                                          double depth_hi = 1e-1) {
  using namespace creepkit::core;
  RandomPair p;
  p.qi = random_quaternion(rng);
  p.qj = random_quaternion(rng);
  const Eigen::Vector3d u = random_unit(rng);
  const GrainGeometry gi = make_grain_geometry(si, p.qi);
  const GrainGeometry gj = make_grain_geometry(sj, p.qj);
  const ContactLaw law;
  double lo = 0.0;                                       // overlapping
  double hi = si.circumradius() + sj.circumradius();    // disjoint
  for (int it = 0; it < 80; ++it) {
    const double mid = 0.5 * (lo + hi);
    if (evaluate_pair_general(gi, gj, mid * u, law, false).volume > 0.0) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  std::uniform_real_distribution<double> uni(std::log(depth_lo), std::log(depth_hi));
  p.depth = std::exp(uni(rng));
  p.d = (hi - p.depth) * u;
  return p;
}

// Relative round-off of the kernel's V, S, F at penetration depth `depth` [d_p]: 1e-12, growing as 1/depth
// below 6e-3 d_p. Vertex positions from clipping carry ~1e-15 d_p of round-off, so the relative error is
// ~5e-15 d_p / depth (measured over 13,500 pairs of all shape combinations: max 4.6e-15 / depth, and
// 3e-13 for depths > 1e-2).
inline double kernel_rel_tol(double depth) { return 1e-12 * std::max(1.0, 6e-3 / depth); }

// Rotation taking the body frame (n_body, s_body) to the lab frame (n_lab, s_lab); pairs orthonormal.
inline Eigen::Quaterniond frame_rotation(const Eigen::Vector3d& n_body, const Eigen::Vector3d& s_body,
                                         const Eigen::Vector3d& n_lab, const Eigen::Vector3d& s_lab) {
  Eigen::Matrix3d b;
  Eigen::Matrix3d l;
  b << n_body.normalized(), s_body.normalized(), n_body.normalized().cross(s_body.normalized());
  l << n_lab.normalized(), s_lab.normalized(), n_lab.normalized().cross(s_lab.normalized());
  const Eigen::Matrix3d rot = l * b.transpose();
  return Eigen::Quaterniond(rot);
}

}  // namespace creepkit_test
