#include "creepkit/analysis/correlation_fft.hpp"

#include "correlation_common.hpp"
#include "pair_candidates.hpp"

#include "creepkit/core/pair_search.hpp"

#include <fftw3.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

namespace creepkit::analysis {
namespace {

std::mutex& planner_mutex() {
  static std::mutex m;  // FFTW's planner is not thread-safe (FFTW manual §5.4)
  return m;
}

bool is_friendly(int m) {
  for (const int p : {2, 3, 5, 7})
    while (m % p == 0) m /= p;
  return m == 1;
}

// Exact pair sum Σ γ_i γ_j and pair count (ordered pairs) on the bins k < nd, from the candidates of
// core::CellGrid (cell list in lattice coordinates). Blocks of grains own their accumulators, added in
// block order: independent of the thread count. Radius nd·width = w_min/2 (refused by the cell list)
// falls back to the O(N²) pair list.
void accumulate_near_field(const core::Cell& cell, const detail::ValidField& fld, const RadialBins& bins, int nd,
                           std::vector<double>& sum_gg, std::vector<double>& cnt) {
  const double r_near = bins.upper(nd - 1);
  const double inv_w = 1.0 / bins.width;
  if (!(r_near < 0.5 * cell.min_width())) {
    for (const detail::PairHit& p : detail::pairs_within(cell, fld.s, r_near)) {
      const int k = std::min(nd - 1, static_cast<int>(std::sqrt(p.r2) * inv_w));
      sum_gg[static_cast<std::size_t>(k)] += 2.0 * fld.g[static_cast<std::size_t>(p.i)] * fld.g[static_cast<std::size_t>(p.j)];
      cnt[static_cast<std::size_t>(k)] += 2.0;
    }
    return;
  }
  const core::CellGrid grid(cell, fld.s, r_near);
  const std::vector<Eigen::Vector3d>& w = grid.wrapped();
  const Eigen::Matrix3d h = cell.h();
  const double r2max = r_near * r_near;
  const std::int64_t n = grid.size();
  constexpr std::int64_t kBlock = 256;
  const std::int64_t nblk = (n + kBlock - 1) / kBlock;
  std::vector<double> part(static_cast<std::size_t>(nblk) * 2 * static_cast<std::size_t>(nd), 0.0);
#pragma omp parallel for schedule(dynamic, 1)
  for (std::int64_t b = 0; b < nblk; ++b) {
    double* pg = part.data() + static_cast<std::size_t>(b) * 2 * static_cast<std::size_t>(nd);
    double* pn = pg + nd;
    const std::int64_t hi = std::min(n, (b + 1) * kBlock);
    for (std::int64_t i = b * kBlock; i < hi; ++i) {
      const Eigen::Vector3d si = w[static_cast<std::size_t>(i)];
      const double gi = fld.g[static_cast<std::size_t>(i)];
      grid.for_each_candidate(i, [&](std::int64_t j) {
        if (j <= i) return;
        Eigen::Vector3d ds = w[static_cast<std::size_t>(j)] - si;
        for (int k = 0; k < 3; ++k) ds(k) -= detail::round_nearest(ds(k));
        const Eigen::Vector3d d = h * ds;
        const double r2 = d.squaredNorm();
        if (!(r2 < r2max)) return;
        const int k = std::min(nd - 1, static_cast<int>(std::sqrt(r2) * inv_w));
        pg[k] += 2.0 * gi * fld.g[static_cast<std::size_t>(j)];
        pn[k] += 2.0;
      });
    }
  }
  for (std::int64_t b = 0; b < nblk; ++b)
    for (int k = 0; k < nd; ++k) {
      sum_gg[static_cast<std::size_t>(k)] += part[static_cast<std::size_t>(b) * 2 * static_cast<std::size_t>(nd) + static_cast<std::size_t>(k)];
      cnt[static_cast<std::size_t>(k)] += part[static_cast<std::size_t>(b) * 2 * static_cast<std::size_t>(nd) + static_cast<std::size_t>(nd + k)];
    }
}

}  // namespace

int fft_friendly_size(int m_min) {
  int m = std::max(8, m_min);
  while (m % 2 != 0 || !is_friendly(m)) ++m;
  return m;
}

int fft_grid_size(const core::Cell& cell, double spacing) {
  if (!std::isfinite(spacing) || !(spacing > 0.0))
    throw std::invalid_argument("fft_grid_size: grid spacing = " + std::to_string(spacing) + " [d_p] must be > 0");
  const double len = std::max({cell.h().col(0).norm(), cell.h().col(1).norm(), cell.h().col(2).norm()});
  const double need = std::ceil(len / spacing - 1e-9);
  if (need > 2048.0)
    throw std::invalid_argument("fft_grid_size: spacing " + std::to_string(spacing) + " [d_p] needs M = " +
                                std::to_string(need) + " > 2048 grid points per axis");
  return fft_friendly_size(static_cast<int>(need));
}

struct CorrelationFft::Impl {
  int M = 0, Q = 0, P = 0;  // Q = M/2+1 complex per row, P = 2Q doubles per padded row
  RadialBins bins;
  int n_direct = 0;
  double* f = nullptr;
  double* n = nullptr;
  fftw_plan r2c_slab = nullptr, c2r_slab = nullptr, fwd_x = nullptr, bwd_x = nullptr;

  std::size_t slab() const { return static_cast<std::size_t>(M) * static_cast<std::size_t>(P); }
  std::size_t total() const { return static_cast<std::size_t>(M) * slab(); }

  ~Impl() {
    std::lock_guard<std::mutex> lock(planner_mutex());
    for (fftw_plan p : {r2c_slab, c2r_slab, fwd_x, bwd_x})
      if (p) fftw_destroy_plan(p);
    if (f) fftw_free(f);
    if (n) fftw_free(n);
  }

  void forward(double* buf) const {
    const std::int64_t m = M;
#pragma omp parallel for schedule(static)
    for (std::int64_t a = 0; a < m; ++a) {
      double* s = buf + static_cast<std::size_t>(a) * slab();
      fftw_execute_dft_r2c(r2c_slab, s, reinterpret_cast<fftw_complex*>(s));
    }
    fftw_complex* c = reinterpret_cast<fftw_complex*>(buf);
#pragma omp parallel for schedule(static)
    for (std::int64_t b = 0; b < m; ++b) {
      fftw_complex* row = c + static_cast<std::size_t>(b) * static_cast<std::size_t>(Q);
      fftw_execute_dft(fwd_x, row, row);
    }
  }

  void backward(double* buf) const {
    const std::int64_t m = M;
    fftw_complex* c = reinterpret_cast<fftw_complex*>(buf);
#pragma omp parallel for schedule(static)
    for (std::int64_t b = 0; b < m; ++b) {
      fftw_complex* row = c + static_cast<std::size_t>(b) * static_cast<std::size_t>(Q);
      fftw_execute_dft(bwd_x, row, row);
    }
#pragma omp parallel for schedule(static)
    for (std::int64_t a = 0; a < m; ++a) {
      double* s = buf + static_cast<std::size_t>(a) * slab();
      fftw_execute_dft_c2r(c2r_slab, reinterpret_cast<fftw_complex*>(s), s);
    }
  }

  // |X|² in place (imaginary part zeroed).
  void power(double* buf) const {
    const std::int64_t m = M;
    const std::size_t per = static_cast<std::size_t>(M) * static_cast<std::size_t>(Q);
#pragma omp parallel for schedule(static)
    for (std::int64_t a = 0; a < m; ++a) {
      double* s = buf + static_cast<std::size_t>(a) * slab();
      for (std::size_t k = 0; k < per; ++k) {
        const double re = s[2 * k], im = s[2 * k + 1];
        s[2 * k] = re * re + im * im;
        s[2 * k + 1] = 0.0;
      }
    }
  }
};

CorrelationFft::CorrelationFft(int grid_size, const RadialBins& bins, double r_direct) : impl_(new Impl) {
  if (grid_size < 8 || grid_size % 2 != 0)
    throw std::invalid_argument("CorrelationFft: grid size M = " + std::to_string(grid_size) +
                                " must be even and >= 8");
  if (!std::isfinite(r_direct) || r_direct < 0.0)
    throw std::invalid_argument("CorrelationFft: r_direct = " + std::to_string(r_direct) + " [d_p] must be >= 0");
  if (bins.count < 1 || !(bins.width > 0.0)) throw std::invalid_argument("CorrelationFft: no output bins");
  Impl& im = *impl_;
  im.M = grid_size;
  im.Q = grid_size / 2 + 1;
  im.P = 2 * im.Q;
  im.bins = bins;
  im.n_direct = std::min(bins.count, static_cast<int>(std::floor(r_direct / bins.width * (1.0 + 1e-9))));
  std::lock_guard<std::mutex> lock(planner_mutex());
  im.f = fftw_alloc_real(im.total());
  im.n = fftw_alloc_real(im.total());
  if (!im.f || !im.n) throw std::runtime_error("CorrelationFft: cannot allocate the M^3 grids, M = " + std::to_string(im.M));
  const int M = im.M, Q = im.Q, P = im.P;
  const int dims2[2] = {M, M};
  const int rembed[2] = {M, P};
  const int cembed[2] = {M, Q};
  fftw_complex* cf = reinterpret_cast<fftw_complex*>(im.f);
  im.r2c_slab = fftw_plan_many_dft_r2c(2, dims2, 1, im.f, rembed, 1, 0, cf, cembed, 1, 0, FFTW_ESTIMATE);
  im.c2r_slab = fftw_plan_many_dft_c2r(2, dims2, 1, cf, cembed, 1, 0, im.f, rembed, 1, 0, FFTW_ESTIMATE);
  const int dims1[1] = {M};
  const int stride_x = M * Q;  // complex elements between consecutive x
  im.fwd_x = fftw_plan_many_dft(1, dims1, Q, cf, nullptr, stride_x, 1, cf, nullptr, stride_x, 1, FFTW_FORWARD,
                                FFTW_ESTIMATE);
  im.bwd_x = fftw_plan_many_dft(1, dims1, Q, cf, nullptr, stride_x, 1, cf, nullptr, stride_x, 1, FFTW_BACKWARD,
                                FFTW_ESTIMATE);
  if (!im.r2c_slab || !im.c2r_slab || !im.fwd_x || !im.bwd_x)
    throw std::runtime_error("CorrelationFft: FFTW planning failed for M = " + std::to_string(M));
}

CorrelationFft::~CorrelationFft() = default;
CorrelationFft::CorrelationFft(CorrelationFft&&) noexcept = default;
CorrelationFft& CorrelationFft::operator=(CorrelationFft&&) noexcept = default;

int CorrelationFft::grid_size() const { return impl_->M; }
const RadialBins& CorrelationFft::bins() const { return impl_->bins; }
int CorrelationFft::direct_bins() const { return impl_->n_direct; }

CorrelationResult CorrelationFft::compute(const core::Cell& cell, std::span<const Eigen::Vector3d> s,
                                          std::span<const double> gamma, std::span<const std::uint8_t> valid) {
  Impl& im = *impl_;
  const RadialBins& bins = im.bins;
  const detail::ValidField fld = detail::extract_valid_field("CorrelationFft::compute", cell, s, gamma, valid, bins);
  const int M = im.M, nbins = bins.count, nd = im.n_direct;
  const std::int64_t mm = M;
  const std::size_t slab = im.slab();

  // 1. Nearest-grid-point assignment (serial, grain order).
#pragma omp parallel for schedule(static)
  for (std::int64_t a = 0; a < mm; ++a) {
    std::memset(im.f + static_cast<std::size_t>(a) * slab, 0, slab * sizeof(double));
    std::memset(im.n + static_cast<std::size_t>(a) * slab, 0, slab * sizeof(double));
  }
  for (std::size_t i = 0; i < fld.g.size(); ++i) {
    std::size_t idx[3];
    for (int k = 0; k < 3; ++k) {
      const double w = fld.s[i](k) - std::floor(fld.s[i](k));
      long m = static_cast<long>(detail::round_nearest(w * M));
      m %= M;
      if (m < 0) m += M;
      idx[k] = static_cast<std::size_t>(m);
    }
    const std::size_t lin = idx[0] * slab + idx[1] * static_cast<std::size_t>(im.P) + idx[2];
    im.f[lin] += fld.g[i];
    im.n[lin] += 1.0;
  }

  // 2. Wiener–Khinchin.
  im.forward(im.f);
  im.forward(im.n);
  im.power(im.f);
  im.power(im.n);
  im.backward(im.f);
  im.backward(im.n);

  // 3. Radial binning of the FFT bins k >= nd, per-slab accumulators added in slab order.
  const int nfft = nbins - nd;
  std::vector<double> sum_gg(static_cast<std::size_t>(nbins), 0.0), cnt(static_cast<std::size_t>(nbins), 0.0);
  std::vector<std::uint8_t> direct(static_cast<std::size_t>(nbins), 0);
  if (nfft > 0) {
    const Eigen::Matrix3d h = cell.h();
    const double inv_m = 1.0 / M;
    const double r_lo = bins.lower(nd), r_hi = bins.r_max();
    const double r_lo2 = r_lo * r_lo, r_hi2 = r_hi * r_hi;
    const double inv_w = 1.0 / bins.width;
    const double norm = 1.0 / (static_cast<double>(M) * M * M);
    std::vector<double> part_f(static_cast<std::size_t>(M) * static_cast<std::size_t>(nfft), 0.0);
    std::vector<double> part_n(part_f.size(), 0.0);
    const double h2sq = h.col(2).squaredNorm();
    std::vector<Eigen::Vector3d> col_c(static_cast<std::size_t>(M));
    for (int c = 0; c < M; ++c) col_c[static_cast<std::size_t>(c)] = h.col(2) * ((c >= M / 2 ? c - M : c) * inv_m);
#pragma omp parallel for schedule(static)
    for (std::int64_t a = 0; a < mm; ++a) {
      double* pf = part_f.data() + static_cast<std::size_t>(a) * static_cast<std::size_t>(nfft);
      double* pn = part_n.data() + static_cast<std::size_t>(a) * static_cast<std::size_t>(nfft);
      const int da = static_cast<int>(a) >= M / 2 ? static_cast<int>(a) - M : static_cast<int>(a);
      for (int b = 0; b < M; ++b) {
        const int db = b >= M / 2 ? b - M : b;
        const Eigen::Vector3d base = h.col(0) * (da * inv_m) + h.col(1) * (db * inv_m);
        const double* rf = im.f + static_cast<std::size_t>(a) * slab + static_cast<std::size_t>(b) * static_cast<std::size_t>(im.P);
        const double* rn = im.n + static_cast<std::size_t>(a) * slab + static_cast<std::size_t>(b) * static_cast<std::size_t>(im.P);
        // |base + t h_2/M|² < r_hi² only for t in an interval (quadratic in t): visit that range only
        // (widened by one, the exact test stays below).
        const double qa = h2sq * inv_m * inv_m, qb = 2.0 * base.dot(h.col(2)) * inv_m, qc = base.squaredNorm() - r_hi2;
        const double disc = qb * qb - 4.0 * qa * qc;
        if (disc < 0.0) continue;
        const double sq = std::sqrt(disc);
        const int t_lo = std::max(-M / 2, static_cast<int>(std::floor((-qb - sq) / (2.0 * qa))) - 1);
        const int t_hi = std::min(M / 2 - 1, static_cast<int>(std::ceil((-qb + sq) / (2.0 * qa))) + 1);
        for (int t = t_lo; t <= t_hi; ++t) {
          const int c = t < 0 ? t + M : t;
          const Eigen::Vector3d v = base + col_c[static_cast<std::size_t>(c)];
          const double r2 = v.squaredNorm();
          if (r2 < r_lo2 || !(r2 < r_hi2)) continue;
          if (a == 0 && b == 0 && c == 0) continue;
          const int k = std::min(nbins - 1, static_cast<int>(std::sqrt(r2) * inv_w)) - nd;
          if (k < 0) continue;
          pf[k] += rf[c];
          pn[k] += rn[c];
        }
      }
    }
    for (int a = 0; a < M; ++a)
      for (int k = 0; k < nfft; ++k) {
        sum_gg[static_cast<std::size_t>(nd + k)] += part_f[static_cast<std::size_t>(a) * static_cast<std::size_t>(nfft) + static_cast<std::size_t>(k)];
        cnt[static_cast<std::size_t>(nd + k)] += part_n[static_cast<std::size_t>(a) * static_cast<std::size_t>(nfft) + static_cast<std::size_t>(k)];
      }
    for (int k = nd; k < nbins; ++k) {
      sum_gg[static_cast<std::size_t>(k)] *= norm;
      cnt[static_cast<std::size_t>(k)] *= norm;
    }
  }

  // 4. Near field: exact pair sum over valid pairs below nd·width.
  if (nd > 0) {
    accumulate_near_field(cell, fld, bins, nd, sum_gg, cnt);
    for (int k = 0; k < nd; ++k) direct[static_cast<std::size_t>(k)] = 1;
  }
  return detail::finish_correlation(bins, fld, sum_gg, cnt, direct);
}

}  // namespace creepkit::analysis
