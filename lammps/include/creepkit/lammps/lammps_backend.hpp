#pragma once
// creepkit::lammps::LammpsBackend — the creep protocol of backend.hpp run by LAMMPS (Debian's liblammps,
// in-process, on MPI_COMM_WORLD): pair_style creepkit/overlap for the forces, fix creepkit/overdamped for
// the overdamped grains and cell (fix_creepkit_overdamped.hpp), so LAMMPS' domain decomposition spreads
// the grains over the MPI ranks. The event loop, frames, samples and checkpoints are core::run_creep_loop's
// (creep_loop.hpp), so the stream — and the H5MD trajectory io::TrajectoryObserver writes from it — has the
// built-in engine's layout and meaning.
//
// How a run goes: LAMMPS gets the start state (units lj, atom_style sphere, a triclinic box in the
// triangular gauge of the cell, one atom type per species, d2_quat orientations); then each batch of at
// most `max_batch_steps` creep steps is one `run` of (steps × stages) LAMMPS timesteps. At each frame,
// sample and checkpoint the state is gathered on rank 0 (fix creepkit/overdamped::gather_state) and the
// frame's contacts, forces and stress are evaluated there by the built-in kernel (the same contact law,
// so the stored observables are the engine's own). Rank 0 therefore holds the whole state and one
// evaluation's memory; the other ranks hold their LAMMPS share and the start state.
// Agreement with the built-in engine: the same steps (stage_scheme.hpp) on the same state, differing by
// the order of floating-point sums: round-off (measured in docs/lammps.md).
// Resume: from a checkpoint's ResumePoint, the exact state at a step boundary; LAMMPS then starts afresh
// from it (new neighbour lists), so a resumed run agrees with the uninterrupted one to round-off, not bit
// for bit, and likewise across rank counts. Jamming is not offered (jam() throws).
// MPI: every rank calls creep() with the same arguments; rank 0 passes the observers, the others none
// (they then evaluate nothing, and the state they return holds the cell, step and time only); the
// observers' Action is broadcast from rank 0.
#include "creepkit/core/dynamics/backend.hpp"

#include <cstdint>
#include <string>

namespace creepkit::lammps {

struct LammpsBackendOptions {
  bool newton_pair = true;               ///< LAMMPS' newton_pair (both give the same forces to round-off)
  std::uint64_t max_batch_steps = 50;    ///< creep steps per LAMMPS `run` (progress and signals between)
  /// LAMMPS' log (empty: none); its screen output is off. When LAMMPS stops the process after an ERROR
  /// (it calls exit(1)), that line of the log is copied to stderr.
  std::string log_file;
};

class LammpsBackend final : public core::SimulationBackend {
 public:
  explicit LammpsBackend(LammpsBackendOptions options = {});
  using core::SimulationBackend::jam;
  /// Throws std::runtime_error: jam with creepkit-jam (or in LAMMPS, and import the packing).
  core::JamResult jam(const core::JamProtocol& protocol, const core::JammingCheckpoint* resume,
                      std::span<core::Observer* const> observers) override;
  /// Throws std::invalid_argument for a shape without a LAMMPS name (make_shape presets only) and
  /// std::runtime_error with LAMMPS' message when LAMMPS stops.
  core::CreepResult creep(const core::CreepProtocol& protocol, const core::CreepStart& start,
                          std::span<core::Observer* const> observers) override;
  std::string name() const override { return "lammps"; }

 private:
  LammpsBackendOptions options_;
};

/// MPI for a program that may use the LAMMPS backend: MPI_Init on construction (unless already
/// initialised), MPI_Finalize on destruction (if it initialised).
class MpiSession {
 public:
  MpiSession(int* argc, char*** argv);
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
  int rank() const { return rank_; }
  int size() const { return size_; }

 private:
  bool owner_ = false;
  int rank_ = 0, size_ = 1;
};

}  // namespace creepkit::lammps
