// One vertex of grain Y poking into one face of grain X, with nothing else overlapping: P = X ∩ Y is the
// pyramid of apex v over the quadrilateral where Y's four edges at v cross X's face, and the octahedron
// kernel forms only X's one facet (docs/contact-model.md, "One grain's facets"). Random such pairs (random
// orientations, the vertex axis tilted up to 30° from the face normal, a random twist, a random spot near
// the face centre, depths 1e-4 to 5e-2 d_p), with either grain as Y, are checked against the pyramid
// computed here from the lab-frame geometry (V = A h / 3, S_X = A n, S_Y = −S_X, T_X = A (c − r_X) × n,
// T_Y = −A (c − r_Y) × n, c the quadrilateral's centroid, h the apex depth) and against the general clipping
// path. (The existing vertex–face tests put the vertex axis along the face normal.)
#include "creepkit/core/contact/octahedron_kernel.hpp"
#include "creepkit/core/contact/pair_kernel.hpp"
#include "creepkit/core/shapes/convex_polyhedron.hpp"
#include "creepkit/core/shapes/grain_geometry.hpp"
#include "test_pair_kernel_reference.hpp"
#include "support/rotation_between.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <string>

using namespace creepkit::core;
using Eigen::AngleAxisd;
using Eigen::Matrix3d;
using Eigen::Quaterniond;
using Eigen::Vector3d;

namespace vertex_pyramid_test {

struct Pyramid {
  double volume;
  Vector3d s_x;  // X's immersed-surface vector (lab)
  Vector3d t_x;  // about X's centre
  Vector3d t_y;  // about Y's centre
};

// The pyramid of Y's vertex (lab position v, its four neighbours w_k) under X's face plane n·x = c: the
// four edge crossings, their quadrilateral's area and centroid (triangles about the vertex mean, ordered by
// angle in the plane), V = A h / 3.
Pyramid lab_pyramid(const Vector3d& v, const std::array<Vector3d, 4>& w, const Vector3d& n, double c,
                    const Vector3d& r_x, const Vector3d& r_y) {
  const double h = c - n.dot(v);  // apex depth below the face plane
  std::array<Vector3d, 4> p;
  for (int k = 0; k < 4; ++k) p[static_cast<std::size_t>(k)] = v + (h / n.dot(w[static_cast<std::size_t>(k)] - v)) * (w[static_cast<std::size_t>(k)] - v);
  Vector3d m = Vector3d::Zero();
  for (const Vector3d& x : p) m += x / 4.0;
  const Vector3d e1 = (p[0] - m).normalized();
  const Vector3d e2 = n.cross(e1);
  std::sort(p.begin(), p.end(), [&](const Vector3d& a, const Vector3d& b) {
    return std::atan2((a - m).dot(e2), (a - m).dot(e1)) < std::atan2((b - m).dot(e2), (b - m).dot(e1));
  });
  double area = 0.0;
  Vector3d moment = Vector3d::Zero();
  for (int k = 0; k < 4; ++k) {
    const Vector3d& a = p[static_cast<std::size_t>(k)];
    const Vector3d& b = p[static_cast<std::size_t>((k + 1) % 4)];
    const double tri = 0.5 * n.dot((a - m).cross(b - m));
    area += tri;
    moment += tri * (m + a + b) / 3.0;
  }
  const Vector3d centroid = moment / area;
  return {area * h / 3.0, area * n, area * (centroid - r_x).cross(n), -area * (centroid - r_y).cross(n)};
}

}  // namespace vertex_pyramid_test

using vertex_pyramid_test::lab_pyramid;
using vertex_pyramid_test::Pyramid;

TEST(OctahedronVertexPyramid, RandomTiltedVertexIntoFaceMatchesLabPyramidAndGeneralPathEitherWay) {
  const ConvexPolyhedron o = make_octahedron();
  const double R = o.circumradius();
  const ContactLaw law;
  std::mt19937_64 rng(20261214);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  int checked = 0;
  for (int trial = 0; trial < 300; ++trial) {
    // The draws one by one (the order of evaluation of arguments is unspecified: the same pairs for every
    // compiler).
    const Quaterniond qx = creepkit_test::random_quaternion(rng);
    const double u_face = uni(rng);
    const double u_radius = uni(rng);
    const double u_angle = uni(rng);
    const double u_vertex = uni(rng);
    const double u_tilt = uni(rng);
    const double u_tilt_azimuth = uni(rng);
    const double u_twist = uni(rng);
    const double u_depth = uni(rng);
    const Matrix3d rx = qx.toRotationMatrix();
    // X's face g (signs σ) and a spot within 0.1 d_p of its centre (the face's in-circle radius is 0.35 d_p).
    const int g = static_cast<int>(8.0 * u_face) & 7;
    const Vector3d sigma((g & 4) ? -1.0 : 1.0, (g & 2) ? -1.0 : 1.0, (g & 1) ? -1.0 : 1.0);
    const Vector3d n = rx * sigma.normalized();
    const double c = R / std::sqrt(3.0);  // the face plane n·x = r_in (X at the origin)
    const Vector3d tangent = n.unitOrthogonal();
    const Vector3d spot = c * n + 0.1 * std::sqrt(u_radius) * (AngleAxisd(2.0 * M_PI * u_angle, n) * tangent);
    // Y's vertex v along −n tilted by up to 30°, twisted at random; apex depth 1e-4 to 5e-2 d_p.
    const int v = static_cast<int>(6.0 * u_vertex) % 6;
    const Vector3d axis_body = ((v & 1) ? -1.0 : 1.0) * Vector3d::Unit(v >> 1);
    const Vector3d tilt_axis = n.cross(n.unitOrthogonal()).normalized();
    const Vector3d dir = AngleAxisd((M_PI / 6.0) * u_tilt, AngleAxisd(2.0 * M_PI * u_tilt_azimuth, n) * tilt_axis) * (-n);
    // (normalised, as the kernels normalise q)
    const Quaterniond qy = (Quaterniond(AngleAxisd(2.0 * M_PI * u_twist, dir)) *
                            creepkit::test::rotation_between(axis_body, dir))
                               .normalized();
    const double depth = std::exp(std::log(1e-4) + u_depth * (std::log(5e-2) - std::log(1e-4)));
    const Vector3d apex = spot - depth * n;
    const Vector3d r_y = apex - R * dir;
    const Matrix3d ry = qy.toRotationMatrix();
    std::array<Vector3d, 4> w;
    int k = 0;
    for (int u = 0; u < 6; ++u)
      if ((u >> 1) != (v >> 1)) w[static_cast<std::size_t>(k++)] = r_y + R * ((u & 1) ? -1.0 : 1.0) * ry.col(u >> 1);
    const Pyramid ref = lab_pyramid(r_y + R * ry * axis_body, w, n, c, Vector3d::Zero(), r_y);
    const std::string what = "trial " + std::to_string(trial) + " face " + std::to_string(g) + " vertex " +
                             std::to_string(v) + " depth " + std::to_string(depth);
    ASSERT_GT(ref.volume, 0.0) << what;
    const double tol = 10.0 * creepkit_test::kernel_rel_tol(depth);
    const double area = ref.s_x.norm();
    const PairResult general = evaluate_pair_general(make_grain_geometry(o, qx), make_grain_geometry(o, qy), r_y,
                                                     law, false);
    EXPECT_LE(std::abs(general.volume - ref.volume), tol * ref.volume) << what << " (general path)";
    // Y = j (X = i at the origin), then Y = i (the pair swapped: d = r_X − r_Y).
    for (const bool y_is_j : {true, false}) {
      const OctahedronPose px = make_octahedron_pose(qx, R);
      const OctahedronPose py = make_octahedron_pose(qy, R);
      const PairResult a = y_is_j ? evaluate_octahedron_pair(px, py, r_y, law)
                                  : evaluate_octahedron_pair(py, px, -r_y, law);
      const std::string how = what + (y_is_j ? " (Y = j)" : " (Y = i)");
      EXPECT_EQ(a.flags, 0u) << how << " " << describe_pair_flags(a.flags);
      EXPECT_EQ(a.n_facets, general.n_facets) << how;
      EXPECT_LE(std::abs(a.volume - ref.volume), tol * ref.volume) << how << " V " << a.volume << " pyramid "
                                                                   << ref.volume;
      const Vector3d s_x = y_is_j ? a.s_i : a.s_j;
      const Vector3d s_y = y_is_j ? a.s_j : a.s_i;
      EXPECT_LE((s_x - ref.s_x).norm(), tol * area) << how;
      EXPECT_LE((s_y + ref.s_x).norm(), tol * area) << how;
      const Vector3d t_x = y_is_j ? a.t_i : a.t_j;
      const Vector3d t_y = y_is_j ? a.t_j : a.t_i;
      EXPECT_LE((t_x - ref.t_x).norm(), tol * area * 2.0 * R) << how;
      EXPECT_LE((t_y - ref.t_y).norm(), tol * area * 2.0 * R) << how;
      // Against the general path (lab frame, both grains' facets formed).
      const PairResult b = y_is_j ? general
                                  : evaluate_pair_general(make_grain_geometry(o, qy), make_grain_geometry(o, qx),
                                                          -r_y, law, false);
      EXPECT_LE(std::abs(a.volume - b.volume), tol * b.volume) << how << " (general path)";
      EXPECT_LE((a.force_i - b.force_i).norm(), tol * b.pressure * area) << how << " (general path)";
      EXPECT_LE((a.moment_i - b.moment_i).norm(), tol * b.pressure * area * 2.0 * R) << how << " (general path)";
      EXPECT_LE((a.moment_j - b.moment_j).norm(), tol * b.pressure * area * 2.0 * R) << how << " (general path)";
      ++checked;
    }
  }
  EXPECT_EQ(checked, 600);
}
