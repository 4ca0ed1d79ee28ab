#include "creepkit/lammps/register_styles.hpp"

#include "creepkit/lammps/pair_creepkit_overlap.hpp"

namespace creepkit::lammps {

void register_styles(LAMMPS_NS::LAMMPS* lmp) {
  // LAMMPS 2022-01: Force::PairCreatorMap is std::map<std::string, Pair* (*)(LAMMPS*)>.
  (*lmp->force->pair_map)["creepkit/overlap"] = &PairCreepkitOverlap::create;
}

}  // namespace creepkit::lammps
