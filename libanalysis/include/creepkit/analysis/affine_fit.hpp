#pragma once
// Per-grain best-fit affine map and non-affine residual (Falk & Langer 1998; docs/model.md §7.1–§7.2).
//
// For grain i with neighbours N_i (Neighborhoods, fixed at t_a):
//   n_ij    = round(s^u_j(t_a) − s^u_i(t_a))                 periodic image fixed at t_a
//   d_ij(t) = h(t) (s^u_j(t) − s^u_i(t) − n_ij)               [d_p], at t = t_a and t = t_b
//   X_i = Σ_j d_ij(t_b) ⊗ d_ij(t_a),  Y_i = Σ_j d_ij(t_a) ⊗ d_ij(t_a)                        [d_p²]
//   F_i = X_i Y_i⁻¹  (affine_map),  D²_i = Σ_j |d_ij(t_b) − F_i d_ij(t_a)|²  (plain sum)    [d_p²]
//   ε_i = (F_iᵀF_i − I)/2 (Green–Lagrange, tension-positive), ε_xx,i = (ε_i)_xx,
//   γ_i = sqrt((3/2) e:e), e = ε_i − tr(ε_i)/3 I (core::strain_invariants),  D_i = sqrt(D²_i)   [d_p]
// Validity: n_i ≥ 3 and λ_min(Y_i) > 1e−3 tr(Y_i) (tested exactly by Sylvester's criterion on
// Y_i − 1e−3 tr(Y_i) I). Invalid grains get valid = 0 and NaN in every floating output; n_invalid counts them.
//
// Numerics: the fit is done on displacements, u_ij = d_ij(t_b) − d_ij(t_a), with F_i = I + G_i,
// G_i = (Σ u ⊗ d_a) Y_i⁻¹, D²_i = Σ |u − G_i d_a|², ε_i = (G + Gᵀ + GᵀG)/2: algebraically identical to the
// formulas above, but free of the cancellation in FᵀF − I and |d_b − F d_a| at creep strains (1e-6).
// Per-grain displacements are formed as h_b (s_b − s_a) + (h_b − h_a) s_a. Y_i⁻¹ by Eigen's checked
// 3×3 inverse. OpenMP over grains; each thread writes only its own grains, so results are bitwise
// identical for any thread count.
#include "creepkit/analysis/neighborhoods.hpp"
#include "creepkit/analysis/paired_frames.hpp"
#include "creepkit/core/cell.hpp"

#include <Eigen/Core>

#include <cstdint>
#include <span>
#include <vector>

namespace creepkit::analysis {

struct AffineFitOptions {
  bool store_tensors = true;  ///< fill affine_map and strain (3×3 per grain); scalars are always filled
};

struct AffineFitResult {
  std::vector<Eigen::Matrix3d> affine_map;  ///< F_i (dimensionless); empty unless store_tensors
  std::vector<Eigen::Matrix3d> strain;      ///< ε_i (Green–Lagrange, dimensionless); empty unless store_tensors
  std::vector<double> D2;                   ///< D²_i [d_p²], plain sum over neighbours
  std::vector<double> D;                    ///< D_i = sqrt(D²_i) [d_p]
  std::vector<double> eps_xx;               ///< (ε_i)_xx (negative = shortened along x)
  std::vector<double> gamma;                ///< γ_i, deviatoric strain invariant with the paper's factor 3/2
  std::vector<std::int32_t> n_neighbors;    ///< n_i = #N_i
  std::vector<std::uint8_t> valid;          ///< 1 = valid fit
  std::int64_t n_invalid = 0;               ///< number of grains with valid = 0

  std::size_t size() const { return D2.size(); }
};

/// Relative eigenvalue threshold of the validity test: λ_min(Y) > kMinEigenFraction · tr(Y).
inline constexpr double kMinEigenFraction = 1e-3;
/// Minimum neighbour count of a valid fit.
inline constexpr int kMinNeighbors = 3;

/// Fits every grain. su_a, su_b: unwrapped lattice coordinates at t_a and t_b, same (ascending-id) order
/// as the neighbour list. Throws std::invalid_argument if the sizes differ or a coordinate is not finite.
AffineFitResult fit_affine(const Neighborhoods& neighbors, const core::Cell& cell_a,
                           std::span<const Eigen::Vector3d> su_a, const core::Cell& cell_b,
                           std::span<const Eigen::Vector3d> su_b, const AffineFitOptions& options = {});

/// fit_affine(neighbors, p.cell_a, p.su_a, p.cell_b, p.su_b, options).
AffineFitResult fit_affine(const Neighborhoods& neighbors, const PairedFrames& p,
                           const AffineFitOptions& options = {});

/// The same fit with buffers kept between calls: for a trajectory of many frame pairs of N grains, only
/// the first call allocates (result arrays and two N-vectors of scratch). Results are identical to
/// fit_affine(). Not thread-safe per object (the fit itself is OpenMP-parallel inside).
class AffineFitter {
 public:
  explicit AffineFitter(const AffineFitOptions& options = {}) : options_(options) {}
  /// Fits and returns the result held by this object (valid until the next call). Same preconditions
  /// and exceptions as fit_affine().
  const AffineFitResult& fit(const Neighborhoods& neighbors, const core::Cell& cell_a,
                             std::span<const Eigen::Vector3d> su_a, const core::Cell& cell_b,
                             std::span<const Eigen::Vector3d> su_b);
  const AffineFitResult& fit(const Neighborhoods& neighbors, const PairedFrames& p) {
    return fit(neighbors, p.cell_a, p.su_a, p.cell_b, p.su_b);
  }
  const AffineFitResult& result() const { return result_; }

 private:
  AffineFitOptions options_;
  AffineFitResult result_;
  struct GrainScratch {
    Eigen::Vector3d s;  // s^u(t_a)
    Eigen::Vector3d r;  // h_a s^u(t_a) [d_p]
    Eigen::Vector3d u;  // r(t_b) − r(t_a) [d_p]
  };
  std::vector<GrainScratch> scratch_;  // one contiguous record per grain: one gather per neighbour
};

}  // namespace creepkit::analysis
