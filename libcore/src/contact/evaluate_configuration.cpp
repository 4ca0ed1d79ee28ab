#include "creepkit/core/contact/evaluate.hpp"

#include "creepkit/core/contact/octahedron_kernel.hpp"
#include "evaluation_path.hpp"
#include "octahedron_contact.hpp"
#include "creepkit/core/pair_search.hpp"

#include "creepkit/core/format.hpp"

#include <algorithm>
#if defined(_OPENMP)
#include <omp.h>
#endif
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace creepkit::core {
namespace {

constexpr std::int64_t kSumBlock = 256;       // grains per fixed summation block
constexpr std::int64_t kChunk = 32;           // grains per dynamic-schedule chunk (load balance only)
constexpr std::int64_t kParallelMin = 1024;   // below this many grains, loops run serially


void zero_partial(detail::GrainPartial& p) {
  p.energy = 0.0;
  p.virial.setZero();
  p.vmax = 0.0;
  p.n_contacts = 0;
  p.n_errors = 0;
  p.flags_or = 0;
  p.types.fill(0);
}

void add_partial(detail::GrainPartial& a, const detail::GrainPartial& b) {
  a.energy += b.energy;
  a.virial += b.virial;
  a.vmax = std::max(a.vmax, b.vmax);
  a.n_contacts += b.n_contacts;
  a.n_errors += b.n_errors;
  a.flags_or |= b.flags_or;
  for (int k = 0; k < kNumContactTypes; ++k) a.types[static_cast<std::size_t>(k)] += b.types[static_cast<std::size_t>(k)];
}

}  // namespace

ContactModel ContactModel::octahedra(double d_p, double modulus) {
  ContactModel m;
  m.shapes.push_back(make_octahedron(d_p));
  m.law.modulus = modulus;
  m.law.normalising_volume = m.shapes.front().volume();
  m.validate();
  return m;
}

double ContactModel::interaction_range() const {
  double rmax = 0.0;
  for (const ConvexPolyhedron& s : shapes) rmax = std::max(rmax, s.circumradius());
  return 2.0 * rmax;
}

void ContactModel::validate() const {
  if (shapes.empty()) throw std::invalid_argument("ContactModel: no shape (need one per species)");
  law.validate();
}

namespace evaluation_phases {

// Throws std::invalid_argument on a bad state, model or list (the one validation of an evaluation).
void validate_inputs(const State& state, const ContactModel& model, const VerletList& nl,
                     const EvaluationOptions& options) {
  model.validate();
  state.validate(static_cast<std::int32_t>(model.shapes.size()));
  const std::int64_t n = static_cast<std::int64_t>(state.size());
  if (!nl.built() || nl.size() != n)
    throw std::invalid_argument("evaluate_configuration: neighbour list " +
                                std::string(nl.built() ? "built for N = " + std::to_string(nl.size()) : "not built") +
                                ", state has N = " + std::to_string(n) + " (call VerletList::update first)");
  if (nl.interaction_range() < model.interaction_range())
    throw std::invalid_argument("evaluate_configuration: neighbour-list interaction range " +
                                format_number(nl.interaction_range()) + " [d_p] < contact range 2 R_max = " +
                                format_number(model.interaction_range()) + " [d_p]");
  if (options.check_neighbor_list && nl.needs_rebuild(state.cell, state.s))
    throw std::invalid_argument("evaluate_configuration: neighbour list is stale for this state (a grain moved "
                                "by more than the allowed drift " + format_number(nl.allowed_drift(state.cell)) +
                                " [d_p] since the last build; call VerletList::update first)");
  // Minimum image must be exact for every interacting pair.
  state.cell.check_cutoff(model.interaction_range(), "contact range 2 R_max");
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
  bool direct;          // one thread, no contact list: the pair pass adds to the grains itself (no slots)
};

// ---- per-grain geometry, once per evaluation ---------------------------------------------------------
// All-octahedron models use the compact poses of octahedron_kernel.hpp (rotation + R, 80 bytes a grain);
// any other shape the general GrainGeometry cache. Both call the same octahedron kernel on the same
// rotation matrices, so the results are bitwise the same.
void compute_poses(const Pass& e) {
  const State& state = e.state;
  const ContactModel& model = e.model;
  EvaluationWorkspace& ws = e.ws;
  const std::int64_t n = e.n;
  const bool par = e.par;
  if (e.octahedra_only) {
    ws.poses.resize(static_cast<std::size_t>(n));
#pragma omp parallel for schedule(static) if (par)
    for (std::int64_t i = 0; i < n; ++i) {
      const std::size_t k = static_cast<std::size_t>(i);
      ws.poses[k] = make_octahedron_pose(
          state.q[k], model.shapes[static_cast<std::size_t>(state.species_of(k))].circumradius());
    }
  } else {
    ws.geometry.resize(static_cast<std::size_t>(n));
#pragma omp parallel for schedule(static) if (par)
    for (std::int64_t i = 0; i < n; ++i) {
      const std::size_t k = static_cast<std::size_t>(i);
      ws.geometry[k] = make_grain_geometry(model.shapes[static_cast<std::size_t>(state.species_of(k))], state.q[k]);
    }
  }
}

// The workspace's slots and the per-grain outputs sized for this evaluation; the per-grain totals zeroed
// when the pair pass adds to them directly.
void size_outputs(const Pass& e) {
  EvaluationWorkspace& ws = e.ws;
  Evaluation& out = e.out;
  const std::size_t n = static_cast<std::size_t>(e.n);
  const std::size_t npairs = static_cast<std::size_t>(e.nl.n_pairs());
  if (!e.direct) {
    ws.contact_of_pair.resize(npairs);
    ws.slots.resize(npairs);
  }
  // The per-slot volume, energy, separation and type only for the contact list: without it the pair loop
  // writes one 80-byte slot per contact (the gather needs no more).
  if (e.options.collect_contacts) {
    ws.slot_volume.resize(npairs);
    ws.slot_energy.resize(npairs);
    ws.slot_d.resize(npairs);
    ws.slot_type.resize(npairs);
  }
  ws.partial.resize(n);
  out.force.resize(n);
  out.lattice_force.resize(n);
  out.moment.resize(n);
  out.contact_count.resize(n);
  out.grain_flags.resize(n);
  if (e.direct) {
    std::fill(out.force.begin(), out.force.end(), Eigen::Vector3d::Zero());
    std::fill(out.moment.begin(), out.moment.end(), Eigen::Vector3d::Zero());
    std::fill(out.contact_count.begin(), out.contact_count.end(), 0);
    std::fill(out.grain_flags.begin(), out.grain_flags.end(), static_cast<std::uint8_t>(kGrainOk));
  }
}

// ---- pairs: each half-list pair once, by the owner of row i -------------------------------------------
// On one thread without the contact list (the dynamics on one core), each pair's force and moments go
// straight to both grains in the pair loop, run in ascending i: grain g then receives its terms in
// ascending partner index from zero, the order of the gather below, so the bits are those of the slots
// and the gather (and of any thread count); no slot is written or read back.

// Each row's pairs in batches of kBatch: first every separation and the circumsphere test, without a branch
// (the candidates' loads overlap, and the test, unpredictable, decides only how far the batch's count
// moves), the poses of the candidates prefetched; then the kernel on the candidates, ascending p.
constexpr std::int64_t kBatch = 32;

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
    if (!e.direct) e.ws.contact_of_pair[up] = -1;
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
  if (contact) {
    part.energy += r.energy;
    part.virial.noalias() -= r.force_i * d.transpose();  // F_{i←j} ⊗ (r_i − r_j)
    part.vmax = std::max(part.vmax, r.volume);
    ++part.n_contacts;
    ++part.types[static_cast<std::size_t>(type)];
  }
  const std::size_t ui = row.ui;
  Evaluation& out = pp.e.out;
  if (pp.e.direct) {  // what the gather adds from this pair's slot, to both grains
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
  if (pp.collect) {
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

// Row i's pairs, batch by batch, into its partial sums and slots (or, direct, into the grains).
inline void pair_row(const PairPass& pp, std::int64_t i) {
  const std::size_t ui = static_cast<std::size_t>(i);
  Row row{ui, pp.e.ws.partial[ui], pp.half_off[ui]};
  zero_partial(row.part);
  const std::int64_t row_end = pp.half_off[ui + 1];
  for (std::int64_t p0 = pp.half_off[ui]; p0 < row_end; p0 += kBatch) {
    const std::int64_t p1 = std::min(row_end, p0 + kBatch);
    Batch b;
    circumsphere_candidates(pp, row, p0, p1, b);
    if (pp.e.octahedra_only) facing_face_candidates(pp, row, b);
    for (int c = 0; c < b.n; ++c) evaluate_candidate(pp, row, b, c);
  }
}

void pair_pass(const Pass& e) {
  const ContactModel& model = e.model;
  const double r_common = model.shapes.front().circumradius();
  const bool one_radius = std::all_of(model.shapes.begin(), model.shapes.end(), [&](const ConvexPolyhedron& x) {
    return x.circumradius() == r_common;
  });
  const PairPass pp{e,
                    e.state.cell.h(),
                    e.nl.half_offsets(),
                    e.nl.half_j(),
                    model.law,
                    e.options.collect_contacts,
                    e.options.classify_contacts,
                    r_common,
                    one_radius};
  const std::int64_t n = e.n;
#pragma omp parallel for schedule(dynamic, kChunk) if (e.par && !e.direct)
  for (std::int64_t i = 0; i < n; ++i) pair_row(pp, i);
}

// ---- gather per grain over the full list, ascending j -----------------------------------------------
// (direct: the pair pass has added every pair to its grains; only the flags and the lattice forces remain)
void gather_direct(const Pass& e) {
  const Eigen::Matrix3d& h = e.state.cell.h();
  Evaluation& out = e.out;
  for (std::int64_t i = 0; i < e.n; ++i) {
    const std::size_t ui = static_cast<std::size_t>(i);
    if (!out.force[ui].allFinite() || !out.moment[ui].allFinite()) out.grain_flags[ui] |= kGrainNonFinite;
    out.lattice_force[ui] = h.transpose() * out.force[ui];
  }
}

void gather_slots(const Pass& e) {
  const Eigen::Matrix3d& h = e.state.cell.h();
  const std::vector<std::int64_t>& full_off = e.nl.full_offsets();
  const std::vector<std::int32_t>& full_idx = e.nl.full_indices();
  const std::vector<std::int64_t>& f2h = e.nl.full_to_half();
  const EvaluationWorkspace& ws = e.ws;
  Evaluation& out = e.out;
  const std::int64_t n = e.n;
#pragma omp parallel for schedule(dynamic, kChunk) if (e.par)
  for (std::int64_t i = 0; i < n; ++i) {
    const std::size_t ui = static_cast<std::size_t>(i);
    Eigen::Vector3d F = Eigen::Vector3d::Zero();
    Eigen::Vector3d M = Eigen::Vector3d::Zero();
    std::int32_t nc = 0;
    std::uint8_t flags = kGrainOk;
    for (std::int64_t p = full_off[ui]; p < full_off[ui + 1]; ++p) {
      const std::size_t ue = static_cast<std::size_t>(p);
      const std::int32_t c = ws.contact_of_pair[static_cast<std::size_t>(f2h[ue])];
      if (c < 0) continue;
      const detail::ContactSlot& sl = ws.slots[static_cast<std::size_t>(c)];
      if (full_idx[ue] > i) {
        F += sl.force;
        M += sl.moment_i;
      } else {
        F -= sl.force;
        M += sl.moment_j;
      }
      nc += static_cast<std::int32_t>(sl.contact);
      if ((sl.flags & kPairErrorMask) != 0) flags |= kGrainPairError;
    }
    if (!F.allFinite() || !M.allFinite()) flags |= kGrainNonFinite;
    out.force[ui] = F;
    out.lattice_force[ui] = h.transpose() * F;
    out.moment[ui] = M;
    out.contact_count[ui] = nc;
    out.grain_flags[ui] = flags;
  }
}

// ---- global sums: fixed blocks of grains, blocks added serially ---------------------------------------
// The totals of the per-grain partials, and the net force, net moment and flagged grains into out.
detail::GrainPartial sum_blocks(const Pass& e) {
  const EvaluationWorkspace& ws = e.ws;
  Evaluation& out = e.out;
  const std::int64_t n = e.n;
  const std::int64_t nblocks = (n + kSumBlock - 1) / kSumBlock;
  std::vector<detail::GrainPartial> block(static_cast<std::size_t>(nblocks));
  std::vector<Eigen::Vector3d> block_f(static_cast<std::size_t>(nblocks)), block_m(static_cast<std::size_t>(nblocks));
  std::vector<std::int64_t> block_flagged(static_cast<std::size_t>(nblocks));
#pragma omp parallel for schedule(static) if (e.par)
  for (std::int64_t b = 0; b < nblocks; ++b) {
    const std::size_t ub = static_cast<std::size_t>(b);
    zero_partial(block[ub]);
    Eigen::Vector3d f = Eigen::Vector3d::Zero(), m = Eigen::Vector3d::Zero();
    std::int64_t flagged = 0;
    for (std::int64_t i = b * kSumBlock; i < std::min(n, (b + 1) * kSumBlock); ++i) {
      const std::size_t ui = static_cast<std::size_t>(i);
      add_partial(block[ub], ws.partial[ui]);
      f += out.force[ui];
      m += out.moment[ui];
      if (out.grain_flags[ui] != kGrainOk) ++flagged;
    }
    block_f[ub] = f;
    block_m[ub] = m;
    block_flagged[ub] = flagged;
  }
  detail::GrainPartial total;
  zero_partial(total);
  out.net_force.setZero();
  out.net_moment.setZero();
  out.n_flagged_grains = 0;
  for (std::int64_t b = 0; b < nblocks; ++b) {
    const std::size_t ub = static_cast<std::size_t>(b);
    add_partial(total, block[ub]);
    out.net_force += block_f[ub];
    out.net_moment += block_m[ub];
    out.n_flagged_grains += block_flagged[ub];
  }
  return total;
}

// The energy, the stresses and the counts from the totals.
void write_stress(const Pass& e, const detail::GrainPartial& total) {
  Evaluation& out = e.out;
  const double omega = e.state.cell.volume();
  out.energy = total.energy;
  out.sigma_c = total.virial / omega;
  out.sigma_int = 0.5 * (out.sigma_c + out.sigma_c.transpose());
  out.sigma_int_lattice = e.state.cell.stress_to_lattice(out.sigma_int);
  out.pressure = out.sigma_int.trace() / 3.0;
  out.n_pairs_tested = e.nl.n_pairs();
  out.n_contacts = total.n_contacts;
  out.contact_type_counts = total.types;
  out.max_overlap_volume = total.vmax;
  out.n_pair_errors = total.n_errors;
  out.pair_flags = total.flags_or;
}

// ---- contact list: per-row prefix over the slots, filled in parallel ---------------------------------
void collect_contact_list(const Pass& e) {
  const EvaluationWorkspace& ws = e.ws;
  const std::vector<std::int64_t>& half_off = e.nl.half_offsets();
  const std::vector<std::int32_t>& half_j = e.nl.half_j();
  Evaluation& out = e.out;
  const std::int64_t n = e.n;
  std::vector<std::int64_t> first(static_cast<std::size_t>(n) + 1, 0);
  for (std::int64_t i = 0; i < n; ++i) first[static_cast<std::size_t>(i) + 1] = first[static_cast<std::size_t>(i)] + ws.partial[static_cast<std::size_t>(i)].n_contacts;
  out.contacts.resize(static_cast<std::size_t>(first.back()));
#pragma omp parallel for schedule(dynamic, kChunk) if (e.par)
  for (std::int64_t i = 0; i < n; ++i) {
    const std::size_t ui = static_cast<std::size_t>(i);
    std::int64_t k = first[ui];
    for (std::int64_t p = half_off[ui]; p < half_off[ui + 1]; ++p) {
      const std::int32_t c = ws.contact_of_pair[static_cast<std::size_t>(p)];
      if (c < 0) continue;
      const std::size_t uc = static_cast<std::size_t>(c);
      if (!(ws.slot_volume[uc] > 0.0)) continue;
      ContactRecord& rec = out.contacts[static_cast<std::size_t>(k++)];
      rec.i = i;
      rec.j = half_j[static_cast<std::size_t>(p)];
      rec.volume = ws.slot_volume[uc];
      rec.energy = ws.slot_energy[uc];
      rec.d = ws.slot_d[uc];
      rec.force = ws.slots[uc].force;
      rec.moment_i = ws.slots[uc].moment_i;
      rec.moment_j = ws.slots[uc].moment_j;
      rec.type = static_cast<ContactType>(ws.slot_type[uc]);
      rec.flags = ws.slots[uc].flags;
    }
  }
}

// The evaluation, phase by phase, on the per-grain path `path`.
void evaluate(const State& state, const ContactModel& model, const VerletList& nl, Evaluation& out,
              EvaluationWorkspace& ws, const EvaluationOptions& options, detail::GrainPath path) {
  validate_inputs(state, model, nl, options);
  const std::int64_t n = static_cast<std::int64_t>(state.size());
  const bool par = n >= kParallelMin;
  const bool octahedra_only =
      path == detail::GrainPath::automatic &&
      std::all_of(model.shapes.begin(), model.shapes.end(),
                  [](const ConvexPolyhedron& s) { return s.kind() == ShapeKind::octahedron; });
#if defined(_OPENMP)
  const bool one_thread = !par || omp_get_max_threads() == 1;
#else
  const bool one_thread = true;
#endif
  const bool direct = one_thread && !options.collect_contacts;
  const Pass e{state, model, nl, options, out, ws, n, par, octahedra_only, direct};
  compute_poses(e);
  size_outputs(e);
  pair_pass(e);
  if (direct) {
    gather_direct(e);
  } else {
    gather_slots(e);
  }
  write_stress(e, sum_blocks(e));
  out.contacts.clear();
  if (options.collect_contacts) collect_contact_list(e);
}

}  // namespace evaluation_phases

void evaluate_configuration(const State& state, const ContactModel& model, const VerletList& nl,
                            Evaluation& out, EvaluationWorkspace& ws, const EvaluationOptions& options) {
  evaluation_phases::evaluate(state, model, nl, out, ws, options, detail::GrainPath::automatic);
}

void detail::evaluate_configuration_on_path(const State& state, const ContactModel& model, const VerletList& nl,
                                            Evaluation& out, EvaluationWorkspace& ws,
                                            const EvaluationOptions& options, GrainPath path) {
  evaluation_phases::evaluate(state, model, nl, out, ws, options, path);
}

Evaluation evaluate_configuration(const State& state, const ContactModel& model, const VerletList& nl,
                                  const EvaluationOptions& options) {
  Evaluation out;
  EvaluationWorkspace ws;
  evaluate_configuration(state, model, nl, out, ws, options);
  return out;
}

Evaluation evaluate_configuration(const State& state, const ContactModel& model, const EvaluationOptions& options) {
  model.validate();
  VerletList nl(model.interaction_range(), 0.0);
  nl.build(state.cell, state.s);
  EvaluationOptions opt = options;
  opt.check_neighbor_list = false;  // just built for exactly this state (with skin 0 it is never "valid")
  return evaluate_configuration(state, model, nl, opt);
}

}  // namespace creepkit::core
