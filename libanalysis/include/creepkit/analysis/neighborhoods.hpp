#pragma once
// creepkit::analysis::Neighborhoods — the neighbourhood N_i of every grain for one interval [t_a, t_b]
// (docs/model.md §7.1; not the dynamics' Verlet list, core::VerletList), stored as a FULL
// compressed-sparse-row (CSR) list: every unordered pair {i, j} appears in row i and in row j. Indices refer to the
// ascending-id order of PairedFrames. Rows are sorted ascending and free of duplicates and self-pairs, so
// every sum over a row has a fixed order whatever order the input listed the pairs in.
//
// The periodic image of a pair is NOT stored: it is fixed at t_a from the unwrapped lattice coordinates,
// n_ij = round(s^u_j(t_a) − s^u_i(t_a)), and recomputed wherever the pair is used (affine_fit.hpp). Both
// builders below guarantee |d_ij(t_a)| < w_min(t_a)/2 for cutoff pairs, so that rounding is the true
// minimum image at t_a; for stored contacts the contact itself guarantees it.
#include "creepkit/analysis/paired_frames.hpp"
#include "creepkit/core/cell.hpp"
#include "creepkit/core/frame.hpp"

#include <Eigen/Core>

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace creepkit::analysis {

struct Neighborhoods {
  std::vector<std::int64_t> offset{0};  ///< size N+1; row i is index[offset[i] .. offset[i+1])
  std::vector<std::int32_t> index;      ///< neighbour indices, ascending within each row

  std::size_t size() const { return offset.size() - 1; }
  std::int64_t count(std::size_t i) const { return offset[i + 1] - offset[i]; }
  std::span<const std::int32_t> row(std::size_t i) const {
    return {index.data() + offset[i], static_cast<std::size_t>(count(i))};
  }
  std::int64_t max_count() const;
  /// Number of unordered pairs (index.size() / 2).
  std::size_t pair_count() const { return index.size() / 2; }
};

/// Full CSR list of n grains from unordered pairs {i, j} (any order, duplicates and (j,i) repeats allowed).
/// Throws std::invalid_argument for i == j, an index outside [0, n), or n ≥ 2³¹.
Neighborhoods neighborhoods_from_pairs(std::size_t n, std::span<const std::array<std::int32_t, 2>> pairs);

/// The paper's neighbours (docs/model.md §7.1): the contacts stored in frame a (t_a), mapped to the
/// ascending-id order of `paired` (which must have been built from this frame a). A stored contact counts
/// when its overlap volume is > 0 or unknown (NaN); volume ≤ 0 is skipped. Throws std::invalid_argument if
/// frame a has no contact list, a contact index is out of range, or `paired` does not match the frame.
Neighborhoods neighbors_from_contacts(const core::Frame& a, const PairedFrames& paired);

/// All pairs with |d_ij(t_a)| < cutoff [d_p], minimum image in cell_a, from lattice coordinates s (any
/// wrapping). Throws std::invalid_argument unless 0 < cutoff < w_min(t_a)/2 (Cell::check_cutoff).
Neighborhoods neighbors_within(const core::Cell& cell_a, std::span<const Eigen::Vector3d> s, double cutoff);

/// neighbors_within(paired.cell_a, paired.su_a, cutoff).
Neighborhoods neighbors_within(const PairedFrames& paired, double cutoff);

}  // namespace creepkit::analysis
