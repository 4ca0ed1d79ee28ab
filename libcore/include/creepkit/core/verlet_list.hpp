#pragma once
// creepkit::core::VerletList — Verlet list with skin on top of the lattice cell list (pair_search.hpp),
// for a triclinic, DEFORMING periodic cell (docs/model.md §1.4, §2.3; docs/neighbors-and-stress.md, HOOMD's distance check).
//
// Units: lengths [d_p]; s lattice coordinates (any real values, wrapped internally).
//  * interaction range r_c: pairs that can interact have |d_ij| < r_c (2R for one species of
//    circumradius R; R_i + R_j ≤ 2 R_max in general).
//  * skin δ (default 0.3 d_p, docs/model.md §2.3); list radius r_L = r_c + δ.
//  * A build stores every pair with minimum-image |d_ij| < r_L at the build configuration (s⁰, h₀) and
//    refuses (std::invalid_argument) a list radius r_L ≥ w_min/2 of the cell it is built in — unless the
//    list was made with SkinFit::kShrinkToFit: then each build uses fitted_skin(δ, r_c, h₀), the
//    requested skin when it fits and half the room ½ (w_min/2 − r_c) otherwise, and refuses only a cell
//    with w_min/2 ≤ r_c, where no list can hold the contact range. The skin in use is thus a function of
//    the build cell alone (deterministic, thread-count independent); forces do not depend on it.
//
// Rebuild criterion (derived in docs/neighbors-and-stress.md): with the affine map F = h h₀⁻¹ and the
// non-affine displacement u_i = r_i − F r_i⁰ = h (s_i − s_i⁰) (minimum-imaged), a pair closer than r_c
// now satisfies |d⁰| ≤ ‖F⁻¹‖ (|d| + |u_i| + |u_j|) < (r_c + 2 u_max)/λ_min(F), λ_min the smallest
// singular value of F (the smallest stretch). The list is therefore complete for r_c while
//     u_max < d_allow = ½ (λ_min(F) r_L − r_c),
// and must be rebuilt as soon as any |u_i| ≥ d_allow (or d_allow ≤ 0, or r_L ≥ w_min/2 now). With skin 0
// the list holds the pairs within r_c exactly and is rebuilt whenever a grain or the cell has moved.
// For a cell at rest (F = I) this is the familiar "half the skin".
//
// Layout: the FULL list (each grain's neighbours j ≠ i, ascending j: gather-style per-grain sums) in CSR
// form, and the HALF list (pairs i < j, sorted by i then j) as the upper part of each full row.
// full_to_half() maps every full-list entry to its half-list pair index. Builds are OpenMP-parallel and
// the lists do not depend on the thread count.
#include "creepkit/core/cell.hpp"

#include <Eigen/Core>

#include <cstdint>
#include <span>
#include <vector>

namespace creepkit::core {

/// Default Verlet skin [d_p] (docs/model.md §2.3).
inline constexpr double kDefaultSkin = 0.3;

/// What a build does when r_c + δ does not fit below w_min/2 of the cell.
enum class SkinFit {
  kFixed,        ///< refuse (std::invalid_argument): the skin is exactly the requested one
  kShrinkToFit,  ///< use fitted_skin(): a smaller skin for this build
};

/// The skin [d_p] a list of interaction range r_c [d_p] uses in `cell` when `requested` [d_p] may shrink:
/// `requested` if r_c + requested < w_min/2, else ½ (w_min/2 − r_c) (half the room between the contact
/// range and the minimum-image bound, leaving the other half for the cell to shrink before a rebuild).
/// Pre: r_c < w_min/2 (else no skin fits; VerletList::build throws).
double fitted_skin(double requested, double interaction_range, const Cell& cell);

/// A list's skin in use and the minimum-image bound it was fitted to.
struct ListSkin {
  double skin = 0.0;        ///< [d_p]
  double half_width = 0.0;  ///< w_min/2 of the cell of the last build [d_p]
};

class VerletList {
 public:
  /// interaction_range r_c > 0 and skin ≥ 0 [d_p], both finite; throws std::invalid_argument otherwise
  /// ("VerletList: skin = -0.1 must be >= 0 [d_p]").
  explicit VerletList(double interaction_range, double skin = kDefaultSkin, SkinFit fit = SkinFit::kFixed);

  /// Builds the lists for the configuration (cell, s). Throws std::invalid_argument if some s_i is not
  /// finite, if r_c ≥ w_min/2 (the message names w_min/2, r_c and N: too few grains for the cell), and
  /// with SkinFit::kFixed if r_c + δ ≥ w_min/2 (the message names the list radius, r_c, δ and w_min/2).
  void build(const Cell& cell, std::span<const Eigen::Vector3d> s);

  /// True if the lists are not valid for (cell, s): never built, different N, r_L ≥ w_min/2 of `cell`,
  /// d_allow(cell) ≤ 0, or some grain moved non-affinely by ≥ d_allow since the build. O(N), parallel.
  bool needs_rebuild(const Cell& cell, std::span<const Eigen::Vector3d> s) const;

  /// Rebuilds if needs_rebuild(); returns true if it did.
  bool update(const Cell& cell, std::span<const Eigen::Vector3d> s);

  /// The allowed non-affine drift d_allow = ½ (λ_min(h h₀⁻¹) r_L − r_c) for the cell `cell` [d_p]
  /// (negative: rebuild needed whatever the displacements). Pre: built.
  double allowed_drift(const Cell& cell) const;
  /// Largest non-affine displacement max_i |h (s_i − s_i⁰)| since the build [d_p]. Pre: built, same N.
  double max_displacement(const Cell& cell, std::span<const Eigen::Vector3d> s) const;

  double interaction_range() const { return r_c_; }
  /// The skin in use [d_p]: the requested one, or (kShrinkToFit) the fitted_skin of the last build.
  double skin() const { return skin_; }
  double requested_skin() const { return requested_skin_; }
  double list_radius() const { return r_c_ + skin_; }
  /// skin() and w_min/2 of the cell of the last build. Pre: built.
  ListSkin skin_in_use() const { return {skin_, 0.5 * cell0_.min_width()}; }
  /// The skin a build in `cell` would use, and that cell's w_min/2: a function of the cell alone (what
  /// outputs record, so that a resumed run records what the uninterrupted one does). Pre: r_c < w_min/2.
  ListSkin skin_for(const Cell& cell) const;
  bool built() const { return built_; }
  /// Number of builds so far.
  std::uint64_t n_builds() const { return n_builds_; }
  /// Number of grains at the last build.
  std::int64_t size() const { return static_cast<std::int64_t>(full_offset_.empty() ? 0 : full_offset_.size() - 1); }
  /// The cell of the last build.
  const Cell& build_cell() const { return cell0_; }

  // ---- full list: row i = neighbours j ≠ i with |d⁰_ij| < r_L, ascending j -----------------------------
  std::span<const std::int32_t> neighbors(std::int64_t i) const {
    const std::size_t a = static_cast<std::size_t>(full_offset_[static_cast<std::size_t>(i)]);
    const std::size_t b = static_cast<std::size_t>(full_offset_[static_cast<std::size_t>(i) + 1]);
    return {full_index_.data() + a, b - a};
  }
  const std::vector<std::int64_t>& full_offsets() const { return full_offset_; }  ///< size N+1
  const std::vector<std::int32_t>& full_indices() const { return full_index_; }
  /// Half-list pair index of every full-list entry (same length as full_indices()).
  const std::vector<std::int64_t>& full_to_half() const { return full_to_half_; }

  // ---- half list: pairs (i, j), i < j, sorted by i then j; row i = pairs [half_offsets()[i], [i+1]) ----
  std::int64_t n_pairs() const { return static_cast<std::int64_t>(half_j_.size()); }
  const std::vector<std::int64_t>& half_offsets() const { return half_offset_; }  ///< size N+1
  const std::vector<std::int32_t>& half_j() const { return half_j_; }              ///< j of each pair
  /// First grain i of each pair (derived, for convenience).
  const std::vector<std::int32_t>& half_i() const { return half_i_; }

 private:
  double r_c_;
  double requested_skin_;
  double skin_;
  SkinFit fit_;
  bool built_ = false;
  std::uint64_t n_builds_ = 0;
  Cell cell0_;
  std::vector<Eigen::Vector3d> s0_;  // wrapped lattice coordinates at the build
  std::vector<std::int64_t> full_offset_;
  std::vector<std::int32_t> full_index_;
  std::vector<std::int64_t> full_to_half_;
  std::vector<std::int64_t> half_offset_;
  std::vector<std::int32_t> half_i_;
  std::vector<std::int32_t> half_j_;
};

}  // namespace creepkit::core
