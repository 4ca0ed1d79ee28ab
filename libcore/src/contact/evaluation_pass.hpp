#pragma once
// Private to libcore's configuration evaluation (evaluate_configuration.cpp, direct_pass.cpp): what the
// phases of one evaluation share, and the pair loop over a range of one row's pairs with its three sinks.
// Determinism as in contact/evaluate.hpp: each pair evaluated once; its terms reach a grain and a row's
// partials in a fixed order, whatever the thread count.
#include "creepkit/core/contact/evaluate.hpp"
#include "creepkit/core/contact/octahedron_kernel.hpp"
#include "creepkit/core/pair_search.hpp"
#include "octahedron_contact.hpp"

#include <algorithm>
#include <cstdint>
#include <vector>

namespace creepkit::core::evaluation_phases {

constexpr std::int64_t kChunk = 32;  // grains per dynamic-schedule chunk (load balance only)

inline void zero_partial(detail::GrainPartial& p) {
  p.energy = 0.0;
  p.virial.setZero();
  p.vmax = 0.0;
  p.n_contacts = 0;
  p.n_errors = 0;
  p.flags_or = 0;
  p.types.fill(0);
}

// What the phases of one evaluation share: the inputs, the outputs, and the choices made once.
struct Pass {
  const State& state;
  const ContactModel& model;
  const VerletList& nl;
  const EvaluationOptions& options;
  Evaluation& out;
  EvaluationWorkspace& ws;
  std::int64_t n;       // grains
  bool par;             // n ≥ kParallelMin: the loops run in parallel
  bool octahedra_only;  // the compact OctahedronPose path
  bool direct;          // no contact list: the pair pass adds to the grains itself, block by block
  std::int64_t block;   // direct: grains per owned block (n: one block, no slot at all)
};

// ---- pairs: each half-list pair once, by the owner of row i -------------------------------------------
// With the contact list every pair goes to its slot and evaluate_configuration.cpp gathers them per grain
// over the full list, ascending partner; without it (the dynamics) direct_pass.cpp adds each pair to
// both grains in that same order, through slots only for the pairs that cross its blocks.

// Each row's pairs in batches of kBatch: first every separation and the circumsphere test, without a branch
// (the candidates' loads overlap, and the test, unpredictable, decides only how far the batch's count
// moves), the poses of the candidates prefetched; then the kernel on the candidates, ascending p.
constexpr std::int64_t kBatch = 32;

// Where record() puts a pair's result: its slot (the gather reads it; row i's partials take its terms),
// both grains directly (an owned block's own pairs, with row i's partials), or its slot with the energy,
// volume, separation and type as well (a pair leaving its block: the owner of row i takes its terms from
// the slot later, in row order, so row i's partials see them in the same order as the other sinks).
enum class Sink { slots, both_grains, outward_slots };

// What the pair pass reads for every row, set once per evaluation.
struct PairPass {
  const Pass& e;
  const Eigen::Matrix3d& h;
  const std::vector<std::int64_t>& half_off;
  const std::vector<std::int32_t>& half_j;
  ContactLaw law;
  bool collect;     // the contact list: per-slot volume, energy, separation and type
  bool classify;    // contact-type labels
  // One circumradius for all shapes (one species, the usual case): the circumsphere test needs no per-grain
  // load, and the rejected pairs (most candidates) touch only j's coordinates.
  double r_common;
  bool one_radius;
  Sink sink;
};

// Row i during the pair pass: its partial sums and its next slot.
struct Row {
  std::size_t ui;
  detail::GrainPartial& part;
  std::int64_t slot;
};

// One batch's candidate pairs: half-list index, separation d and (octahedra) d in i's body frame.
struct Batch {
  std::int64_t p[kBatch];
  Eigen::Vector3d d[kBatch];
  Eigen::Vector3d da[kBatch];
  int n = 0;
};

// The batch's pairs [p0, p1) of row i whose circumspheres overlap (branch-free).
[[gnu::always_inline]] inline void circumsphere_candidates(const PairPass& pp, const Row& row, std::int64_t p0, std::int64_t p1, Batch& b) {
  const Pass& e = pp.e;
  const EvaluationWorkspace& ws = e.ws;
  const Eigen::Vector3d& si = e.state.s[row.ui];
  const double ri = e.octahedra_only ? ws.poses[row.ui].circumradius : ws.geometry[row.ui].circumradius;
  int n_cand = 0;
  for (std::int64_t p = p0; p < p1; ++p) {
    const std::size_t up = static_cast<std::size_t>(p);
    const std::size_t uj = static_cast<std::size_t>(pp.half_j[up]);
    const Eigen::Vector3d d = pp.h * detail::wrapped_difference(si, e.state.s[uj]);  // = h (Δs − round Δs)
    const double rsum =
        pp.one_radius ? 2.0 * pp.r_common
                      : ri + (e.octahedra_only ? ws.poses[uj].circumradius : ws.geometry[uj].circumradius);
    if (pp.sink != Sink::both_grains) e.ws.contact_of_pair[up] = -1;
    b.p[n_cand] = p;
    b.d[n_cand] = d;
    const bool near = d.squaredNorm() < rsum * rsum;  // circumspheres overlap (false for NaN)
    if (e.octahedra_only) __builtin_prefetch(&ws.poses[uj]);
    n_cand += near ? 1 : 0;
  }
  b.n = n_cand;
}

// Octahedra: i's face that faces j, the kernel's first separating axis (it separates 28% of the
// candidates on a jammed packing), also in a branch-free pass; the kernel goes on from there with d in
// i's body frame. (j's facing face in this pass as well measured 2% slower.)
[[gnu::always_inline]] inline void facing_face_candidates(const PairPass& pp, const Row& row, Batch& b) {
  const EvaluationWorkspace& ws = pp.e.ws;
  const Eigen::Matrix3d& qi = ws.poses[row.ui].rotation;
  const double ri = ws.poses[row.ui].circumradius;
  int n_left = 0;
  for (int k = 0; k < b.n; ++k) {
    const OctahedronPose& pj = ws.poses[static_cast<std::size_t>(pp.half_j[static_cast<std::size_t>(b.p[k])])];
    Eigen::Vector3d da;
    const bool separated =
        detail::octahedron_facing_face_separates(qi, ri, pj.rotation, pj.circumradius, b.d[k], da);
    b.p[n_left] = b.p[k];
    b.d[n_left] = b.d[k];
    b.da[n_left] = da;
    n_left += separated ? 0 : 1;
  }
  b.n = n_left;
}

// One result of either kernel into the slots: a contact (V > 0) or an error; the vectors and the
// energy of anything else are zero (in a PairResult; an OctahedronContact leaves them unset).
template <class Result>
[[gnu::always_inline]] inline void record(const PairPass& pp, Row& row, std::size_t up, std::size_t uj, const Eigen::Vector3d& d,
                   const Result& r, ContactType type) {
  detail::GrainPartial& part = row.part;
  const bool err = (r.flags & kPairErrorMask) != 0;
  part.flags_or |= r.flags;
  if (err) ++part.n_errors;
  const bool contact = r.volume > 0.0;
  if (!contact && !err) return;
  if (contact && pp.sink != Sink::outward_slots) {
    part.energy += r.energy;
    part.virial.noalias() -= r.force_i * d.transpose();  // F_{i←j} ⊗ (r_i − r_j)
    part.vmax = std::max(part.vmax, r.volume);
    ++part.n_contacts;
    ++part.types[static_cast<std::size_t>(type)];
  }
  const std::size_t ui = row.ui;
  Evaluation& out = pp.e.out;
  if (pp.sink == Sink::both_grains) {  // what the gather adds from this pair's slot, to both grains
    const Eigen::Vector3d f = contact ? Eigen::Vector3d(r.force_i) : Eigen::Vector3d::Zero();
    const Eigen::Vector3d mi = contact ? Eigen::Vector3d(r.moment_i) : Eigen::Vector3d::Zero();
    const Eigen::Vector3d mj = contact ? Eigen::Vector3d(r.moment_j) : Eigen::Vector3d::Zero();
    out.force[ui] += f;
    out.moment[ui] += mi;
    out.force[uj] -= f;
    out.moment[uj] += mj;
    out.contact_count[ui] += contact ? 1 : 0;
    out.contact_count[uj] += contact ? 1 : 0;
    if (err) {
      out.grain_flags[ui] |= kGrainPairError;
      out.grain_flags[uj] |= kGrainPairError;
    }
    return;
  }
  EvaluationWorkspace& ws = pp.e.ws;
  const std::size_t us = static_cast<std::size_t>(row.slot);
  ws.contact_of_pair[up] = static_cast<std::int32_t>(row.slot);
  if (contact) {
    ws.slots[us] = detail::ContactSlot{r.force_i, r.moment_i, r.moment_j, r.flags, 1u};
  } else {
    ws.slots[us] = detail::ContactSlot{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(),
                                       Eigen::Vector3d::Zero(), r.flags, 0u};
  }
  if (pp.collect || pp.sink == Sink::outward_slots) {
    ws.slot_volume[us] = r.volume;
    ws.slot_energy[us] = contact ? r.energy : 0.0;
    ws.slot_d[us] = d;
    ws.slot_type[us] = static_cast<std::uint8_t>(type);
  }
  ++row.slot;
}

// The kernel on the batch's candidate c, recorded.
[[gnu::always_inline]] inline void evaluate_candidate(const PairPass& pp, Row& row, const Batch& b, int c) {
  const EvaluationWorkspace& ws = pp.e.ws;
  const std::size_t ui = row.ui;
  const std::size_t up = static_cast<std::size_t>(b.p[c]);
  const std::size_t uj = static_cast<std::size_t>(pp.half_j[up]);
  const Eigen::Vector3d& d = b.d[c];
  if (pp.e.octahedra_only) {
    // The lean form of the octahedron kernel (no PairResult to zero for every candidate pair).
    const OctahedronPose& pi = ws.poses[ui];
    const OctahedronPose& pj = ws.poses[uj];
    const Eigen::Vector3d& da = b.da[c];  // d in i's body frame
    detail::OctahedronContact oc;
    detail::octahedron_contact_after_face_i(pi.rotation, pi.circumradius, pj.rotation, pj.circumradius, d, da,
                                            pp.law, oc);
    record(pp, row, up, uj, d, oc,
           pp.classify && oc.volume > 0.0 ? classify_octahedron_contact(pi, pj, oc.s_i) : ContactType::none);
  } else {
    const PairResult r = evaluate_pair(ws.geometry[ui], ws.geometry[uj], d, pp.law, pp.classify);
    record(pp, row, up, uj, d, r, r.type);
  }
}

// Pairs [p_begin, p_end) of row i, batch by batch, into the row's sink.
inline void pair_batches(const PairPass& pp, Row& row, std::int64_t p_begin, std::int64_t p_end) {
  for (std::int64_t p0 = p_begin; p0 < p_end; p0 += kBatch) {
    const std::int64_t p1 = std::min(p_end, p0 + kBatch);
    Batch b;
    circumsphere_candidates(pp, row, p0, p1, b);
    if (pp.e.octahedra_only) facing_face_candidates(pp, row, b);
    for (int c = 0; c < b.n; ++c) evaluate_candidate(pp, row, b, c);
  }
}

inline PairPass make_pair_pass(const Pass& e, Sink sink) {
  const ContactModel& model = e.model;
  const double r_common = model.shapes.front().circumradius();
  const bool one_radius = std::all_of(model.shapes.begin(), model.shapes.end(), [&](const ConvexPolyhedron& x) {
    return x.circumradius() == r_common;
  });
  return PairPass{e,
                  e.state.cell.h(),
                  e.nl.half_offsets(),
                  e.nl.half_j(),
                  model.law,
                  e.options.collect_contacts,
                  e.options.classify_contacts,
                  r_common,
                  one_radius,
                  sink};
}

/// Grains per owned block of the direct pass for `threads` threads (direct_pass.cpp).
std::int64_t owned_block_size(std::int64_t n, std::int64_t threads);

/// The direct pass (no contact list): every pair once, the per-grain totals and row partials in the
/// order of the slot pass and gather, bit for bit (direct_pass.cpp).
void direct_pass(const Pass& e);

}  // namespace creepkit::core::evaluation_phases
