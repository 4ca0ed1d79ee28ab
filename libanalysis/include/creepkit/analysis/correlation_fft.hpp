#pragma once
// FFT estimator of C_γ(r) with a direct near field (docs/model.md §7.5, the paper's Eq. 4).
//
// Far field (FFT): an M³ grid in LATTICE coordinates of the (triclinic) cell at t_a. Nearest-grid-point
// assignment of the valid grains: grain i goes to m_i = round(M s_i) mod M (s wrapped to [0,1)), giving
// f(m) = Σ_{i∈m} γ_i and n(m) = Σ_{i∈m} 1. Wiener–Khinchin: A_f = IFFT(|FFT f|²), A_n = IFFT(|FFT n|²)
// (periodic lags). Each lag Δm ≠ 0 maps to Δs = Δm/M wrapped to [−½, ½) and Δr = |h Δs| [d_p] (this is
// the minimum image whenever Δr < w_min/2), binned on the output bins:
//   C(bin) = (Σ_bin A_f / Σ_bin A_n − γ̄²) / (⟨γ²⟩ − γ̄²).
// This is the pair estimator with separations snapped to the grid (error up to ~ one grid diagonal).
// Near field (direct): bins lying entirely below r_direct (default 3 d_p), i.e. k < floor(r_direct/width),
// come from the exact pair sum over valid pairs within k·width (pair search in lattice coordinates), so
// that grid snapping cannot distort the steep short-range part (a pure FFT estimator was seen to invent a
// zero crossing at 0.6 d_p where the pair sum crosses at 3.7 d_p). r_direct = 0 gives the pure FFT estimator.
//
// Transforms: FFTW (double, FFTW_ESTIMATE, plans made once in the constructor and reused for every frame
// pair). The 3D real transform is done as 2D r2c/c2r transforms of the M x-slabs plus 1D c2c transforms
// along x, one plan each, executed by OpenMP threads on disjoint slabs/rows with FFTW's new-array execute.
// Every slab and row is transformed by the same plan whatever thread runs it, and all binning sums run in
// fixed per-slab accumulators added in slab order, so the result is bitwise identical for any thread
// count (FFTW's own threaded plans, fftw3_omp, choose their decomposition from the thread count and are
// therefore neither used nor linked). Memory: 2 · M²·2(M/2+1) doubles (24 MB at M = 144, 194 MB at
// M = 288).
//
// Thread safety: construction (FFTW planning) is serialised by an internal mutex, as FFTW's planner is not
// thread-safe; one CorrelationFft object must not run compute() from two threads at once.
#include "creepkit/analysis/correlation_result.hpp"
#include "creepkit/analysis/radial_bins.hpp"
#include "creepkit/core/cell.hpp"

#include <Eigen/Core>

#include <cstdint>
#include <memory>
#include <span>

namespace creepkit::analysis {

/// The smallest M ≥ max_k |a_k| / spacing of the form 2^a 3^b 5^c 7^d with M even (FFT-friendly), so the
/// grid step along every lattice vector is ≤ spacing [d_p] (default d_p/8). Throws std::invalid_argument
/// if spacing ≤ 0 or M would exceed 2048.
int fft_grid_size(const core::Cell& cell, double spacing = 0.125);

/// The smallest FFT-friendly even M ≥ m_min (2^a 3^b 5^c 7^d).
int fft_friendly_size(int m_min);

class CorrelationFft {
 public:
  /// grid_size: M (even, ≥ 8); bins: output bins; r_direct [d_p] ≥ 0: near-field radius (see above).
  /// Throws std::invalid_argument for an odd or too small M, r_direct < 0, or an FFTW planning failure.
  CorrelationFft(int grid_size, const RadialBins& bins, double r_direct = 3.0);
  ~CorrelationFft();
  CorrelationFft(CorrelationFft&&) noexcept;
  CorrelationFft& operator=(CorrelationFft&&) noexcept;
  CorrelationFft(const CorrelationFft&) = delete;
  CorrelationFft& operator=(const CorrelationFft&) = delete;

  int grid_size() const;
  const RadialBins& bins() const;
  /// Number of leading bins computed by the direct pair sum.
  int direct_bins() const;

  /// C_γ of the field gamma (valid grains only) at lattice coordinates s (any wrapping) in `cell` (t_a).
  /// Throws std::invalid_argument if sizes differ, bins.r_max() > w_min/2 of the cell, fewer than 2 grains
  /// are valid, or the field has no variance above round-off (correlation_field.hpp).
  CorrelationResult compute(const core::Cell& cell, std::span<const Eigen::Vector3d> s,
                            std::span<const double> gamma, std::span<const std::uint8_t> valid);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace creepkit::analysis
