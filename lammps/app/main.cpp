// creepkit-lmp: a LAMMPS executable (Debian's liblammps, LAMMPS 2022-01) with creepkit's styles registered
// (`pair_style creepkit/overlap`, docs/lammps.md). It takes lmp's command line (-in FILE, -log, -screen,
// -var, ...) and runs the input deck exactly as lmp does; serially or under mpirun.
#include "creepkit/lammps/register_styles.hpp"

#include <mpi.h>

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  {
    auto* lmp = new LAMMPS_NS::LAMMPS(argc, argv, MPI_COMM_WORLD);
    creepkit::lammps::register_styles(lmp);
    lmp->input->file();
    delete lmp;
  }
  MPI_Barrier(MPI_COMM_WORLD);
  MPI_Finalize();
  return 0;
}
