#pragma once
// Run-time registration of creepkit's LAMMPS styles in one LAMMPS instance (Debian's LAMMPS has no PLUGIN
// package): after it, input decks of that instance can use `pair_style creepkit/overlap` and
// `fix creepkit/overdamped`.
#include "creepkit/lammps/lammps_headers.hpp"

namespace creepkit::lammps {

/// Adds "creepkit/overlap" to lmp->force->pair_map and "creepkit/overdamped" to lmp->modify->fix_map
/// (replacing entries of those names). Call it after the
/// LAMMPS instance is constructed and before its input is read.
void register_styles(LAMMPS_NS::LAMMPS* lmp);

}  // namespace creepkit::lammps
