#include "creepkit/core/contact/evaluate.hpp"

#include "evaluation_pass.hpp"
#include "evaluation_path.hpp"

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
constexpr std::int64_t kParallelMin = 1024;   // below this many grains, loops run serially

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

// The workspace's slots and the per-grain outputs sized for this evaluation (the direct pass writes every
// per-grain total itself, block by block).
void size_outputs(const Pass& e) {
  EvaluationWorkspace& ws = e.ws;
  Evaluation& out = e.out;
  const std::size_t n = static_cast<std::size_t>(e.n);
  const std::size_t npairs = static_cast<std::size_t>(e.nl.n_pairs());
  const bool one_block = e.direct && e.block >= e.n;  // no pair leaves its block: no slot
  if (!one_block) {
    ws.contact_of_pair.resize(npairs);
    ws.slots.resize(npairs);
  }
  if (e.direct && !one_block) ws.outward_flags.resize(n);
  // The per-slot volume, energy, separation and type for the contact list and the pairs that leave their
  // block: otherwise the pair loop writes one 80-byte slot per contact (the gather needs no more).
  if (e.options.collect_contacts || !one_block) {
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
}

// The slot pass (with the contact list): every row's pairs into its slots and partials, for the gather.
void pair_pass(const Pass& e) {
  const PairPass pp = make_pair_pass(e, Sink::slots);
  const std::int64_t n = e.n;
#pragma omp parallel for schedule(dynamic, kChunk) if (e.par)
  for (std::int64_t i = 0; i < n; ++i) {
    const std::size_t ui = static_cast<std::size_t>(i);
    Row row{ui, e.ws.partial[ui], pp.half_off[ui]};
    zero_partial(row.part);
    pair_batches(pp, row, pp.half_off[ui], pp.half_off[ui + 1]);
  }
}

// ---- gather per grain over the full list, ascending j (the slot pass) --------------------------------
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
  const std::int64_t threads = par ? omp_get_max_threads() : 1;
#else
  const std::int64_t threads = 1;
#endif
  const bool direct = !options.collect_contacts;
  const Pass e{state, model, nl, options, out, ws, n, par, octahedra_only, direct, owned_block_size(n, threads)};
  compute_poses(e);
  size_outputs(e);
  if (direct) {
    direct_pass(e);
  } else {
    pair_pass(e);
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
