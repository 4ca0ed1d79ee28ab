#pragma once
// creepkit::core::run_creep_loop — the creep protocol's event loop, shared by every backend that steps the
// overdamped dynamics of docs/model.md §5 (the built-in engine, builtin_backend.hpp; LAMMPS,
// lammps/include/creepkit/lammps/lammps_backend.hpp): frames from a FrameSchedule, dense samples at
// k·observables_every, the observers' stream of backend.hpp (on_start, frame 0 / sample / checkpoint on a
// fresh run, then per batch of steps: frames and samples at the event reached, on_progress, the strongest
// Action), and the resume of a ResumePoint.
//
// Time stepping (as builtin_backend.hpp states it): steps of dt; the step that would pass the next event
// (x.time + dt ≥ t_event − 1e-9 dt) is shortened to land on it, a landing step shorter than 1e-12 dt is
// skipped, and on landing the clock is set to the event time exactly. A CreepStepper takes these steps.
//
// Frames and samples are evaluated by `system` (the built-in evaluation of the contact law) on the state
// the stepper makes current (CreepStepper::sync), so every backend writes the same observables. With no
// observers (the other ranks of a parallel stepper) nothing is evaluated; the syncs, the clock, the
// counters and agree() run all the same, so every process takes the same steps.
// Determinism: the loop adds no arithmetic of its own beyond the clock rule above; what it emits is a
// function of the states the stepper produces.
#include "creepkit/core/dynamics/backend.hpp"
#include "creepkit/core/dynamics/overdamped.hpp"

#include <cstdint>
#include <span>

namespace creepkit::core {

/// What a batch of steps did.
struct StepBatch {
  std::uint64_t steps = 0;  ///< integrator steps taken (a skipped tiny landing step is not one)
  bool landed = false;      ///< the event time was reached; x.time is then exactly t_event
};

/// Advances a creep state between the loop's events.
class CreepStepper {
 public:
  virtual ~CreepStepper() = default;
  /// Called once with the state the run starts from (the packing after the step strain, or the resume
  /// point's state), before any other call.
  virtual void begin(const State& x) { (void)x; }
  /// Steps of dt [t_0] towards t_event by the rule in the header comment, at least one and as many as
  /// the stepper likes, stopping at the landing step. Updates x.step, x.time and x.cell; the grains of x
  /// may be left stale until sync().
  virtual StepBatch advance(State& x, double dt, double t_event) = 0;
  /// Makes every field of x current (before frames, samples and checkpoints read it).
  virtual void sync(State& x) { (void)x; }
  /// The observers' action as every process of the run is to act on it (a parallel stepper broadcasts
  /// the value of the process that hosts the observers).
  virtual Action agree(Action a) { return a; }
};

/// The steps of one batch by the rule in the header comment, without taking them: how many full steps of
/// dt come before the landing step, and whether the landing step is taken (at most max_steps in all).
struct StepPlan {
  std::uint64_t full_steps = 0;  ///< steps of exactly dt
  bool lands = false;            ///< the batch reaches t_event
  bool landing_step = false;     ///< ... with a step of its own (false: within 1e-12 dt, the clock is set)
};
StepPlan plan_steps(double time, double dt, double t_event, std::uint64_t max_steps);

/// Runs the creep protocol `p` (validated, resolved) from `x` (the start state after the step strain;
/// h0 is the strain reference) or from start.resume, with `stepper`, emitting to `observers`.
CreepResult run_creep_loop(const CreepProtocol& p, const CreepStart& start, State x, const Cell& h0,
                           OverdampedSystem& system, CreepStepper& stepper, std::span<Observer* const> observers);

}  // namespace creepkit::core
