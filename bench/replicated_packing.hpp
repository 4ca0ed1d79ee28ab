#pragma once
// Benchmark inputs beyond the shipped packings: the jammed N = 4096 packing replicated k×k×k in lattice
// coordinates (replicate_packing: each copy a periodic image, so the same contacts per grain and the same
// stress), renumbered along the Morton curve as packings are made (sort_grains_spatially). N = 4096 k³.
#include "creepkit/core/random_packing.hpp"
#include "creepkit/core/spatial_order.hpp"
#include "creepkit/io/packing_file.hpp"

#include <filesystem>

namespace creepkit::bench {

inline const std::filesystem::path kJammedPacking4096 =
    std::filesystem::path(__FILE__).parent_path().parent_path() / "data" / "packings" / "oct_n4096_p1e-4_s4096.h5";

/// The jammed N = 4096 packing (pressure 1e-4) replicated k times along each lattice axis; k > 1 or
/// `morton` renumbered along the Morton curve (k = 1 and not `morton`: the file's own numbering, which
/// predates the Morton numbering of new packings).
inline io::Packing replicated_jammed_packing(int k, bool morton) {
  io::Packing p = io::read_packing(kJammedPacking4096);
  if (k > 1) p.state = core::replicate_packing(p.state, k);
  if (k > 1 || morton) core::sort_grains_spatially(p.state);
  return p;
}

}  // namespace creepkit::bench
