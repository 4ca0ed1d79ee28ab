#pragma once
// LAMMPS fix `creepkit/overdamped`: creepkit's overdamped creep dynamics of grains and cell (docs/model.md
// §5; libcore's overdamped.hpp) inside LAMMPS, for the forces of pair_style creepkit/overlap.
//
//   fix ID all creepkit/overdamped pressure P [sigma_ext S] [D_g 1] [D_r R] [D_c 1] [mode B]
//                                  [integrator heun|rkc2:S] [dt DT] [fixed_cell no]
//   Mode B (default): D_g h ṡ_i = F_i;   Mode A: D_g ṡ_i = hᵀ F_i;   D_r ω_i = M_i (lab frame);
//   cell:  D_c ġ = σ̃_int − σ̃_app,  σ̃ = Ω h⁻¹ σ h⁻ᵀ,  σ_app = σ_ext e_x⊗e_x + P I (compressive-positive),
//   with σ_int LAMMPS' virial pressure tensor (compute pressure NULL virial, created by the fix), ġ
//   symmetrised. Defaults as creepkit-creep: D_r = D_g d_p² (Mode B; d_p = 1 in units lj) or D_g (A),
//   dt = 0.25 t_0, sigma_ext 0. `fixed_cell yes` keeps the box (then sigma_ext must be 0).
//
// Frames. creepkit keeps h symmetric (h = sqrtm(g)) in a fixed lab frame whose x axis carries σ_ext.
// LAMMPS keeps its box in the triangular gauge h_L = Qᵀ h (a1 ∥ x, a2 in xy; Cell::triangular_gauge).
// The fix holds the state in creepkit's frame — lattice coordinates s_i (the same in both frames),
// orientations q_i and the cell — and at every stage writes LAMMPS' box (origin kept), x_i = lo + h_L s_i
// and d2_quat = Qᵀ ⊗ q_i for the current Q; the forces, torques and the virial it reads are rotated
// back by Q. So the stored h, the rotation and the cell strain are the built-in engine's. At its first
// setup the fix takes the state from LAMMPS: h = sqrtm(h_Lᵀ h_L), s_i = h_L⁻¹ (x_i − lo) + image_i,
// q_i = Q ⊗ d2_quat_i.
//
// Steps. One creep step of size dt takes S LAMMPS timesteps, one per force evaluation (stage_scheme.hpp:
// S = 2 for Heun, S for rkc2:S); `run N` should be a multiple of S (a run may end inside a step: the
// next run continues it). The configuration LAMMPS holds after timestep k is the one the next force
// evaluation needs, so at a step boundary it is X_{n+1}; the forces then in atom->f belong to the last
// stage. Velocities are not used. LAMMPS' own `timestep` plays no role.
//
// Output (compute_vector, f_ID[1..6]): t [t_0], creep steps done, ε_xx, ε_v and γ = sqrt((3/2) e:e) of the
// Green–Lagrange strain against the cell at the first setup (core::cell_strain), and S (timesteps per
// creep step, for `run $(N*f_ID[6])`). Restart files carry the
// whole state (global and per atom), so `read_restart` + the same fix command continues the run exactly
// where it was, inside a step too.
// Errors: a non-finite force, torque or stress stops the run with the atom's ID and the step; a cell
// update with a metric that is not positive definite stops it too (time step too large).
// Determinism: per-atom arithmetic is independent of the decomposition; the forces are summed in
// LAMMPS' neighbour order (pair_creepkit_overlap.hpp), so runs on different rank counts agree to
// round-off, not bitwise.
#include "creepkit/lammps/lammps_headers.hpp"
#include "creepkit/lammps/stage_scheme.hpp"

#include "creepkit/core/cell.hpp"
#include "creepkit/core/dynamics/overdamped.hpp"
#include "creepkit/core/state.hpp"

#include "fix.h"

#include <Eigen/Core>

#include <string>
#include <vector>

namespace creepkit::lammps {

/// Per-atom values the fix keeps: s (3), s_unwrapped (3), q (w x y z) at the step start, δ_{j−1}
/// (Δs 3, θ 3), δ_{j−2} (6), F_0 (ṡ 3, ω 3).
inline constexpr int kFixOverdampedColumns = 28;

class FixCreepkitOverdamped : public LAMMPS_NS::Fix {
 public:
  FixCreepkitOverdamped(LAMMPS_NS::LAMMPS* lmp, int narg, char** arg);
  ~FixCreepkitOverdamped() override;
  static LAMMPS_NS::Fix* create(LAMMPS_NS::LAMMPS* lmp, int narg, char** arg);

  int setmask() override;
  void init() override;
  void setup(int vflag) override;
  void final_integrate() override;
  double compute_vector(int i) override;

  void grow_arrays(int nmax) override;
  void copy_arrays(int i, int j, int delflag) override;
  int pack_exchange(int i, double* buf) override;
  int unpack_exchange(int nlocal, double* buf) override;
  void write_restart(FILE* fp) override;
  void restart(char* buf) override;
  int pack_restart(int i, double* buf) override;
  void unpack_restart(int nlocal, int nth) override;
  int maxsize_restart() override;
  int size_restart(int nlocal) override;

  // For creepkit's LAMMPS backend (lammps_backend.hpp); all collective unless said otherwise.
  int stages() const { return scheme_.stages; }
  /// The creep step dt [t_0] (the `dt` keyword).
  double step_size() const { return dt_; }
  /// The next event time [t_0]: the step that would pass it (time + dt ≥ t_event − 1e-9 dt) is shortened
  /// to end on it and the clock is then set to it exactly, as the built-in engine does (builtin_backend.hpp).
  /// Infinity (the default) for none. Takes effect at the next step start. Local (call it on every rank).
  void set_event_time(double t_event) { t_event_ = t_event; }
  /// Sets the clock (between steps); for an event the step size reaches only to round-off.
  void set_time(double t) { time_ = t; }
  /// True between steps (the configuration LAMMPS holds is X_n). Local.
  bool at_step_boundary() const { return stage_ == 0; }
  /// The state at the last step boundary: cell, step and time on every rank; every grain (ordered by atom
  /// ID − 1) on every rank, or with root_only on rank 0 alone (the grains of `out` elsewhere untouched).
  void gather_state(core::State& out, bool root_only = false);
  /// Replaces the state (at a step boundary) by `state`, grain i = atom ID i + 1, and writes it into
  /// LAMMPS; `state.cell` must be in creepkit's frame.
  void scatter_state(const core::State& state);
  const core::Cell& cell() const { return cell0_; }
  double time() const { return time_; }
  std::int64_t steps_done() const { return steps_; }

 private:
  void parse(int narg, char** arg);
  void unpack_grains(const std::vector<double>& all, core::State& out);
  void take_state_from_lammps();
  Eigen::Matrix3d cell_rate();
  void advance_stage(const Eigen::Matrix3d& g_dot);
  core::Cell next_cell();
  void finish_step(const core::Cell& cell);
  void write_configuration(const core::Cell& cell, bool with_increment);
  void set_frame(const core::Cell& cell);
  Eigen::Matrix3d internal_stress();
  [[noreturn]] void fail(const std::string& message);

  core::OverdampedParams params_;
  StageScheme scheme_;
  double dt_ = 0.25;
  double h_ = 0.25;  // size of the current step
  bool landing_ = false;
  double t_event_ = 0.0;
  std::string id_pressure_;
  LAMMPS_NS::Compute* pressure_ = nullptr;
  int quat_index_ = -1;
  bool have_state_ = false;
  // Global state (the same on every rank): cell at the step start, the increments of the cell, the
  // cell and frame rotation of the configuration LAMMPS holds, the start cell for strains, counters.
  core::Cell cell0_, cell_now_, cell_start_;
  Eigen::Matrix3d q_now_ = Eigen::Matrix3d::Identity();  // r (creepkit) = q_now_ r (LAMMPS)
  Eigen::Matrix3d hl_now_ = Eigen::Matrix3d::Identity(), hl_inv_now_ = Eigen::Matrix3d::Identity();
  Eigen::Matrix3d dg_prev_ = Eigen::Matrix3d::Zero(), dg_prev2_ = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d g_dot0_ = Eigen::Matrix3d::Zero();
  int stage_ = 0;  // stages of the current step already evaluated
  std::int64_t steps_ = 0;
  double time_ = 0.0;
  // Per atom: s (3), s_unwrapped (3), q (w x y z) at the step start, δ_{j−1} (ds 3, θ 3), δ_{j−2}, F_0.
  double** state_ = nullptr;
};

}  // namespace creepkit::lammps
