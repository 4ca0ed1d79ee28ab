#pragma once
// creepkit::core::SimulationBackend — the interface between a simulation engine and everything that
// consumes its output (docs/backend.md). A backend turns a protocol into a stream of samples
// handed, in order, to Observers:
//   * JamProtocol:   jam N grains at the hydrostatic pressure P (docs/model.md §4) → a JamResult;
//   * CreepProtocol: creep at σ_app = σ_ext e_x⊗e_x + P I (compressive-positive, docs/model.md §3.3, §5) for
//     a duration, from a start packing or from a resume point → FrameSamples at the frame schedule
//     (frame_schedule.hpp) and MacroSamples every observables_every. Optionally at a fixed cell (ġ ≡ 0:
//     grain relaxation only, D_c plays no role) and from a step-strained start (step_strain.hpp).
// Observers are the trajectory writer and checkpointer (creepkit::io::TrajectoryObserver), progress and
// signal handling (apps), or in-process analysis (they receive core::Frame, which is all libanalysis
// reads). The built-in engine is OverdampedBackend (builtin_backend.hpp); another engine (e.g. LAMMPS)
// implements the same two calls and emits the same samples, so nothing downstream changes.
//
// Units (docs/model.md §5.4): lengths d_p, stresses Y, energies Y d_p³, forces Y d_p², times t_0.
// Strains are Green–Lagrange against the start cell h_0 (tension-positive, strain.hpp).
#include "creepkit/core/cell.hpp"
#include "creepkit/core/contact/contact_statistics.hpp"
#include "creepkit/core/contact/evaluate.hpp"
#include "creepkit/core/dynamics/frame_schedule.hpp"
#include "creepkit/core/dynamics/jamming.hpp"
#include "creepkit/core/dynamics/overdamped.hpp"
#include "creepkit/core/frame.hpp"
#include "creepkit/core/state.hpp"
#include "creepkit/core/strain.hpp"

#include <Eigen/Core>

#include <cstdint>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <variant>
#include <vector>

namespace creepkit::core {

// ---------------------------------------------------------------------------------------------------
// Protocols
// ---------------------------------------------------------------------------------------------------

/// Jam N grains at pressure P: random sequential addition at φ_0 (counter-based RNG keyed by seed and
/// grain id), then FIRE on H = U + PΩ to the §4.4 criteria.
struct JamProtocol {
  std::int64_t n = 0;                    ///< number of grains (≥ 1)
  ContactModel model = ContactModel::octahedra();  ///< shape(s) and contact law
  double phi0 = 0.3;                     ///< packing fraction of the random start (0, 1)
  std::int64_t rsa_attempts = 10000000;  ///< RSA placement attempts per grain (≥ 1)
  std::uint64_t seed = 1;                ///< RSA positions and orientations
  JammingParams jamming;                 ///< pressure [Y], tolerance, step cap, skin [d_p], FIRE
  std::int64_t progress_every = 1000;    ///< FIRE iterations between Observer::on_progress calls (≥ 1)
  /// Throws std::invalid_argument naming the first bad field, its value and the allowed range.
  void validate() const;
};

/// Creep at σ_app = σ_ext e_x⊗e_x + P I, σ_ext switched on at t = 0⁺ (docs/model.md §5).
/// Stress relaxation (docs/relaxation.md): fixed_cell = true keeps h constant bit for bit (ġ ≡ 0, so D_c
/// and σ_app drop out; sigma_ext must be 0), and step_strain_xx = ε applies h → (I + ε x̂x̂) h to the start
/// packing at t = 0 with lattice coordinates and orientations unchanged, i.e. an affine step (ε < 0
/// compresses along x; stresses stay compressive-positive, so a compressive step raises σ_xx). Frame 0 and
/// the t = 0 sample are then the strained state at t = 0⁺; strains are still measured against the
/// packing's own cell h_0, so they show the step (E_xx = ε + ε²/2). Either option works with or
/// without the other and with every integrator.
struct CreepProtocol {
  double sigma_ext = 0.0;        ///< uniaxial compression along x [Y] (finite; ≥ 0 in the paper)
  double pressure = 0.0;         ///< P [Y] (> 0): the packing's jamming pressure
  double duration = 0.0;         ///< T [t_0] (> 0)
  DissipationMode mode = DissipationMode::kCartesianDrag;
  double D_g = 1.0;              ///< translational dissipation (> 0)
  double D_r = 0.0;              ///< rotational dissipation; ≤ 0 = D_g d_p² (Mode B) or D_g (Mode A)
  double D_c = 1.0;              ///< cell dissipation (> 0)
  double dt = 0.0;               ///< time step [t_0]; ≤ 0 = default_time_step()
  double frames_log_from = 0.0;  ///< first log-spaced frame [t_0]; ≤ 0 = 10 dt
  int frames_per_decade = 20;    ///< ≤ 0 = no log-spaced frames
  double frames_every = 0.0;     ///< uniform frame spacing [t_0]; ≤ 0 = none
  double frames_every_until = 0.0;  ///< no uniform frame after this time [t_0]; ≤ 0 = to the end
  std::vector<double> frames_at; ///< requested frame times [t_0]
  double observables_every = 0.0;///< dense MacroSample spacing [t_0]; ≤ 0 = only at frames
  double skin = 0.3;             ///< neighbour-list skin [d_p] (> 0); smaller where the cell needs (fitted_skin)
  std::string integrator = "heun";  ///< make_integrator() name
  bool fixed_cell = false;       ///< ġ ≡ 0: the cell never moves (requires sigma_ext == 0)
  double step_strain_xx = 0.0;   ///< affine step ε along x at t = 0 (dimensionless, |ε| < 1, compressive < 0)

  /// The dissipation parameters (D_r must be resolved, see resolve_creep_protocol).
  OverdampedParams overdamped_params() const;
  /// The frame schedule of this protocol (frames_log_from must be resolved).
  FrameScheduleSpec schedule() const;
  /// Throws std::invalid_argument naming the first bad field, its value, the allowed range and unit.
  void validate() const;
};

/// Default time step (docs/model.md §5.3): Δt = 0.25 D_g / (μ k_ref Y), k_ref = 0.48714 d_p (octahedra,
/// d_p = 1, docs/model.md §2.6), μ = 1 in Mode B and λ_max(g) of the start cell in Mode A [t_0].
double default_time_step(const CreepProtocol& protocol, const ContactModel& model, const Cell& start_cell);

/// The protocol with every "0 = default" filled in: D_r (from d_p = 2 × in-radius of shape 0), dt, and
/// frames_log_from = 10 dt. Validates the result.
CreepProtocol resolve_creep_protocol(CreepProtocol protocol, const ContactModel& model, const Cell& start_cell);

// ---------------------------------------------------------------------------------------------------
// Samples
// ---------------------------------------------------------------------------------------------------

/// A per-frame observable: a scalar or a 3×3 tensor (simulation frame).
using Observable = std::variant<double, Eigen::Matrix3d>;

/// Name, unit and kind of one per-frame observable.
struct ObservableInfo {
  std::string name;
  std::string unit;     ///< e.g. "Y"; empty = dimensionless
  bool tensor = false;
};

/// The observables every FrameSample of a creep run carries, in this order.
const std::vector<ObservableInfo>& creep_frame_observables();

/// Macroscopic state at one instant.
struct MacroSample {
  std::int64_t step = 0;
  double time = 0.0;                                      ///< [t_0]
  Cell cell;                                              ///< h [d_p]
  Eigen::Matrix3d sigma_int = Eigen::Matrix3d::Zero();    ///< σ_int, compressive-positive [Y]
  double pressure_internal = 0.0;                         ///< P_int = tr σ_int / 3 [Y]
  double energy = 0.0;                                    ///< U [Y d_p³]
  double enthalpy_applied = 0.0;                          ///< H_app = U + PΩ + Ω_0 σ_ext E_xx [Y d_p³]
  CellStrain strain;                                      ///< E, ε_v, γ, ε_xx, ε_t against h_0
  double z = 0.0;                                         ///< 2 N_c / N
};

/// One stored frame: the configuration with its contacts and kind, its macroscopic sample, and the
/// per-frame observables by name (creep_frame_observables() for the built-in backend).
struct FrameSample {
  Frame frame;                                 ///< kind, contacts (i < j indices, V [d_p³], F_{i←j})
  MacroSample macro;                           ///< z here = contact_statistics().z_mean
  ContactStatistics contacts;                  ///< Z, rattlers, contact types
  double max_force = 0.0;                      ///< max_i |F_i| [Y d_p²]
  double max_overlap_volume = 0.0;             ///< max V_ij [d_p³]
  std::map<std::string, Observable> observables;
};

// ---------------------------------------------------------------------------------------------------
// Observers
// ---------------------------------------------------------------------------------------------------

enum class RunStage { kJam, kCreep };

/// Handed to Observer::on_start.
struct RunInfo {
  RunStage stage = RunStage::kCreep;
  std::int64_t n_grains = 0;
  const CreepProtocol* creep = nullptr;  ///< resolved protocol (creep only)
  const JamProtocol* jam = nullptr;      ///< jam only
  Cell start_cell;                       ///< h_0 (creep) / the random start (jam)
  bool resumed = false;
  std::uint64_t start_step = 0;
  double start_time = 0.0;               ///< [t_0]
};

/// Handed to Observer::on_progress after every step (creep) or FIRE iteration (jam).
struct Progress {
  RunStage stage = RunStage::kCreep;
  const State* state = nullptr;          ///< the current state (valid during the call only)
  const Cell* start_cell = nullptr;      ///< h_0 (creep)
  std::uint64_t step = 0;                ///< creep step / FIRE iteration
  double time = 0.0;                     ///< [t_0] (creep)
  double duration = 0.0;                 ///< [t_0] (creep)
  std::uint64_t steps_since_checkpoint = 0;  ///< creep steps / FIRE iterations since the last on_checkpoint
  JammingProgress jamming;               ///< jam only
  /// The neighbour list's skin in use (≤ the protocol's skin: fitted_skin, verlet_list.hpp) and the
  /// w_min/2 it was fitted to [d_p], jam and creep.
  ListSkin skin;
  /// jam: true every progress_every iterations and at the converged one (a progress line is due); the
  /// other calls only give observers the chance to ask for a checkpoint. Always true for creep.
  bool report = true;
};

/// What an observer asks the backend to do after a progress call (the strongest request wins).
enum class Action { kContinue = 0, kCheckpoint = 1, kCheckpointAndStop = 2 };

/// The resumable position of a creep run: the exact state plus the output counters.
struct ResumePoint {
  State state;                 ///< step, time and the exact dynamical state
  std::int64_t n_frames = 0;   ///< frames emitted so far, frame 0 included (≥ 1)
  std::int64_t n_series = 0;   ///< MacroSamples emitted at k·observables_every so far
};

/// Handed to Observer::on_checkpoint: creep right after frame 0, when an observer asks, and at the end; jam
/// only when an observer asks (a jam's result is its packing).
struct CheckpointInfo {
  const ResumePoint* point = nullptr;        ///< creep: valid during the call only
  const JammingCheckpoint* jam = nullptr;    ///< jam: the FIRE position, valid during the call only
  bool final = false;                        ///< the run has reached its duration
  double skin = 0.0;                         ///< the skin that fits this state's cell [d_p] (recorded; a resume refits it)
};

/// Handed to Observer::on_finish.
struct RunSummary {
  RunStage stage = RunStage::kCreep;
  bool completed = false;      ///< false: stopped on request (kCheckpointAndStop)
  std::uint64_t step = 0;
  double time = 0.0;           ///< [t_0]
  std::int64_t n_frames = 0;   ///< frames emitted in total (creep)
};

/// Receives a run's output in order. Every method has an empty default. Exceptions thrown by an
/// observer stop the run and propagate out of the backend call (after nothing else is called).
class Observer {
 public:
  virtual ~Observer() = default;
  virtual void on_start(const RunInfo& /*info*/) {}
  virtual void on_frame(const FrameSample& /*sample*/) {}
  /// Dense series: at t = k·observables_every (k = 0, 1, …), after the frame of the same time if any.
  virtual void on_sample(const MacroSample& /*sample*/) {}
  virtual Action on_progress(const Progress& /*progress*/) { return Action::kContinue; }
  virtual void on_checkpoint(const CheckpointInfo& /*info*/) {}
  virtual void on_finish(const RunSummary& /*summary*/) {}
};

/// Where a creep run starts: the t = 0 packing (h_0 = its cell, frame 0) and optionally a resume point.
struct CreepStart {
  State packing;                       ///< the start configuration (its step and time are reset to 0)
  ContactModel model;
  std::optional<ResumePoint> resume;   ///< continue from here (no frame 0, no start checkpoint)
};

struct JamResult {
  bool completed = true;        ///< false: stopped on an observer's request (state, report only)
  State state;                  ///< jammed, in the symmetric gauge
  Evaluation evaluation;        ///< of `state`, with classified contacts
  ContactStatistics contacts;
  JammingResiduals residuals;   ///< relative to P
  JammingReport report;
};

struct CreepResult {
  ResumePoint end;              ///< the state reached and the counters
  bool completed = false;       ///< false: stopped on an observer's request
};

/// A simulation engine. Implementations are deterministic: the same protocol and start give the same
/// samples bit for bit on any OpenMP thread count, and a run resumed from a ResumePoint emits exactly what
/// the uninterrupted run emits after that point.
class SimulationBackend {
 public:
  virtual ~SimulationBackend() = default;
  /// Jams per the protocol, from the random start or from `resume` (a JammingCheckpoint of the same
  /// protocol, taken in on_checkpoint). Observers get on_start, on_progress after every FIRE iteration
  /// (acting on the strongest Action: a checkpoint, or a checkpoint and stop), one on_frame (kind
  /// kFrameStart, the packing with contacts) and on_finish; a stopped run emits no frame. Throws
  /// std::runtime_error at the step cap.
  virtual JamResult jam(const JamProtocol& protocol, const JammingCheckpoint* resume,
                        std::span<Observer* const> observers) = 0;
  JamResult jam(const JamProtocol& protocol, std::span<Observer* const> observers) {
    return jam(protocol, nullptr, observers);
  }
  /// Creeps per the protocol from `start`. Observers get on_start; then (fresh runs) frame 0, the t = 0
  /// MacroSample if observables_every > 0 and a checkpoint; then per step on_frame/on_sample when due,
  /// on_progress (acting on the strongest Action), and finally on_checkpoint(final) and on_finish.
  /// Throws std::domain_error (step, grain, quantity) if the dynamics become non-finite.
  virtual CreepResult creep(const CreepProtocol& protocol, const CreepStart& start,
                            std::span<Observer* const> observers) = 0;
  /// A short engine name, e.g. "overdamped".
  virtual std::string name() const = 0;
};

}  // namespace creepkit::core
