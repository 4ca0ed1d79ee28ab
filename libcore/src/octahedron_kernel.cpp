// Octahedron–octahedron pair kernel (see contact/octahedron_kernel.hpp, docs/contact-model.md).
#include "creepkit/core/contact/octahedron_kernel.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <type_traits>
#include <utility>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace creepkit::core {

namespace {

constexpr double kInsideTol = 1e-14;                      // physics.md §2.4 [d_p]
constexpr double kInvSqrt3 = 0.57735026918962576451;      // 1/√3
// √3 + 7e−15: a safe upper bound of the computed ‖Qᵀ(Q' σ)‖∞ (≤ ‖σ‖₂ = √3 for exact rotations; the
// round-off of the rotation matrices is ~1e−16)
constexpr double kSqrt3Up = 1.73205080756888;
constexpr double kFaceAreaPerR2 = 0.86602540378443864676; // A_f / R² = √3/2
constexpr double kSign[2] = {1.0, -1.0};
constexpr int kMaxPoly = 16;  // polygon capacity: a convex face has ≤ 3 + 8 vertices (one more per plane)

inline double max_abs(const Eigen::Vector3d& v) {
  return std::max(std::max(std::abs(v.x()), std::abs(v.y())), std::abs(v.z()));
}
inline double sum_abs(const Eigen::Vector3d& v) { return std::abs(v.x()) + std::abs(v.y()) + std::abs(v.z()); }

// ---- separating axes ------------------------------------------------------------------------------------

// u = (e_p + s e_q) × w for the octahedron edge directions e_p ± e_q (body frame), edge index a in the
// order (x,y,+) (x,y,−) (x,z,+) (x,z,−) (y,z,+) (y,z,−). Exact: the edge entries are 0 and ±1.
template <int A>
inline Eigen::Vector3d edge_cross(const Eigen::Vector3d& w) {
  constexpr double s = (A & 1) ? -1.0 : 1.0;
  if constexpr ((A >> 1) == 0) return {s * w.z(), -w.z(), w.y() - s * w.x()};
  else if constexpr ((A >> 1) == 1) return {-s * w.y(), s * w.x() - w.z(), w.y()};
  else return {w.z() - s * w.y(), s * w.x(), -w.x()};
}

// One edge×edge axis (i's edge A, j's edge B); true if it separates.
template <int A, int B>
inline bool edge_axis_separates(const Eigen::Vector3d* ej, const Eigen::Vector3d* eij, const Eigen::Vector3d& da,
                                double R, double Rj) {
  const Eigen::Vector3d u = edge_cross<A>(ej[B]);
  if (u.squaredNorm() < 4e-18) return false;  // |ê×ê| < 1e−9 (|e| = √2 here)
  const Eigen::Vector3d ub = edge_cross<B>(eij[A]);
  return std::abs(u.dot(da)) >= R * max_abs(u) + Rj * max_abs(ub);
}

// Edge×edge axes in i's body frame (rm = Q_iᵀ Q_j, da = r_j − r_i in i's frame): u = e_a × (rm e_b); the
// test |u·da| ≥ R‖u‖∞ + Rj‖rmᵀu‖∞ is homogeneous in u (no normalisation); rmᵀu = −e_b × (rmᵀ e_a) up to
// sign. True if one separates.
bool edge_axes_separate(const Eigen::Matrix3d& rm, const Eigen::Vector3d& da, double R, double Rj) {
  static constexpr int kP[6] = {0, 0, 0, 0, 1, 1};
  static constexpr int kQ[6] = {1, 1, 2, 2, 2, 2};
  Eigen::Vector3d ej[6];   // j's edges in i's body frame: rm e_b
  Eigen::Vector3d eij[6];  // i's edges in j's body frame: rmᵀ e_a
  for (int a = 0; a < 6; ++a) {
    if (a & 1) {
      ej[a] = rm.col(kP[a]) - rm.col(kQ[a]);
      eij[a] = rm.row(kP[a]).transpose() - rm.row(kQ[a]).transpose();
    } else {
      ej[a] = rm.col(kP[a]) + rm.col(kQ[a]);
      eij[a] = rm.row(kP[a]).transpose() + rm.row(kQ[a]).transpose();
    }
  }
  return [&]<int... I>(std::integer_sequence<int, I...>) {
    return (edge_axis_separates<I / 6, I % 6>(ej, eij, da, R, Rj) || ...);
  }(std::make_integer_sequence<int, 36>{});
}

// The edge×edge axis of the edges each grain turns towards the other (the edge joining the two vertices with
// the largest |offset| components in its body frame; x = da for i, db for j — the sign of x does not
// matter): it separates most of the pairs that only an edge×edge axis separates, so it is tried before the
// clipping. The same arithmetic as that axis in edge_axes_separate, so the decision is the same.
inline int facing_edge(const Eigen::Vector3d& x) {
  const double ax = std::abs(x.x());
  const double ay = std::abs(x.y());
  const double az = std::abs(x.z());
  const int m = (az <= ax && az <= ay) ? 2 : (ay <= ax ? 1 : 0);  // the smallest component
  const int p = m == 0 ? 1 : 0;
  const int q = m == 2 ? 1 : 2;
  return 2 * (2 - m) + static_cast<int>(std::signbit(x[p]) == std::signbit(x[q]));
}

// Edge direction a = e_p + s e_q (body frame; entries 0, ±1), the order of edge_cross.
inline Eigen::Vector3d edge_direction(int a) {
  static constexpr double kDir[6][3] = {{1, 1, 0}, {1, -1, 0}, {1, 0, 1}, {1, 0, -1}, {0, 1, 1}, {0, 1, -1}};
  return {kDir[a][0], kDir[a][1], kDir[a][2]};
}

// Products with the 0, ±1 entries are exact, so u and ub are those of edge_axis_separates (up to the sign of
// zero entries, which no test sees). Branch-free: the indices are data-dependent.
bool facing_edge_axis_separates(const Eigen::Matrix3d& rm, const Eigen::Vector3d& da, const Eigen::Vector3d& db,
                                double R, double Rj) {
  static constexpr int kP[6] = {0, 0, 0, 0, 1, 1};
  static constexpr int kQ[6] = {1, 1, 2, 2, 2, 2};
  const int a = facing_edge(da);
  const int b = facing_edge(db);
  const double sa = kSign[a & 1];
  const double sb = kSign[b & 1];
  const Eigen::Vector3d ej = rm.col(kP[b]) + sb * rm.col(kQ[b]);                             // rm e_b
  const Eigen::Vector3d eij = rm.row(kP[a]).transpose() + sa * rm.row(kQ[a]).transpose();  // rmᵀ e_a
  const Eigen::Vector3d u = edge_direction(a).cross(ej);
  if (u.squaredNorm() < 4e-18) return false;
  const Eigen::Vector3d ub = edge_direction(b).cross(eij);
  return std::abs(u.dot(da)) >= R * max_abs(u) + Rj * max_abs(ub);
}

// ---- vertex–plane tables --------------------------------------------------------------------------------

// One grain ("own") against the other's planes, in the own body frame. Own vertices ±R e_k have index
// 2k + [minus] (physics.md §1.1); the other's planes are indexed by its sign triple, g = 4[σx<0] +
// 2[σy<0] + [σz<0], so g and 7 − g are antipodal.
struct Table {
  double d[6][8];           // signed distance of own vertex v to the other's plane g [d_p]
  std::uint32_t out[6];     // bit g set: d[v][g] > tol
  double reach[8];          // max over the OTHER's vertices of their distance to OWN plane g (other table)
  std::uint32_t reached;    // bit g set: reach[g] ≥ −tol
};

// Bit g set iff x[g] > tol, for the 8 entries of one table column.
inline std::uint32_t above_mask(const double* x, double tol) {
#if defined(__SSE2__)
  const __m128d tv = _mm_set1_pd(tol);
  const int m0 = _mm_movemask_pd(_mm_cmpgt_pd(_mm_loadu_pd(x), tv));
  const int m1 = _mm_movemask_pd(_mm_cmpgt_pd(_mm_loadu_pd(x + 2), tv));
  const int m2 = _mm_movemask_pd(_mm_cmpgt_pd(_mm_loadu_pd(x + 4), tv));
  const int m3 = _mm_movemask_pd(_mm_cmpgt_pd(_mm_loadu_pd(x + 6), tv));
  return static_cast<std::uint32_t>(m0 | (m1 << 2) | (m2 << 4) | (m3 << 6));
#else
  std::uint32_t m = 0;
  for (int g = 0; g < 8; ++g) m |= (x[g] > tol ? 1u : 0u) << g;
  return m;
#endif
}

// A pair of doubles as a GCC/Clang vector (SSE2 width, no -march needed; the arithmetic is lane-wise, so
// the results are those of scalar code).
using V2 = double __attribute__((vector_size(16)));

inline V2 swap_lanes(V2 x) { return V2{x[1], x[0]}; }
inline void store2(double* dst, V2 x) { __builtin_memcpy(dst, &x, sizeof x); }

// Bit g set iff x[g] ≥ lim (false for NaN), for the 8 entries of one table column.
inline std::uint32_t at_least_mask(const double* x, double lim) {
#if defined(__SSE2__)
  const __m128d tv = _mm_set1_pd(lim);
  const int m0 = _mm_movemask_pd(_mm_cmpge_pd(_mm_loadu_pd(x), tv));
  const int m1 = _mm_movemask_pd(_mm_cmpge_pd(_mm_loadu_pd(x + 2), tv));
  const int m2 = _mm_movemask_pd(_mm_cmpge_pd(_mm_loadu_pd(x + 4), tv));
  const int m3 = _mm_movemask_pd(_mm_cmpge_pd(_mm_loadu_pd(x + 6), tv));
  return static_cast<std::uint32_t>(m0 | (m1 << 2) | (m2 << 4) | (m3 << 6));
#else
  std::uint32_t m = 0;
  for (int g = 0; g < 8; ++g) m |= (x[g] >= lim ? 1u : 0u) << g;
  return m;
#endif
}

// above_mask(x, kInsideTol) of one table column held in four lane pairs (planes 0–1, 2–3, 4–5, 6–7), with
// two compare results packed per movmskps.
inline std::uint32_t above_mask(V2 x01, V2 x23, V2 x45, V2 x67) {
#if defined(__SSE2__)
  const __m128d tv = _mm_set1_pd(kInsideTol);
  const __m128 lo = _mm_shuffle_ps(_mm_castpd_ps(_mm_cmpgt_pd(reinterpret_cast<__m128d>(x01), tv)),
                                   _mm_castpd_ps(_mm_cmpgt_pd(reinterpret_cast<__m128d>(x23), tv)), _MM_SHUFFLE(2, 0, 2, 0));
  const __m128 hi = _mm_shuffle_ps(_mm_castpd_ps(_mm_cmpgt_pd(reinterpret_cast<__m128d>(x45), tv)),
                                   _mm_castpd_ps(_mm_cmpgt_pd(reinterpret_cast<__m128d>(x67), tv)), _MM_SHUFFLE(2, 0, 2, 0));
  return static_cast<std::uint32_t>(_mm_movemask_ps(lo) | (_mm_movemask_ps(hi) << 4));
#else
  const double x[8] = {x01[0], x01[1], x23[0], x23[1], x45[0], x45[1], x67[0], x67[1]};
  return above_mask(x, kInsideTol);
#endif
}

// rot: the other's body axes in the own frame (columns); c: the other's centre in the own frame. Entry
// d[v][g] is ±R n_g·e_k − (n_g·c + r_in) with n_g the other's unit normal g, built from the four normals of
// σx = +1 (n_{7−g} = −n_g) in SSE2-width lane pairs of planes (0,1) (2,3), reversed for (4,5) (6,7).
inline void fill_table(const Eigen::Matrix3d& rot, const Eigen::Vector3d& c, double r_own, double r_in_other,
                       Table& t) {
  const Eigen::Vector3d p = rot.col(0) + rot.col(1);
  const Eigen::Vector3d m = rot.col(0) - rot.col(1);
  Eigen::Vector3d n[4];  // other's normals of faces 0..3 (σx = +1), unit
  n[0] = (p + rot.col(2)) * kInvSqrt3;
  n[1] = (p - rot.col(2)) * kInvSqrt3;
  n[2] = (m + rot.col(2)) * kInvSqrt3;
  n[3] = (m - rot.col(2)) * kInvSqrt3;
  double e[4];
  for (int g = 0; g < 4; ++g) e[g] = n[g].dot(c);
  const V2 rin = {r_in_other, r_in_other};
  const V2 op01 = V2{e[0], e[1]} + rin;              // offsets of planes 0, 1
  const V2 op23 = V2{e[2], e[3]} + rin;              // 2, 3
  const V2 om32 = rin - V2{e[3], e[2]};              // 4, 5 (= 7 − 3, 7 − 2)
  const V2 om10 = rin - V2{e[1], e[0]};              // 6, 7
  for (int k = 0; k < 3; ++k) {
    const V2 rn01 = r_own * V2{n[0][k], n[1][k]};
    const V2 rn23 = r_own * V2{n[2][k], n[3][k]};
    const V2 rn32 = swap_lanes(rn23);
    const V2 rn10 = swap_lanes(rn01);
    double* dp = t.d[2 * k];      // +R e_k
    double* dm = t.d[2 * k + 1];  // −R e_k
    const V2 p0 = rn01 - op01;
    const V2 p1 = rn23 - op23;
    const V2 p2 = -rn32 - om32;
    const V2 p3 = -rn10 - om10;
    const V2 m0 = -rn01 - op01;
    const V2 m1 = -rn23 - op23;
    const V2 m2 = rn32 - om32;
    const V2 m3 = rn10 - om10;
    store2(dp, p0);
    store2(dp + 2, p1);
    store2(dp + 4, p2);
    store2(dp + 6, p3);
    store2(dm, m0);
    store2(dm + 2, m1);
    store2(dm + 4, m2);
    store2(dm + 6, m3);
    t.out[2 * k] = above_mask(p0, p1, p2, p3);
    t.out[2 * k + 1] = above_mask(m0, m1, m2, m3);
  }
}

// d[v][g] seen as an 8×6 column-major matrix (g fastest), for SSE2-width column reductions.
using TableMap = Eigen::Map<const Eigen::Matrix<double, 8, 6>>;

inline void fill_reach(const Table& other, Table& own) {
  Eigen::Map<Eigen::Matrix<double, 8, 1>>(own.reach) = TableMap(&other.d[0][0]).rowwise().maxCoeff();
  own.reached = at_least_mask(own.reach, -kInsideTol);
}

// Surface integrals over one grain's immersed faces, in its body frame, in reduced units: area2 = Σ a_f/A_f,
// s = Σ (a_f/A_f) σ_f, m = Σ a_f c_f/(A_f R), t = Σ (a_f c_f/(A_f R)) × σ_f.
struct Side {
  double area2 = 0.0;
  Eigen::Vector3d s = Eigen::Vector3d::Zero();
  Eigen::Vector3d m = Eigen::Vector3d::Zero();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  int n_facets = 0;
  std::uint32_t flags = kPairOk;
};

// A barycentric point (u, v) of a face is a V2.

// Sutherland–Hodgman on a barycentric polygon (u, v) with vertex distances d (inside: d ≤ tol), without
// data-dependent branches (every candidate is written, the output index advances by the predicate). The
// output has at most m + 1 vertices for a convex input; `q` must hold 2m + 1.
inline int clip_uv(const V2* p, const double* d, int m, V2* q) {
  V2 pa = p[m - 1];
  double da = d[m - 1];
  int ina = static_cast<int>(da <= kInsideTol);
  int k = 0;
  for (int b = 0; b < m; ++b) {
    const V2 pb = p[b];
    const double db = d[b];
    const int inb = static_cast<int>(db <= kInsideTol);
    // Used only when ina != inb (then da − db ≠ 0); otherwise it may be ±inf or NaN (no trap: IEEE
    // default), and the candidate written with it is overwritten by pb at the same index.
    const double t = da / (da - db);
    q[k] = pa + t * (pb - pa);
    k += ina ^ inb;
    q[k] = pb;
    k += inb;
    pa = pb;
    da = db;
    ina = inb;
  }
  return k;
}

// The bit of the first (lowest-index) largest of 8 values (no NaN).
inline std::uint32_t first_max_bit(const double* x) {
#if defined(__SSE2__)
  const __m128d x0 = _mm_load_pd(x);
  const __m128d x1 = _mm_load_pd(x + 2);
  const __m128d x2 = _mm_load_pd(x + 4);
  const __m128d x3 = _mm_load_pd(x + 6);
  const __m128d m = _mm_max_pd(_mm_max_pd(x0, x1), _mm_max_pd(x2, x3));
  const __m128d mm = _mm_max_pd(m, _mm_unpackhi_pd(m, m));
  const __m128d best = _mm_unpacklo_pd(mm, mm);
  const int e = _mm_movemask_pd(_mm_cmpeq_pd(x0, best)) | (_mm_movemask_pd(_mm_cmpeq_pd(x1, best)) << 2) |
                (_mm_movemask_pd(_mm_cmpeq_pd(x2, best)) << 4) | (_mm_movemask_pd(_mm_cmpeq_pd(x3, best)) << 6);
  const std::uint32_t eq = static_cast<std::uint32_t>(e);
  return eq & (0u - eq);
#else
  int k = 0;
  for (int g = 1; g < 8; ++g) k = x[g] > x[k] ? g : k;
  return 1u << k;
#endif
}

// clip_uv on the face triangle (0,0), (1,0), (0,1) with corner distances d0, d1, d2: the same vertices in
// the same order, bit for bit (pa + t (pb − pa) with these corners is (0, 1 − t), (t, 0), (1 − t, t)),
// without the loads and the vector arithmetic of the general loop.
inline int clip_unit_triangle(double d0, double d1, double d2, V2* q) {
  const int i0 = static_cast<int>(d0 <= kInsideTol);
  const int i1 = static_cast<int>(d1 <= kInsideTol);
  const int i2 = static_cast<int>(d2 <= kInsideTol);
  // As in clip_uv, a t is used only on an edge whose ends are on opposite sides.
  const double t20 = d2 / (d2 - d0);
  const double t01 = d0 / (d0 - d1);
  const double t12 = d1 / (d1 - d2);
  int k = 0;
  q[k] = V2{0.0, 1.0 - t20};
  k += i2 ^ i0;
  q[k] = V2{0.0, 0.0};
  k += i0;
  q[k] = V2{t01, 0.0};
  k += i0 ^ i1;
  q[k] = V2{1.0, 0.0};
  k += i1;
  q[k] = V2{1.0 - t12, t12};
  k += i1 ^ i2;
  q[k] = V2{0.0, 1.0};
  k += i2;
  return k;
}

// Clips the 8 faces of the own grain by the other's planes. `coplanar_rule`: apply the same-normal coplanar
// rule (for j's faces; `rot` = i's axes in j's frame, for the normals).
void clip_side(const Table& t, bool coplanar_rule, const Eigen::Matrix3d& rot, double r_own, Side& side) {
  std::uint32_t on[6];  // read only if any_on
  bool any_on = false;
  if (coplanar_rule) {
    if (TableMap(&t.d[0][0]).cwiseAbs().minCoeff() <= kInsideTol) {
      any_on = true;
      for (int v = 0; v < 6; ++v) {
        std::uint32_t mask = 0;
        for (int g = 0; g < 8; ++g) mask |= std::abs(t.d[v][g]) <= kInsideTol ? 1u << g : 0u;
        on[v] = mask;
      }
    }
  }
  // Faces to clip: the other grain reaches the face plane and no single plane has the face outside.
  std::uint32_t active = 0;
  {
    const std::uint32_t ab[4] = {t.out[0] & t.out[2], t.out[0] & t.out[3], t.out[1] & t.out[2], t.out[1] & t.out[3]};
    for (int f = 0; f < 8; ++f) {
      const std::uint32_t outside = ab[f >> 1] & t.out[4 + (f & 1)];  // corners v0, v1 | v2 of face f
      active |= static_cast<std::uint32_t>(outside == 0) << f;
    }
  }
  active &= t.reached;
  // The primary plane: the other's plane the own grain penetrates least deeply (largest minimum vertex
  // distance). At small overlaps it is the plane that cuts the faces down to the overlap, so it is clipped
  // first and the other planes of a face then mostly find nothing outside them (the cheap n_in == cnt path).
  std::uint32_t primary_bit = 0;
  {
    alignas(16) double depth[8];
    Eigen::Map<Eigen::Matrix<double, 8, 1>> depth_map(depth);
    depth_map = TableMap(&t.d[0][0]).rowwise().minCoeff();
    primary_bit = first_max_bit(depth);
  }
  constexpr int kBuf = 2 * kMaxPoly + 1;
  const double area_scale_tol = -1e-12 / (kFaceAreaPerR2 * r_own * r_own);
  for (; active != 0; active &= active - 1) {
    const int f = std::countr_zero(active);
    const int v0 = (f >> 2) & 1;
    const int v1 = 2 + ((f >> 1) & 1);
    const int v2 = 4 + (f & 1);
    const double sx = kSign[(f >> 2) & 1];
    const double sy = kSign[(f >> 1) & 1];
    const double sz = kSign[f & 1];
    if (any_on) {
      const std::uint32_t all_on = on[v0] & on[v1] & on[v2];
      bool skip = false;
      for (std::uint32_t mask = all_on; mask != 0; mask &= mask - 1) {
        const int g = std::countr_zero(mask);
        // the other's normal of face g in the own frame, up to the factor 1/√3
        const double gx = (g & 4) ? -1.0 : 1.0;
        const double gy = (g & 2) ? -1.0 : 1.0;
        const double gz = (g & 1) ? -1.0 : 1.0;
        const Eigen::Vector3d ng = gx * rot.col(0) + gy * rot.col(1) + gz * rot.col(2);
        if (sx * ng.x() + sy * ng.y() + sz * ng.z() > 0.0) skip = true;
      }
      if (skip) {
        side.flags |= kPairCoplanarFaceSkipped;
        continue;
      }
    }
    // The face as the barycentric triangle (0,0), (1,0), (0,1) (corners v0, v1, v2), clipped by every plane
    // it straddles; a plane is linear in (u, v) with the corner distances as coefficients.
    V2 buf[2][kBuf];
    double dd[kBuf];
    int cnt = 3;
    int cur = 0;
    std::uint32_t mask = t.out[v0] | t.out[v1] | t.out[v2];
    if (mask == 0) {  // the whole face is inside the other grain
      buf[0][0] = V2{0.0, 0.0};
      buf[0][1] = V2{1.0, 0.0};
      buf[0][2] = V2{0.0, 1.0};
    } else {
      // The first plane (the primary one if the face straddles it, else the lowest): the corner distances
      // are the table entries themselves (one is outside).
      const std::uint32_t first = (mask & primary_bit) != 0 ? primary_bit : (mask & (0u - mask));
      const int g = std::countr_zero(first);
      cnt = clip_unit_triangle(t.d[v0][g], t.d[v1][g], t.d[v2][g], buf[1]);
      cur = 1;
      mask ^= first;
    }
    for (; mask != 0 && cnt >= 3; mask &= mask - 1) {
      if (cnt > kMaxPoly) {
        side.flags |= kPairPolygonOverflow;
        cnt = 0;
        break;
      }
      const int g = std::countr_zero(mask);
      const double w0 = t.d[v0][g];
      const double du = t.d[v1][g] - w0;
      const double dv = t.d[v2][g] - w0;
      const V2* pc = buf[cur];
      int n_in = 0;
      for (int k = 0; k < cnt; ++k) {
        dd[k] = w0 + du * pc[k][0] + dv * pc[k][1];
        n_in += static_cast<int>(dd[k] <= kInsideTol);
      }
      if (n_in == cnt) continue;  // an earlier clip already removed the part outside this plane
      if (n_in == 0) {  // all outside: the face ends empty (as clip_uv would find)
        cnt = 0;
        break;
      }
      cnt = clip_uv(pc, dd, cnt, buf[1 - cur]);
      cur = 1 - cur;
    }
    if (cnt < 3) continue;
    // Triangle fan in (u, v): twice the area and twice the first moment, relative to the face.
    const V2* pp = buf[cur];
    const V2 p0 = pp[0];
    const V2 p03 = 3.0 * p0;
    V2 e = pp[1] - p0;
    double a2 = 0.0;
    V2 mm = V2{0.0, 0.0};
    for (int k = 1; k + 1 < cnt; ++k) {
      const V2 f2 = pp[k + 1] - p0;
      const double tri = e[0] * f2[1] - e[1] * f2[0];
      a2 += tri;
      mm += tri * (p03 + e + f2);
      e = f2;
    }
    const double mu = mm[0] * (1.0 / 3.0);
    const double mv = mm[1] * (1.0 / 3.0);
    if (a2 < area_scale_tol) side.flags |= kPairNegativeFacetArea;
    // c_f = R σ ⊙ (1 − ū − v̄, ū, v̄): first moment / (A_f R) = σ ⊙ (a2 − mu − mv, mu, mv).
    // mom × σ written out: the products with the ±1 entries are exact, so these are the bits of the cross
    // product (e.g. mom_y σ_z − mom_z σ_y = σ_y σ_z (mu − mv)).
    const double w = a2 - mu - mv;
    side.area2 += a2;
    side.s += Eigen::Vector3d(sx * a2, sy * a2, sz * a2);
    side.m += Eigen::Vector3d(sx * w, sy * mu, sz * mv);
    side.t += Eigen::Vector3d((sy * sz) * (mu - mv), (sx * sz) * (mv - w), (sx * sy) * (w - mu));
    ++side.n_facets;
  }
}

// The result of a pair separated by an edge×edge axis (in place: one named result keeps NRVO).
inline void separated_result(PairResult& r) {
  r = PairResult{};
  r.stage = PairStage::sat_reject;
}
inline void separated_result(detail::OctahedronContact& r) {
  r.volume = 0.0;
  r.flags = kPairOk;
  r.n_facets = 0;
  r.stage = PairStage::sat_reject;
}

// The kernel, writing into a PairResult (default-constructed: all zero) or an OctahedronContact (only
// volume, flags, stage and n_facets set up front; the vectors are written only for V > 0). The same
// arithmetic for both, so the results are bitwise the same.
template <class Out>
void octahedron_pair_into(const Eigen::Matrix3d& qi, double R, const Eigen::Matrix3d& qj, double Rj,
                          const Eigen::Vector3d& d, const ContactLaw& law, Out& r) {
  if (!d.allFinite()) {
    r.flags |= kPairNonFiniteInput;
    return;
  }
  const double rsum = R + Rj;
  if (d.squaredNorm() >= rsum * rsum) return;
  r.stage = PairStage::sat_reject;

  // First the face of each grain that faces the other (σ = sign of d in its body frame), before Rm is
  // formed: it separates most rejected pairs. Axis u = Q σ: |u·d| = ‖d_body‖₁, h = R, h_other = R' ‖Q'ᵀu‖∞.
  const Eigen::Vector3d da = qi.transpose() * d;  // r_j − r_i in i's body frame
  const double l1a = sum_abs(da);
  if (l1a >= R + kSqrt3Up * Rj) return;  // ‖Q_jᵀu‖∞ ≤ ‖u‖₂ = √3: separated whatever Q_j
  {
    const Eigen::Vector3d u = std::copysign(1.0, da.x()) * qi.col(0) + std::copysign(1.0, da.y()) * qi.col(1) +
                              std::copysign(1.0, da.z()) * qi.col(2);
    if (l1a >= R + Rj * max_abs(qj.transpose() * u)) return;
  }
  const Eigen::Vector3d db = qj.transpose() * d;  // r_j − r_i in j's body frame
  const double l1b = sum_abs(db);
  if (l1b >= Rj + kSqrt3Up * R) return;
  {
    const Eigen::Vector3d u = std::copysign(1.0, db.x()) * qj.col(0) + std::copysign(1.0, db.y()) * qj.col(1) +
                              std::copysign(1.0, db.z()) * qj.col(2);
    if (l1b >= Rj + R * max_abs(qi.transpose() * u)) return;
  }
  const Eigen::Matrix3d rm = qi.transpose() * qj;  // j body → i body
  // Overlap is certain (no separating axis can exist) if a point lies inside both grains: on the centre
  // segment (t ≤ R/‖da‖₁ inside i, 1 − t ≤ Rj/‖db‖₁ inside j), or a vertex of either grain; then the
  // remaining face axes are skipped. Otherwise the face axes, the facing edge×edge axis, and — only after
  // the clipping found no overlap (V > 0 proves there is none to find: most uncertain pairs overlap, and the
  // clipping is needed for them anyway) — all edge×edge axes decide.
  bool certain = R * l1b + Rj * l1a > (1.0 + 1e-12) * l1a * l1b;
  for (int k = 0; k < 3 && !certain; ++k) {
    const Eigen::Vector3d ck = Rj * rm.col(k);
    certain = sum_abs(da + ck) <= R || sum_abs(da - ck) <= R;
  }
  for (int k = 0; k < 3 && !certain; ++k) {
    const Eigen::Vector3d x = R * rm.row(k).transpose();
    certain = sum_abs(x - db) <= Rj || sum_abs(x + db) <= Rj;
  }
  // Face axes (unless overlap is certain): i's planes σ·x ≤ R against j (support Rj ‖rmᵀσ‖∞), then j's
  // planes against i.
  if (!certain) {
    const Eigen::Vector3d r0 = rm.row(0).transpose();
    const Eigen::Vector3d r1 = rm.row(1).transpose();
    const Eigen::Vector3d r2 = rm.row(2).transpose();
    const Eigen::Vector3d p01 = r0 + r1;
    const Eigen::Vector3d m01 = r0 - r1;
    const double s01 = da.x() + da.y();
    const double t01 = da.x() - da.y();
    if (std::abs(s01 + da.z()) >= R + Rj * max_abs(p01 + r2)) return;
    if (std::abs(s01 - da.z()) >= R + Rj * max_abs(p01 - r2)) return;
    if (std::abs(t01 + da.z()) >= R + Rj * max_abs(m01 + r2)) return;
    if (std::abs(t01 - da.z()) >= R + Rj * max_abs(m01 - r2)) return;
    const Eigen::Vector3d c0 = rm.col(0);
    const Eigen::Vector3d c1 = rm.col(1);
    const Eigen::Vector3d c2 = rm.col(2);
    const Eigen::Vector3d q01 = c0 + c1;
    const Eigen::Vector3d n01 = c0 - c1;
    const double u01 = db.x() + db.y();
    const double w01 = db.x() - db.y();
    if (std::abs(u01 + db.z()) >= Rj + R * max_abs(q01 + c2)) return;
    if (std::abs(u01 - db.z()) >= Rj + R * max_abs(q01 - c2)) return;
    if (std::abs(w01 + db.z()) >= Rj + R * max_abs(n01 + c2)) return;
    if (std::abs(w01 - db.z()) >= Rj + R * max_abs(n01 - c2)) return;
  }
  // A separating edge×edge axis: the result of a separated pair (stage sat_reject, nothing else set).
  if (!certain && facing_edge_axis_separates(rm, da, db, R, Rj)) return;
  const auto edge_separated = [&]() { return !certain && edge_axes_separate(rm, da, R, Rj); };
  r.stage = PairStage::clipped;

  const double rin_i = R * kInvSqrt3;
  const double rin_j = Rj * kInvSqrt3;
  const Eigen::Matrix3d rmt = rm.transpose();  // i body → j body
  Table ti;  // i's vertices against j's planes, i's frame
  Table tj;  // j's vertices against i's planes, j's frame
  fill_table(rm, da, R, rin_j, ti);
  fill_table(rmt, -db, Rj, rin_i, tj);
  fill_reach(tj, ti);
  fill_reach(ti, tj);
  Side si;
  Side sj;
  clip_side(ti, false, rmt, R, si);
  clip_side(tj, true, rmt, Rj, sj);
  r.flags |= si.flags | sj.flags;
  r.n_facets = si.n_facets + sj.n_facets;
  if (r.n_facets == 0) {
    if (edge_separated()) separated_result(r);
    return;
  }

  // Back to physical units (i's quantities in i's frame, j's in j's frame).
  const double afi = kFaceAreaPerR2 * R * R;
  const double afj = kFaceAreaPerR2 * Rj * Rj;
  const double area_i = afi * si.area2;
  const double area_j = afj * sj.area2;
  const Eigen::Vector3d s_i = (afi * kInvSqrt3) * si.s;
  const Eigen::Vector3d s_j = (afj * kInvSqrt3) * sj.s;
  const Eigen::Vector3d m_i = (afi * R) * si.m;
  const Eigen::Vector3d m_j = (afj * Rj) * sj.m;
  const Eigen::Vector3d t_i = (afi * R * kInvSqrt3) * si.t;
  const Eigen::Vector3d t_j = (afj * Rj * kInvSqrt3) * sj.t;
  const double area = area_i + area_j;
  if (!(area > 0.0)) {
    if (edge_separated()) separated_result(r);
    return;
  }
  // o: area-weighted centroid of the overlap surface (i's frame), then in j's frame.
  const Eigen::Vector3d o = (m_i + rm * m_j + area_j * da) / area;
  const Eigen::Vector3d oj = rmt * o - db;
  const double v = (rin_i * area_i - s_i.dot(o) + rin_j * area_j - s_j.dot(oj)) / 3.0;
  r.s_i.noalias() = qi * s_i;
  r.s_j.noalias() = qj * s_j;
  if ((r.s_i + r.s_j).norm() > 1e-9 * (area + 1.0)) r.flags |= kPairClosureViolated;
  if (!std::isfinite(v)) {
    r.flags |= kPairNonFiniteInput;
    r.s_i.setZero();
    r.s_j.setZero();
    return;
  }
  if (!(v > 0.0)) {
    if (edge_separated()) {
      separated_result(r);
      return;
    }
    if (v < -1e-15) r.flags |= kPairNegativeVolume;
    r.s_i.setZero();
    r.s_j.setZero();
    return;
  }
  r.volume = v;
  r.t_i.noalias() = qi * t_i;
  r.t_j.noalias() = qj * t_j;
  r.pressure = law.modulus * v / law.normalising_volume;
  r.energy = 0.5 * law.modulus * v * v / law.normalising_volume;
  r.force_i = -r.pressure * r.s_i;
  if constexpr (std::is_same_v<Out, PairResult>) r.force_j = -r.pressure * r.s_j;  // = −F_i to round-off
  r.moment_i = -r.pressure * r.t_i;
  r.moment_j = -r.pressure * r.t_j;
}

}  // namespace

namespace detail {

PairResult octahedron_pair(const Eigen::Matrix3d& qi, double R, const Eigen::Matrix3d& qj, double Rj,
                           const Eigen::Vector3d& d, const ContactLaw& law) {
  PairResult r;
  octahedron_pair_into(qi, R, qj, Rj, d, law, r);
  return r;
}

void octahedron_contact(const Eigen::Matrix3d& qi, double R, const Eigen::Matrix3d& qj, double Rj,
                        const Eigen::Vector3d& d, const ContactLaw& law, OctahedronContact& out) {
  out.volume = 0.0;
  out.flags = kPairOk;
  out.n_facets = 0;
  out.stage = PairStage::circumsphere_reject;
  octahedron_pair_into(qi, R, qj, Rj, d, law, out);
}

}  // namespace detail

namespace {

// Vertices forming the feature an octahedron presents along u (contact_type.hpp rule).
int feature_size(const OctahedronPose& p, const Eigen::Vector3d& u) {
  constexpr double kSinTol = 0.087155742747658174;  // sin(5°), kContactTypeToleranceDeg
  Eigen::Vector3d vtx[6];
  for (int k = 0; k < 3; ++k) {
    vtx[2 * k] = p.circumradius * p.rotation.col(k);
    vtx[2 * k + 1] = -vtx[2 * k];
  }
  int kstar = 0;
  double best = -1e300;
  for (int k = 0; k < 6; ++k) {
    const double h = u.dot(vtx[k]);
    if (h > best) {
      best = h;
      kstar = k;
    }
  }
  int count = 0;
  for (int k = 0; k < 6; ++k) {
    const Eigen::Vector3d e = vtx[kstar] - vtx[k];
    if (u.dot(e) <= kSinTol * e.norm()) ++count;
  }
  return count;
}

}  // namespace

OctahedronPose make_octahedron_pose(const Eigen::Quaterniond& q, double circumradius) {
  OctahedronPose p;
  p.rotation = q.normalized().toRotationMatrix();
  p.circumradius = circumradius;
  return p;
}

PairResult evaluate_octahedron_pair(const OctahedronPose& pi, const OctahedronPose& pj, const Eigen::Vector3d& d_ij,
                                    const ContactLaw& law) {
  return detail::octahedron_pair(pi.rotation, pi.circumradius, pj.rotation, pj.circumradius, d_ij, law);
}

ContactType classify_octahedron_contact(const OctahedronPose& pi, const OctahedronPose& pj,
                                        const Eigen::Vector3d& s_i) {
  const double ns = s_i.norm();
  if (!(ns > 0.0)) return ContactType::none;
  const Eigen::Vector3d u = s_i / ns;
  return contact_type_from_features(feature_size(pi, u), feature_size(pj, -u));
}

}  // namespace creepkit::core
