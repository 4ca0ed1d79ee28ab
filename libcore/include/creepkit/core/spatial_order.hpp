#pragma once
// creepkit::core::sort_grains_spatially — renumbers the grains of a State along the Morton (Z-order) curve
// of their wrapped lattice coordinates, so that grains close in space are close in memory. The force loop
// visits each grain's neighbours' data; in a random numbering those lie anywhere in memory, and beyond a
// few thousand grains they no longer stay in cache (docs/benchmarks.md: at N = 32768 an evaluation cost
// 10–15% more per grain than at N = 4096; in Morton order within a few percent).
// Used where packings are created (random_sequential_addition, make_random_packing). The physics does not
// depend on the numbering; the packing's grain ids are the new indices.
#include "creepkit/core/state.hpp"

#include <cstdint>
#include <vector>

namespace creepkit::core {

/// The permutation (new index k ← old index perm[k]) that orders the grains by the Morton code of their
/// wrapped lattice coordinates s ∈ [0,1)³ at 10 bits per axis; ties keep their index order.
std::vector<std::size_t> spatial_order(const State& state);

/// Applies spatial_order: s, s_unwrapped, q and species permuted together; cell, step and time kept.
void sort_grains_spatially(State& state);

}  // namespace creepkit::core
