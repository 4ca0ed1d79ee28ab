#include "creepkit/core/dynamics/builtin_backend.hpp"

#include "creepkit/core/dynamics/creep_loop.hpp"
#include "creepkit/core/dynamics/integrator_factory.hpp"
#include "observer_stream.hpp"
#include "creepkit/core/dynamics/jammed_cell_bound.hpp"
#include "creepkit/core/dynamics/random_sequential_addition.hpp"
#include "creepkit/core/step_strain.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>

namespace creepkit::core {

JamResult OverdampedBackend::jam(const JamProtocol& protocol, const JammingCheckpoint* resume,
                                 std::span<Observer* const> observers) {
  protocol.validate();
  require_jammable(protocol.n, protocol.model);  // before any work: no jammed cell of N grains could hold r_c
  JamResult r;
  if (resume) {
    if (static_cast<std::int64_t>(resume->state.size()) != protocol.n)
      throw std::invalid_argument("jam: resume point has " + std::to_string(resume->state.size()) + " grains, the protocol " +
                                  std::to_string(protocol.n));
    r.state = resume->state;
  } else {
    RsaParams rp;
    rp.n = protocol.n;
    rp.phi = protocol.phi0;
    rp.seed = protocol.seed;
    rp.max_attempts = protocol.rsa_attempts;
    r.state = random_sequential_addition(protocol.model.shapes[0], rp);
  }
  RunInfo info;
  info.stage = RunStage::kJam;
  info.n_grains = protocol.n;
  info.jam = &protocol;
  info.start_cell = r.state.cell;
  info.resumed = resume != nullptr;
  info.start_step = resume ? static_cast<std::uint64_t>(resume->iteration) : 0;
  for (Observer* o : observers) o->on_start(info);
  const std::int64_t every = protocol.progress_every;
  std::int64_t last_checkpoint = resume ? resume->iteration : 0;
  auto progress_of = [&](const JammingProgress& g, bool report) {
    Progress p;
    p.stage = RunStage::kJam;
    p.state = &r.state;
    p.step = static_cast<std::uint64_t>(g.iteration);
    p.steps_since_checkpoint = static_cast<std::uint64_t>(g.iteration - last_checkpoint);
    p.jamming = g;
    p.skin = g.skin;
    p.report = report;
    return p;
  };
  JammingHooks hooks;
  hooks.resume = resume;
  hooks.progress_every = every;
  hooks.control = [&](const JammingProgress& g) {
    const Action a = detail::strongest(observers, progress_of(g, g.iteration % every == 0));
    return a == Action::kCheckpointAndStop ? JammingRequest::kCheckpointAndStop
           : a == Action::kCheckpoint      ? JammingRequest::kCheckpoint
                                           : JammingRequest::kContinue;
  };
  hooks.checkpoint = [&](const JammingCheckpoint& ck) {
    CheckpointInfo ci;
    ci.jam = &ck;
    ci.skin = ck.skin;
    for (Observer* o : observers) o->on_checkpoint(ci);
    last_checkpoint = ck.iteration;
  };
  r.report = core::jam(r.state, protocol.model, protocol.jamming, hooks);
  if (r.report.stopped) {
    r.completed = false;
    RunSummary sum;
    sum.stage = RunStage::kJam;
    sum.completed = false;
    sum.step = static_cast<std::uint64_t>(r.report.iterations);
    for (Observer* o : observers) o->on_finish(sum);
    return r;
  }
  {  // the converged iteration's progress line
    const JammingProgress g{r.report.iterations, r.report.enthalpy_final, r.report.phi_final, r.report.residuals,
                            r.report.skin};
    (void)detail::strongest(observers, progress_of(g, true));  // no step follows: requests are moot
  }
  EvaluationOptions eo;
  r.evaluation = evaluate_configuration(r.state, protocol.model, eo);
  r.contacts = contact_statistics(r.evaluation);
  r.residuals = jamming_residuals(r.evaluation, protocol.jamming.pressure);
  FrameSample fs;
  fs.frame = frame_from_state(r.state);
  fs.frame.step = 0;
  fs.frame.time = 0.0;
  fs.frame.kind = kFrameStart;
  fs.frame.contacts = detail::frame_contacts(r.evaluation);
  fs.contacts = r.contacts;
  fs.macro.cell = r.state.cell;
  fs.macro.sigma_int = r.evaluation.sigma_int;
  fs.macro.pressure_internal = r.evaluation.pressure;
  fs.macro.energy = r.evaluation.energy;
  fs.macro.enthalpy_applied = r.evaluation.energy + protocol.jamming.pressure * r.state.cell.volume();
  fs.macro.strain = cell_strain(r.state.cell, r.state.cell);
  fs.macro.z = r.contacts.z_mean;
  for (const auto& f : r.evaluation.force) fs.max_force = std::max(fs.max_force, f.norm());
  fs.max_overlap_volume = r.evaluation.max_overlap_volume;
  for (Observer* o : observers) o->on_frame(fs);
  RunSummary sum;
  sum.stage = RunStage::kJam;
  sum.completed = true;
  sum.step = static_cast<std::uint64_t>(r.report.iterations);
  sum.n_frames = 1;
  for (Observer* o : observers) o->on_finish(sum);
  return r;
}

namespace {

// The built-in engine's steps: one Integrator step per batch, so observers see every step.
class BuiltinStepper final : public CreepStepper {
 public:
  BuiltinStepper(const std::string& integrator, OverdampedSystem& system)
      : integrator_(make_integrator(integrator)), rates_([&system](const State& s, StateRates& r) { system(s, r); }) {}
  StepBatch advance(State& x, double dt, double t_event) override {
    const StepPlan plan = plan_steps(x.time, dt, t_event, 1);
    if (!plan.lands) {
      integrator_->step(x, dt, rates_);
      return {1, false};
    }
    StepBatch b{0, true};
    if (plan.landing_step) {
      integrator_->step(x, t_event - x.time, rates_);
      b.steps = 1;
    }
    x.time = t_event;
    return b;
  }

 private:
  std::unique_ptr<Integrator> integrator_;
  RateFunction rates_;  // one for the whole run: the system (neighbour list, workspaces) persists
};

}  // namespace

CreepResult OverdampedBackend::creep(const CreepProtocol& p, const CreepStart& start,
                                     std::span<Observer* const> observers) {
  p.validate();
  State x = start.packing;
  x.step = 0;
  x.time = 0.0;
  const Cell h0 = x.cell;  // strains are against the packing's own cell, so they include the step
  x = step_strain_xx(x, p.step_strain_xx);  // t = 0⁺ (replaced by the resume point's state in the loop)
  OverdampedSystem system(start.model, p.overdamped_params(), p.skin);
  system.evaluate(x);  // fails here, before any output, if the packing cannot be evaluated
  BuiltinStepper stepper(p.integrator, system);
  return run_creep_loop(p, start, std::move(x), h0, system, stepper, observers);
}

}  // namespace creepkit::core
