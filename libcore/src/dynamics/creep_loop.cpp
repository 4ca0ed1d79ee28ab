#include "creepkit/core/dynamics/creep_loop.hpp"

#include "creepkit/core/dynamics/frame_schedule.hpp"
#include "observer_stream.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <string>

namespace creepkit::core {
namespace {

double type_count(const ContactStatistics& cs, ContactType t) {
  return static_cast<double>(cs.type_counts[static_cast<std::size_t>(t)]);
}

// A creep frame's named observables, from its evaluation, contact statistics and macro sample.
void set_frame_observables(FrameSample& fs, const Evaluation& ev) {
  const ContactStatistics& cs = fs.contacts;
  const CellStrain& e = fs.macro.strain;
  fs.observables = {{"pressure_internal", ev.pressure},
                    {"energy", ev.energy},
                    {"enthalpy_applied", fs.macro.enthalpy_applied},
                    {"eps_v", e.eps_v},
                    {"gamma", e.gamma},
                    {"eps_xx", e.eps_xx},
                    {"eps_transverse", e.eps_transverse},
                    {"max_force", fs.max_force},
                    {"z", cs.z_mean},
                    {"z_no_rattlers", cs.z_no_rattlers},
                    {"n_rattlers", static_cast<double>(cs.n_rattlers)},
                    {"max_overlap_volume", ev.max_overlap_volume},
                    {"n_vertex_face", type_count(cs, ContactType::vertex_face)},
                    {"n_edge_edge", type_count(cs, ContactType::edge_edge)},
                    {"n_edge_face", type_count(cs, ContactType::edge_face)},
                    {"n_face_face", type_count(cs, ContactType::face_face)},
                    {"sigma_int", ev.sigma_int},
                    {"strain", e.E}};
}

// A creep run's resume point checked against the packing and the frame schedule (whose frames up to it are
// skipped); then x is its state. Returns the dense samples already emitted.
std::int64_t resume_creep(const ResumePoint& rp, const ContactModel& model, FrameSchedule& frames, State& x) {
  if (rp.state.size() != x.size())
    throw std::invalid_argument("creep: resume point has " + std::to_string(rp.state.size()) + " grains, the packing " +
                                std::to_string(x.size()));
  if (rp.n_frames < 1)
    throw std::invalid_argument("creep: resume point n_frames = " + std::to_string(rp.n_frames) + " must be >= 1");
  const std::int64_t skipped = frames.skip(rp.n_frames - 1);  // frame 0 is the start
  if (skipped != rp.n_frames - 1)
    throw std::invalid_argument("creep: resume point n_frames = " + std::to_string(rp.n_frames) + " must be in [1, " +
                                std::to_string(skipped + 1) + "] for this frame schedule");
  if (rp.n_series < 0) throw std::invalid_argument("creep: resume point n_series = " + std::to_string(rp.n_series) + " must be >= 0");
  rp.state.validate(static_cast<std::int32_t>(model.shapes.size()));
  x = rp.state;
  return rp.n_series;
}

// What the observers learn of a creep run at its start.
RunInfo creep_run_info(const CreepProtocol& p, const CreepStart& start, const State& x, const Cell& h0) {
  RunInfo info;
  info.stage = RunStage::kCreep;
  info.n_grains = static_cast<std::int64_t>(x.size());
  info.creep = &p;
  info.start_cell = h0;
  info.resumed = start.resume.has_value();
  info.start_step = x.step;
  info.start_time = x.time;
  return info;
}

// A creep run's macroscopic sample of state x (evaluation ev, coordination z), strains against h0.
MacroSample creep_macro(const Evaluation& ev, double z, const State& x, const Cell& h0, const OverdampedParams& op) {
  MacroSample m;
  m.step = static_cast<std::int64_t>(x.step);
  m.time = x.time;
  m.cell = x.cell;
  m.sigma_int = ev.sigma_int;
  m.pressure_internal = ev.pressure;
  m.energy = ev.energy;
  m.enthalpy_applied = applied_enthalpy(ev.energy, x.cell, h0, op);
  m.strain = cell_strain(x.cell, h0);
  m.z = z;
  return m;
}

// A creep run's progress after a step.
Progress creep_progress(const CreepProtocol& p, const State& x, const Cell& h0, std::uint64_t steps_since_checkpoint,
                        const ListSkin& skin) {
  Progress pr;
  pr.stage = RunStage::kCreep;
  pr.state = &x;
  pr.start_cell = &h0;
  pr.step = x.step;
  pr.time = x.time;
  pr.duration = p.duration;
  pr.steps_since_checkpoint = steps_since_checkpoint;
  pr.skin = skin;
  return pr;
}

}  // namespace

StepPlan plan_steps(double time, double dt, double t_event, std::uint64_t max_steps) {
  StepPlan plan;
  double t = time;
  while (plan.full_steps < max_steps) {
    if (t + dt >= t_event - 1e-9 * dt) {
      plan.lands = true;
      plan.landing_step = t_event - t > 1e-12 * dt;
      return plan;
    }
    t += dt;
    ++plan.full_steps;
  }
  return plan;
}

CreepResult run_creep_loop(const CreepProtocol& p, const CreepStart& start, State x, const Cell& h0,
                           OverdampedSystem& system, CreepStepper& stepper, std::span<Observer* const> observers) {
  const OverdampedParams op = p.overdamped_params();
  FrameSchedule frames(p.schedule());  // generated on the fly: O(1) memory whatever the duration
  std::int64_t n_series = 0;           // dense samples emitted (entry k at k·observables_every)
  if (start.resume) n_series = resume_creep(*start.resume, start.model, frames, x);
  stepper.begin(x);

  const RunInfo info = creep_run_info(p, start, x, h0);
  for (Observer* o : observers) o->on_start(info);

  auto macro = [&](const Evaluation& ev, double z) { return creep_macro(ev, z, x, h0, op); };
  FrameSample fs;  // reused (its vectors keep their capacity)
  // A process without observers (the other MPI ranks of a parallel stepper) evaluates nothing.
  const bool observed = !observers.empty();
  auto emit_frame = [&](std::uint8_t kind) {
    stepper.sync(x);
    if (!observed) return;
    const EvaluationOptions eo;
    const Evaluation& ev = system.evaluate(x, eo);
    fs.contacts = contact_statistics(ev);
    fs.frame = frame_from_state(x);
    fs.frame.step = static_cast<std::int64_t>(x.step);
    fs.frame.time = x.time;
    fs.frame.kind = kind;
    fs.frame.contacts = detail::frame_contacts(ev);
    fs.max_force = 0.0;
    for (const auto& F : ev.force) fs.max_force = std::max(fs.max_force, F.norm());
    fs.max_overlap_volume = ev.max_overlap_volume;
    fs.macro = macro(ev, fs.contacts.z_mean);
    set_frame_observables(fs, ev);
    for (Observer* o : observers) o->on_frame(fs);
  };
  auto emit_sample = [&]() {
    stepper.sync(x);
    ++n_series;
    if (!observed) return;
    EvaluationOptions eo;
    eo.collect_contacts = false;
    eo.classify_contacts = false;
    const Evaluation& ev = system.evaluate(x, eo);
    const MacroSample m = macro(ev, ev.contacts_per_grain());
    for (Observer* o : observers) o->on_sample(m);
  };
  ResumePoint point;
  auto checkpoint = [&](bool final) {
    stepper.sync(x);
    point.state = x;
    point.n_frames = frames.position() + 1;
    point.n_series = n_series;
    CheckpointInfo ci;
    ci.point = &point;
    ci.final = final;
    ci.skin = observed ? system.verlet_list().skin_for(x.cell).skin : 0.0;
    for (Observer* o : observers) o->on_checkpoint(ci);
  };
  auto finish = [&](bool completed) {
    stepper.sync(x);
    RunSummary s;
    s.stage = RunStage::kCreep;
    s.completed = completed;
    s.step = x.step;
    s.time = x.time;
    s.n_frames = frames.position() + 1;
    for (Observer* o : observers) o->on_finish(s);
    CreepResult r;
    r.end.state = x;
    r.end.n_frames = frames.position() + 1;
    r.end.n_series = n_series;
    r.completed = completed;
    return r;
  };

  if (!start.resume) {
    emit_frame(kFrameStart);  // t = 0: the packing (after the step strain, if any), before σ_ext acts
    if (p.observables_every > 0.0) emit_sample();
    checkpoint(false);  // a run stopped at any later point can be resumed
  }
  std::uint64_t steps_since_checkpoint = 0;
  while (!frames.done()) {
    const double t_frame = frames.peek().time;
    const double t_series = p.observables_every > 0.0 ? decimal_multiple(n_series, p.observables_every)
                                                      : std::numeric_limits<double>::infinity();
    const double t_event = std::min(t_frame, t_series);
    const StepBatch b = stepper.advance(x, p.dt, t_event);
    steps_since_checkpoint += b.steps;
    if (b.landed) {
      if (t_frame <= t_event) emit_frame(frames.next().kind);
      if (t_series <= t_event) emit_sample();
    }
    const Progress pr = creep_progress(p, x, h0, steps_since_checkpoint, system.verlet_list().skin_in_use());
    const Action a = stepper.agree(detail::strongest(observers, pr));
    if (a != Action::kContinue) {
      checkpoint(false);
      steps_since_checkpoint = 0;
      if (a == Action::kCheckpointAndStop) return finish(false);
    }
  }
  checkpoint(true);
  return finish(true);
}

}  // namespace creepkit::core
