#pragma once
// Starting a creepkit program on several MPI ranks from a plain shell: `creepkit-creep --backend lammps
// --ranks N` runs itself again as `mpiexec -n N [--allow-run-as-root] [--oversubscribe] PROGRAM ARGS...`
// (Open MPI's mpiexec, found when creepkit was built; --oversubscribe only for more ranks than cores). Under an mpiexec or mpirun the user started, the
// program runs on the ranks it was given and nothing is relaunched.

namespace creepkit::lammps {

/// True when this process was started by an MPI launcher (Open MPI, MPICH/PMI or PMIx environment).
bool started_by_mpi_launcher();

/// Replaces this process by mpiexec running it on `ranks` ranks with the same arguments (argv[0] is
/// replaced by /proc/self/exe). Adds --allow-run-as-root when run as root and --oversubscribe when
/// `ranks` exceeds the cores (it unbinds the ranks and costs 2x on free cores). Throws std::runtime_error if
/// mpiexec cannot be started.
[[noreturn]] void relaunch_under_mpiexec(int ranks, int argc, char** argv);

}  // namespace creepkit::lammps
