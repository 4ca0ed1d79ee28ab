#include "evaluation_pass.hpp"

#include <algorithm>

namespace creepkit::core::evaluation_phases {
namespace {

// Owned blocks per thread: as few as possible, since every pair between two blocks costs a slot written
// and read back (2 per thread measured up to 6% slower on 2 threads than 1, docs/benchmarks.md).
constexpr std::int64_t kBlocksPerThread = 1;
constexpr std::int64_t kMinOwnedBlock = 128;  // grains; smaller blocks send most pairs through slots

}  // namespace

// All grains in one block on one thread, else kBlocksPerThread blocks per thread. The results do not
// depend on it (see direct_pass).
std::int64_t owned_block_size(std::int64_t n, std::int64_t threads) {
  if (threads <= 1) return std::max<std::int64_t>(n, 1);
  return std::max(kMinOwnedBlock, (n + kBlocksPerThread * threads - 1) / (kBlocksPerThread * threads));
}

namespace {

// ---- direct pass (no contact list): owned blocks of grains, each pair's terms added in gather order ----
// The grains are cut into blocks of e.block (one block on one thread). Pairs (i, j) with j in i's block
// are evaluated by the block's owner and added to both grains at once; a pair whose j lies in a later
// block (the tail of row i: the half row ascends in j) is evaluated first, in a pass over all rows, into
// its slot. The owner of a block then starts each grain g from its pairs with earlier blocks (the head of
// g's full row, ascending partner), runs its rows in ascending i, and takes row i's outward pairs from
// their slots after its own ones. So grain g receives its terms in ascending partner index from zero and
// row i's partials its pairs in ascending j: the bits of the slot pass and gather, for any block size.

// First pair of row i whose j is not below block_end.
std::int64_t outward_begin(const PairPass& pp, std::size_t ui, std::int64_t block_end) {
  const auto first = pp.half_j.begin() + pp.half_off[ui];
  const auto last = pp.half_j.begin() + pp.half_off[ui + 1];
  return pp.half_off[ui] + (std::lower_bound(first, last, static_cast<std::int32_t>(block_end)) - first);
}

std::int64_t block_end_of(const Pass& e, std::int64_t i) { return std::min(e.n, (i / e.block + 1) * e.block); }

// Row i's pairs leaving its block, into their slots (the kernel flags of the row into outward_flags).
void outward_row(const PairPass& pp, std::int64_t i) {
  const std::size_t ui = static_cast<std::size_t>(i);
  detail::GrainPartial flags;
  zero_partial(flags);
  const std::int64_t p0 = outward_begin(pp, ui, block_end_of(pp.e, i));
  Row row{ui, flags, p0};
  pair_batches(pp, row, p0, pp.half_off[ui + 1]);
  pp.e.ws.outward_flags[ui] = flags.flags_or;
}

// Grain g's totals started from its pairs with grains below block_begin (all in their slots).
void start_from_earlier_blocks(const Pass& e, std::int64_t g, std::int64_t block_begin) {
  const std::vector<std::int64_t>& full_off = e.nl.full_offsets();
  const std::vector<std::int32_t>& full_idx = e.nl.full_indices();
  const std::vector<std::int64_t>& f2h = e.nl.full_to_half();
  const EvaluationWorkspace& ws = e.ws;
  const std::size_t ug = static_cast<std::size_t>(g);
  Eigen::Vector3d F = Eigen::Vector3d::Zero();
  Eigen::Vector3d M = Eigen::Vector3d::Zero();
  std::int32_t nc = 0;
  std::uint8_t flags = kGrainOk;
  const std::int64_t p_end = full_off[ug + 1];
  for (std::int64_t p = full_off[ug]; p < p_end && full_idx[static_cast<std::size_t>(p)] < block_begin; ++p) {
    const std::int32_t c = ws.contact_of_pair[static_cast<std::size_t>(f2h[static_cast<std::size_t>(p)])];
    if (c < 0) continue;
    const detail::ContactSlot& sl = ws.slots[static_cast<std::size_t>(c)];
    F -= sl.force;
    M += sl.moment_j;
    nc += static_cast<std::int32_t>(sl.contact);
    if ((sl.flags & kPairErrorMask) != 0) flags |= kGrainPairError;
  }
  e.out.force[ug] = F;
  e.out.moment[ug] = M;
  e.out.contact_count[ug] = nc;
  e.out.grain_flags[ug] = flags;
}

// Row i's outward pairs [p0, p1) from their slots: what record() adds to row i and grain i.
void add_outward_slots(const Pass& e, Row& row, std::int64_t p0, std::int64_t p1) {
  const EvaluationWorkspace& ws = e.ws;
  Evaluation& out = e.out;
  detail::GrainPartial& part = row.part;
  const std::size_t ui = row.ui;
  if (p0 == p1) return;  // no pair leaves the block (always so with one block: no slot sized)
  part.flags_or |= ws.outward_flags[ui];
  for (std::int64_t p = p0; p < p1; ++p) {
    const std::int32_t c = ws.contact_of_pair[static_cast<std::size_t>(p)];
    if (c < 0) continue;
    const std::size_t uc = static_cast<std::size_t>(c);
    const detail::ContactSlot& sl = ws.slots[uc];
    const bool err = (sl.flags & kPairErrorMask) != 0;
    if (err) ++part.n_errors;
    if (sl.contact != 0) {
      part.energy += ws.slot_energy[uc];
      part.virial.noalias() -= sl.force * ws.slot_d[uc].transpose();
      part.vmax = std::max(part.vmax, ws.slot_volume[uc]);
      ++part.n_contacts;
      ++part.types[ws.slot_type[uc]];
    }
    out.force[ui] += sl.force;  // zero for an error without contact, as in record()
    out.moment[ui] += sl.moment_i;
    out.contact_count[ui] += static_cast<std::int32_t>(sl.contact);
    if (err) out.grain_flags[ui] |= kGrainPairError;
  }
}

// The non-finite flag and the lattice force of a finished grain.
void finish_grain(const Pass& e, std::int64_t g) {
  const std::size_t ug = static_cast<std::size_t>(g);
  Evaluation& out = e.out;
  if (!out.force[ug].allFinite() || !out.moment[ug].allFinite()) out.grain_flags[ug] |= kGrainNonFinite;
  out.lattice_force[ug] = e.state.cell.h().transpose() * out.force[ug];
}

// Block b by its owner: its grains started, its rows in ascending i, its grains finished.
void own_block(const PairPass& pp, std::int64_t b) {
  const Pass& e = pp.e;
  const std::int64_t b0 = b * e.block, b1 = std::min(e.n, b0 + e.block);
  for (std::int64_t g = b0; g < b1; ++g) start_from_earlier_blocks(e, g, b0);
  for (std::int64_t i = b0; i < b1; ++i) {
    const std::size_t ui = static_cast<std::size_t>(i);
    Row row{ui, e.ws.partial[ui], 0};
    zero_partial(row.part);
    const std::int64_t p_out = outward_begin(pp, ui, b1);
    pair_batches(pp, row, pp.half_off[ui], p_out);
    add_outward_slots(e, row, p_out, pp.half_off[ui + 1]);
  }
  for (std::int64_t g = b0; g < b1; ++g) finish_grain(e, g);
}

}  // namespace

void direct_pass(const Pass& e) {
  const PairPass outward = make_pair_pass(e, Sink::outward_slots);
  const PairPass own = make_pair_pass(e, Sink::both_grains);
  const std::int64_t n = e.n;
  const std::int64_t nblocks = (n + e.block - 1) / e.block;
#pragma omp parallel if (nblocks > 1)
  {
    if (nblocks > 1) {
#pragma omp for schedule(dynamic, kChunk)
      for (std::int64_t i = 0; i < n; ++i) outward_row(outward, i);
    }
#pragma omp for schedule(dynamic, 1)
    for (std::int64_t b = 0; b < nblocks; ++b) own_block(own, b);
  }
}

}  // namespace creepkit::core::evaluation_phases
