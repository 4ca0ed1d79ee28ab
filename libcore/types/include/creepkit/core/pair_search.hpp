#pragma once
// creepkit::core pair search — all pairs closer than a radius in a general triclinic periodic cell,
// by a cell list in lattice coordinates (docs/model.md §1.4).
//
// Units and conventions:
//  * s_i: lattice (fractional) coordinates, any real values (wrapped internally to [0,1)³).
//  * radius r [d_p]: must satisfy 0 < r < w_min/2 (Cell::check_cutoff), so that rounding gives the true
//    minimum image of every pair closer than r.
//  * d_ij = r_j − r_i = h (Δs − round(Δs)), Δs = s_j − s_i (from i to j, minimum-imaged) [d_p].
//  * A pair is reported iff |d_ij| < r (strict).
//
// Algorithm: the cell is cut into floor(w_k / r) bins along lattice axis k (w_k the perpendicular width).
// A pair closer than r has |Δs_k| ≤ |d|/w_k < 1/n_k along every axis, so it lies in the same or adjacent
// bins. An axis with fewer than 3 bins is not binned at all (one bin, every grain a candidate along that
// axis: all-pairs along it), so no bin is visited twice. Cost O(N) at fixed density for w ≥ 3r.
// The search is OpenMP-parallel over grains; its output does not depend on the thread count.
#include "creepkit/core/cell.hpp"

#include <Eigen/Core>

#include <cstdint>
#include <span>
#include <vector>

namespace creepkit::core {

/// One pair i < j with its minimum-image separation d = r_j − r_i [d_p].
struct PairSeparation {
  std::int64_t i = 0;
  std::int64_t j = 0;
  Eigen::Vector3d d = Eigen::Vector3d::Zero();
  friend bool operator==(const PairSeparation& a, const PairSeparation& b) {
    return a.i == b.i && a.j == b.j && a.d == b.d;
  }
};

/// A binning of grains in lattice coordinates: the cell list underlying find_pairs() and VerletList.
/// Holds a copy of the wrapped coordinates; cheap to build (two passes over the grains).
class CellGrid {
 public:
  /// Bins with floor(w_k / r) bins along axis k (1 bin if that is < 3). Throws std::invalid_argument
  /// (via Cell::check_cutoff) unless 0 < r < w_min/2 [d_p], or if some s_i is not finite.
  CellGrid(const Cell& cell, std::span<const Eigen::Vector3d> s, double r);

  /// Number of bins along each lattice axis (1 means "not binned": all-pairs along that axis).
  const Eigen::Vector3i& bins() const { return n_; }
  std::int64_t size() const { return static_cast<std::int64_t>(s_.size()); }
  /// The wrapped lattice coordinates (in [0,1)³), indexed like the input.
  const std::vector<Eigen::Vector3d>& wrapped() const { return s_; }
  const Cell& cell() const { return cell_; }
  double radius() const { return r_; }

  /// Calls f(j) for every candidate grain j ≠ i that may lie within r of grain i (each j at most once,
  /// in no particular order). Candidates include far grains; the caller measures the distance.
  template <class F>
  void for_each_candidate(std::int64_t i, F&& f) const;

  /// All j ≠ i (only j > i if upper_only) with |d_ij| < r, sorted by j, with their separations
  /// d_ij = r_j − r_i, appended to `out` as {i, j, d_ij}.
  void neighbors_of(std::int64_t i, std::vector<PairSeparation>& out, bool upper_only = false) const;

 private:
  Cell cell_;
  double r_ = 0.0;
  Eigen::Vector3i n_ = Eigen::Vector3i::Ones();
  std::vector<Eigen::Vector3d> s_;         // wrapped
  std::vector<std::int32_t> bin_of_;       // linear bin of each grain
  std::vector<std::int64_t> bin_start_;    // CSR over bins (size nbins+1)
  std::vector<std::int64_t> bin_members_;  // grain indices sorted by bin, ascending within a bin
  // Neighbour bin offsets per axis (−1,0,+1, or just 0 on an unbinned axis).
  int n_off_[3] = {1, 1, 1};
  int off_[3][3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
};

/// All pairs i < j with minimum-image |d_ij| < r [d_p], sorted by i then j, with d_ij = r_j − r_i.
/// s: lattice coordinates (any real values). Throws std::invalid_argument unless 0 < r < w_min/2 (the
/// message names "pair search radius" and prints w_min/2) or if some s_i is not finite.
std::vector<PairSeparation> find_pairs(const Cell& cell, std::span<const Eigen::Vector3d> s, double r);

namespace detail {
/// std::round(x) for |x| < 1.5 (differences of wrapped lattice coordinates lie in (−1, 1)), without the
/// libm call: halves round away from zero exactly as std::round does.
inline double round_small(double x) { return x >= 0.5 ? 1.0 : (x <= -0.5 ? -1.0 : 0.0); }
/// Minimum-image lattice difference Δs − round(Δs) for Δs = s_j − s_i of WRAPPED coordinates.
inline Eigen::Vector3d wrapped_difference(const Eigen::Vector3d& si, const Eigen::Vector3d& sj) {
  Eigen::Vector3d ds = sj - si;
  ds(0) -= round_small(ds(0));
  ds(1) -= round_small(ds(1));
  ds(2) -= round_small(ds(2));
  return ds;
}
}  // namespace detail

// ---- implementation of the template ------------------------------------------------------------------

template <class F>
void CellGrid::for_each_candidate(std::int64_t i, F&& f) const {
  const std::int32_t lin = bin_of_[static_cast<std::size_t>(i)];
  const int b0 = lin % n_(0);
  const int b1 = (lin / n_(0)) % n_(1);
  const int b2 = lin / (n_(0) * n_(1));
  for (int a2 = 0; a2 < n_off_[2]; ++a2) {
    int c2 = b2 + off_[2][a2];
    c2 = c2 < 0 ? c2 + n_(2) : (c2 >= n_(2) ? c2 - n_(2) : c2);
    for (int a1 = 0; a1 < n_off_[1]; ++a1) {
      int c1 = b1 + off_[1][a1];
      c1 = c1 < 0 ? c1 + n_(1) : (c1 >= n_(1) ? c1 - n_(1) : c1);
      for (int a0 = 0; a0 < n_off_[0]; ++a0) {
        int c0 = b0 + off_[0][a0];
        c0 = c0 < 0 ? c0 + n_(0) : (c0 >= n_(0) ? c0 - n_(0) : c0);
        const std::size_t c = static_cast<std::size_t>(c0 + n_(0) * (c1 + n_(1) * c2));
        for (std::int64_t k = bin_start_[c]; k < bin_start_[c + 1]; ++k) {
          const std::int64_t j = bin_members_[static_cast<std::size_t>(k)];
          if (j != i) f(j);
        }
      }
    }
  }
}

}  // namespace creepkit::core
