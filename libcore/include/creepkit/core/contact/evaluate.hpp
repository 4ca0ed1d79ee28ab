#pragma once
// creepkit::core whole-configuration evaluation: forces, moments, energy and stresses of a State under the
// overlap-volume contact law (docs/model.md §2, §3.1–3.2), over a Verlet neighbour list.
//
// Definitions (all lab frame; sums over contacts i < j of the half list):
//   F_i = Σ_j F_{i←j}            [Y d_p²]    F_{j←i} := −F_{i←j} exactly (Newton's third law by construction)
//   F̃_i = hᵀ F_i = −∂U/∂s_i      [Y d_p³]    lattice force (the paper's SM Eq. 5)
//   M_i = Σ_j M_{i←j}            [Y d_p³]    moment about the centre r_i, M_i = −∂U/∂θ_i
//   U   = Σ_{i<j} Y V_ij²/(2V_p) [Y d_p³]
//   σ_c = (1/Ω) Σ_{i<j} F_{i←j} ⊗ (r_i − r_j)  [Y]   (r_i − r_j = −d_ij, minimum-imaged)
//   σ_int = sym(σ_c)  (COMPRESSIVE-POSITIVE; P_int = tr σ_int / 3)
//   σ̃_int = Ω h⁻¹ σ_int h⁻ᵀ = −2 ∂U/∂g at equilibrium   [Y d_p³]   (Cell::stress_to_lattice)
// Identities (tested): for h → (I+ε)h at fixed s, q: −∂U/∂ε = Ω σ_c (any h). The antisymmetric part A of σ_c
// has axial vector a = −(1/(2Ω)) Σ_i M_i (A x = a × x) and vanishes at mechanical equilibrium; in general
// dU = −Ω tr(σ_cᵀ dh h⁻¹) with dh the symmetric solution of dh h + h dh = dg (docs/model.md §3.2).
//
// Determinism (results bitwise independent of the OpenMP thread count):
//  * per-grain geometry computed once per evaluation, one grain per iteration (all-octahedron models: the
//    compact OctahedronPose of octahedron_kernel.hpp; otherwise make_grain_geometry);
//  * each half-list pair (i < j) evaluated ONCE by the thread owning row i, and each grain's force, moment
//    and counts summed over its partners in ascending index order, from zero. With the contact list
//    (options.collect_contacts) every overlapping pair goes to a compact per-row slot and the totals are
//    GATHERED over the full list (each thread writes only its own i). Without it (the dynamics) the grains
//    are cut into contiguous blocks, one per thread (direct_pass.cpp): a block's owner adds each pair
//    inside the block to both grains as it goes, and a pair between two blocks goes through a slot
//    (written in a first pass over all rows, read by both owners in that same order). The block size
//    changes only which pairs take a slot, never an addition's operands or order: the bits equal the
//    gather's, on any thread count. (Speed: a slot costs memory traffic, so grains numbered along the
//    Morton curve, few of whose pairs cross a block, scale best; docs/benchmarks.md, "Threads");
//  * energy, virial, counts: per-grain partials (row i, ascending j), summed in fixed blocks of grains and
//    the blocks added serially in block order. No floating-point reduction clauses, no atomics.
//  Because non-overlapping pairs contribute nothing, the results equal those of an all-pairs loop with the
//  same order bit for bit (forces, moments) whatever the skin.
//
// Errors: evaluate_configuration validates its inputs once (throws std::invalid_argument); inner loops never
// throw: non-finite per-grain results and kernel error bits are flagged per grain and counted.
#include "creepkit/core/cell.hpp"
#include "creepkit/core/contact/contact_type.hpp"
#include "creepkit/core/contact/octahedron_kernel.hpp"
#include "creepkit/core/contact/pair_kernel.hpp"
#include "creepkit/core/verlet_list.hpp"
#include "creepkit/core/shapes/convex_polyhedron.hpp"
#include "creepkit/core/shapes/grain_geometry.hpp"
#include "creepkit/core/state.hpp"

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <vector>

namespace creepkit::core {

/// The contact model of a packing: one shape per species and the overlap-volume law.
struct ContactModel {
  std::vector<ConvexPolyhedron> shapes;  ///< indexed by State::species (size ≥ 1)
  ContactLaw law;                        ///< Y [stress unit], V_p [d_p³]

  /// Monodisperse octahedra of in-sphere diameter d_p [d_p], modulus Y, V_p = the octahedron volume.
  static ContactModel octahedra(double d_p = 1.0, double modulus = 1.0);
  /// Largest possible interacting separation R_i + R_j ≤ 2 max_s R_s [d_p] (the neighbour list's r_c).
  double interaction_range() const;
  /// Throws std::invalid_argument if there is no shape or the law is invalid.
  void validate() const;
};

/// Number of ContactType values (for the per-type counts, indexed by static_cast<int>(type)).
inline constexpr int kNumContactTypes = 7;

/// Per-grain flag bits of Evaluation::grain_flags.
enum GrainFlag : std::uint8_t {
  kGrainOk = 0,
  kGrainNonFinite = 1u << 0,   ///< F_i or M_i not finite
  kGrainPairError = 1u << 1,   ///< a pair of this grain set a kernel error bit (kPairErrorMask)
};

/// One overlapping pair (V > 0), i < j.
struct ContactRecord {
  std::int64_t i = 0;
  std::int64_t j = 0;
  double volume = 0.0;                                  ///< V_ij [d_p³]
  double energy = 0.0;                                  ///< U_ij [Y d_p³]
  Eigen::Vector3d d = Eigen::Vector3d::Zero();          ///< d_ij = r_j − r_i, minimum-imaged [d_p]
  Eigen::Vector3d force = Eigen::Vector3d::Zero();      ///< F_{i←j} [Y d_p²]
  Eigen::Vector3d moment_i = Eigen::Vector3d::Zero();   ///< M_{i←j} about r_i [Y d_p³]
  Eigen::Vector3d moment_j = Eigen::Vector3d::Zero();   ///< M_{j←i} about r_j [Y d_p³]
  ContactType type = ContactType::none;                 ///< diagnostic label (none if not classified)
  std::uint32_t flags = kPairOk;                        ///< PairFlag bits of the kernel
};

struct EvaluationOptions {
  bool classify_contacts = true;   ///< contact-type labels (a few ns per contact)
  bool collect_contacts = true;    ///< fill Evaluation::contacts
  bool check_neighbor_list = true; ///< throw if the list is stale for this state (an O(N) check)
};

/// Everything one evaluation returns.
struct Evaluation {
  std::vector<Eigen::Vector3d> force;          ///< F_i [Y d_p²]
  std::vector<Eigen::Vector3d> lattice_force;  ///< F̃_i = hᵀ F_i [Y d_p³]
  std::vector<Eigen::Vector3d> moment;         ///< M_i about r_i [Y d_p³]
  std::vector<std::int32_t> contact_count;     ///< contacts (V > 0) of grain i
  std::vector<std::uint8_t> grain_flags;       ///< GrainFlag bits per grain
  double energy = 0.0;                         ///< U [Y d_p³]
  Eigen::Matrix3d sigma_c = Eigen::Matrix3d::Zero();            ///< Cartesian virial σ_c [Y]
  Eigen::Matrix3d sigma_int = Eigen::Matrix3d::Zero();          ///< sym(σ_c), compressive-positive [Y]
  Eigen::Matrix3d sigma_int_lattice = Eigen::Matrix3d::Zero();  ///< σ̃_int = Ω h⁻¹ σ_int h⁻ᵀ [Y d_p³]
  double pressure = 0.0;                                        ///< P_int = tr σ_int / 3 [Y]
  Eigen::Vector3d net_force = Eigen::Vector3d::Zero();          ///< Σ F_i (round-off only) [Y d_p²]
  Eigen::Vector3d net_moment = Eigen::Vector3d::Zero();         ///< Σ M_i [Y d_p³]
  std::int64_t n_pairs_tested = 0;   ///< half-list pairs examined
  std::int64_t n_contacts = 0;       ///< pairs with V > 0
  std::array<std::int64_t, kNumContactTypes> contact_type_counts{};  ///< by ContactType (none = unclassified)
  double max_overlap_volume = 0.0;   ///< max V_ij [d_p³]
  std::int64_t n_pair_errors = 0;    ///< pairs with a kernel error bit
  std::uint32_t pair_flags = kPairOk;///< OR of all kernel flag bits
  std::int64_t n_flagged_grains = 0; ///< grains with any GrainFlag bit
  std::vector<ContactRecord> contacts; ///< overlapping pairs, sorted by i then j (if collected)

  /// Coordination 2 N_c / N (contacts per grain, counting each contact for both grains).
  double contacts_per_grain() const {
    return force.empty() ? 0.0 : 2.0 * static_cast<double>(n_contacts) / static_cast<double>(force.size());
  }
  /// No flagged grain and no kernel error.
  bool ok() const { return n_flagged_grains == 0 && n_pair_errors == 0; }
};

namespace detail {
struct ContactSlot {
  Eigen::Vector3d force;     // F_{i←j}
  Eigen::Vector3d moment_i;  // M_{i←j}
  Eigen::Vector3d moment_j;  // M_{j←i}
  std::uint32_t flags;
  std::uint32_t contact;     // 1: V > 0 (else a pair error with zero vectors)
};
struct GrainPartial {
  double energy;
  Eigen::Matrix3d virial;  // Σ_{j>i} F_{i←j} ⊗ (−d_ij)
  double vmax;
  std::int64_t n_contacts;
  std::int64_t n_errors;
  std::uint32_t flags_or;
  std::array<std::int64_t, kNumContactTypes> types;
};
}  // namespace detail

/// Scratch space reused across evaluations (no allocation once sized).
struct EvaluationWorkspace {
  std::vector<GrainGeometry> geometry;        // per grain, models with a non-octahedron shape
  std::vector<OctahedronPose> poses;          // per grain, all-octahedron models (compact kernel)
  std::vector<std::int32_t> contact_of_pair;  // per half pair: slot index or −1
  std::vector<detail::ContactSlot> slots;     // compact per-row slots (row i starts at half_offsets[i])
  // Per slot, with EvaluationOptions::collect_contacts (for the contact list) and for the pairs that leave
  // their block in the direct pass:
  std::vector<double> slot_volume, slot_energy;
  std::vector<Eigen::Vector3d> slot_d;
  std::vector<std::uint8_t> slot_type;
  std::vector<detail::GrainPartial> partial;
  std::vector<std::uint32_t> outward_flags;   // per grain: kernel flags of its row's pairs leaving its block
};

/// Evaluates `state` under `model` using the neighbour list `nl` (built for this N, interaction range ≥
/// model.interaction_range(), and — if options.check_neighbor_list — valid for state.cell and state.s).
/// Throws std::invalid_argument on a bad state, model or list. Writes every field of `out`.
void evaluate_configuration(const State& state, const ContactModel& model, const VerletList& nl,
                            Evaluation& out, EvaluationWorkspace& workspace,
                            const EvaluationOptions& options = {});

/// Convenience form (allocates a workspace).
Evaluation evaluate_configuration(const State& state, const ContactModel& model, const VerletList& nl,
                                  const EvaluationOptions& options = {});

/// Convenience form that builds a neighbour list (skin 0) for this one state.
Evaluation evaluate_configuration(const State& state, const ContactModel& model,
                                  const EvaluationOptions& options = {});

}  // namespace creepkit::core
