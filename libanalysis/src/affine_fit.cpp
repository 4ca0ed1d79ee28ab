#include "creepkit/analysis/affine_fit.hpp"

#include "creepkit/core/strain.hpp"
#include "pair_candidates.hpp"

#include <Eigen/LU>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace creepkit::analysis {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Sylvester's criterion: the symmetric matrix Y − t I is positive definite ⇔ λ_min(Y) > t.
bool min_eigen_above(const Eigen::Matrix3d& Y, double t) {
  const double a = Y(0, 0) - t, b = Y(1, 1) - t, c = Y(2, 2) - t;
  const double d = Y(0, 1), e = Y(0, 2), f = Y(1, 2);
  if (!(a > 0.0)) return false;
  if (!(a * b - d * d > 0.0)) return false;
  const double det = a * (b * c - f * f) - d * (d * c - f * e) + e * (d * f - b * e);
  return det > 0.0;
}

}  // namespace

const AffineFitResult& AffineFitter::fit(const Neighborhoods& nl, const core::Cell& cell_a,
                                         std::span<const Eigen::Vector3d> su_a, const core::Cell& cell_b,
                                         std::span<const Eigen::Vector3d> su_b) {
  const std::size_t n = nl.size();
  if (su_a.size() != n || su_b.size() != n)
    throw std::invalid_argument("fit_affine: neighbour list has " + std::to_string(n) + " grains but su_a has " +
                                std::to_string(su_a.size()) + " and su_b " + std::to_string(su_b.size()));
  const std::int64_t nn = static_cast<std::int64_t>(n);
  const Eigen::Matrix3d ha = cell_a.h(), hb = cell_b.h();
  const Eigen::Matrix3d dh = hb - ha;

  // Per-grain Cartesian position at t_a and displacement r(t_b) − r(t_a) = h_b (s_b − s_a) + (h_b − h_a) s_a.
  scratch_.resize(n);
#pragma omp parallel for schedule(static)
  for (std::int64_t i = 0; i < nn; ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    GrainScratch& g = scratch_[k];
    g.s = su_a[k];
    g.r.noalias() = ha * su_a[k];
    const Eigen::Vector3d ds = su_b[k] - su_a[k];
    g.u.noalias() = hb * ds;
    g.u.noalias() += dh * su_a[k];
  }
  for (std::size_t k = 0; k < n; ++k)
    if (!scratch_[k].r.allFinite() || !scratch_[k].u.allFinite())
      throw std::invalid_argument("fit_affine: non-finite lattice coordinates of grain " + std::to_string(k));

  AffineFitResult& res = result_;
  const bool tensors = options_.store_tensors;
  res.D2.resize(n);
  res.D.resize(n);
  res.eps_xx.resize(n);
  res.gamma.resize(n);
  res.n_neighbors.resize(n);
  res.valid.resize(n);
  res.affine_map.resize(tensors ? n : 0);
  res.strain.resize(tensors ? n : 0);
  const std::size_t max_deg = static_cast<std::size_t>(nl.max_count());
  const GrainScratch* gs = scratch_.data();
  const Eigen::Matrix3d nan3 = Eigen::Matrix3d::Constant(kNaN);

#pragma omp parallel
  {
    std::vector<Eigen::Vector3d> da_buf(max_deg), u_buf(max_deg);  // per thread, not per grain
#pragma omp for schedule(static, 512)
    for (std::int64_t ii = 0; ii < nn; ++ii) {
      const std::size_t i = static_cast<std::size_t>(ii);
      const std::int64_t b = nl.offset[i], e = nl.offset[i + 1];
      const int cnt = static_cast<int>(e - b);
      res.n_neighbors[i] = cnt;
      bool ok = cnt >= kMinNeighbors;
      Eigen::Matrix3d G;
      if (ok) {
        const Eigen::Vector3d si = gs[i].s, ri = gs[i].r, ui = gs[i].u;
        double y00 = 0, y01 = 0, y02 = 0, y11 = 0, y12 = 0, y22 = 0;
        Eigen::Matrix3d U = Eigen::Matrix3d::Zero();
        const std::int32_t* idx = nl.index.data() + b;
        for (int k = 0; k < cnt; ++k) {
          const std::size_t j = static_cast<std::size_t>(idx[k]);
          const GrainScratch& gj = gs[j];
          const Eigen::Vector3d dsa = gj.s - si;
          const Eigen::Vector3d img(detail::round_nearest(dsa(0)), detail::round_nearest(dsa(1)),
                                    detail::round_nearest(dsa(2)));
          Eigen::Vector3d d = gj.r - ri;
          Eigen::Vector3d u = gj.u - ui;
          if (img(0) != 0.0 || img(1) != 0.0 || img(2) != 0.0) {  // pair across the boundary at t_a
            d.noalias() -= ha * img;
            u.noalias() -= dh * img;
          }
          da_buf[static_cast<std::size_t>(k)] = d;
          u_buf[static_cast<std::size_t>(k)] = u;
          y00 += d(0) * d(0);
          y01 += d(0) * d(1);
          y02 += d(0) * d(2);
          y11 += d(1) * d(1);
          y12 += d(1) * d(2);
          y22 += d(2) * d(2);
          U.noalias() += u * d.transpose();
        }
        Eigen::Matrix3d Y;
        Y << y00, y01, y02, y01, y11, y12, y02, y12, y22;
        Eigen::Matrix3d Yinv;
        ok = min_eigen_above(Y, kMinEigenFraction * Y.trace());
        if (ok) Y.computeInverseWithCheck(Yinv, ok);
        if (ok) G.noalias() = U * Yinv;
      }
      if (!ok) {
        res.D2[i] = res.D[i] = res.eps_xx[i] = res.gamma[i] = kNaN;
        res.valid[i] = 0;
        if (tensors) res.affine_map[i] = res.strain[i] = nan3;
        continue;
      }
      double d2 = 0.0;
      for (int k = 0; k < cnt; ++k) {
        const Eigen::Vector3d r = u_buf[static_cast<std::size_t>(k)] - G * da_buf[static_cast<std::size_t>(k)];
        d2 += r.squaredNorm();
      }
      const Eigen::Matrix3d eps = 0.5 * (G + G.transpose() + G.transpose() * G);
      const core::StrainInvariants inv = core::strain_invariants(eps);
      res.D2[i] = d2;
      res.D[i] = std::sqrt(d2);
      res.eps_xx[i] = inv.eps_xx;
      res.gamma[i] = inv.gamma;
      res.valid[i] = 1;
      if (tensors) {
        res.affine_map[i] = Eigen::Matrix3d::Identity() + G;
        res.strain[i] = inv.E;
      }
    }
  }
  std::int64_t bad = 0;
  for (std::size_t i = 0; i < n; ++i) bad += res.valid[i] ? 0 : 1;
  res.n_invalid = bad;
  return res;
}

AffineFitResult fit_affine(const Neighborhoods& nl, const core::Cell& cell_a, std::span<const Eigen::Vector3d> su_a,
                           const core::Cell& cell_b, std::span<const Eigen::Vector3d> su_b,
                           const AffineFitOptions& options) {
  AffineFitter fitter(options);
  fitter.fit(nl, cell_a, su_a, cell_b, su_b);
  return fitter.result();
}

AffineFitResult fit_affine(const Neighborhoods& neighbors, const PairedFrames& p, const AffineFitOptions& options) {
  return fit_affine(neighbors, p.cell_a, p.su_a, p.cell_b, p.su_b, options);
}

}  // namespace creepkit::analysis
