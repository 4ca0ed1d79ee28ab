#include "creepkit/lammps/register_styles.hpp"

#include "creepkit/lammps/fix_creepkit_overdamped.hpp"
#include "creepkit/lammps/pair_creepkit_overlap.hpp"

#include "modify.h"

namespace creepkit::lammps {

void register_styles(LAMMPS_NS::LAMMPS* lmp) {
  // LAMMPS 2022-01: Force::PairCreatorMap is std::map<std::string, Pair* (*)(LAMMPS*)>.
  (*lmp->force->pair_map)["creepkit/overlap"] = &PairCreepkitOverlap::create;
  // Modify::FixCreatorMap: std::map<std::string, Fix* (*)(LAMMPS*, int, char**)>.
  (*lmp->modify->fix_map)["creepkit/overdamped"] = &FixCreepkitOverdamped::create;
}

}  // namespace creepkit::lammps
