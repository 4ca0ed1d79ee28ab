#include "creepkit/core/dynamics/builtin_backend.hpp"

#include "creepkit/core/dynamics/integrator_factory.hpp"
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
namespace {

Action strongest(std::span<Observer* const> observers, const Progress& p) {
  Action a = Action::kContinue;
  for (Observer* o : observers) a = std::max(a, o->on_progress(p));
  return a;
}

double type_count(const ContactStatistics& cs, ContactType t) {
  return static_cast<double>(cs.type_counts[static_cast<std::size_t>(t)]);
}

// The contacts of a frame from an evaluation's contact list.
std::vector<Contact> frame_contacts(const Evaluation& ev) {
  std::vector<Contact> contacts;
  contacts.reserve(ev.contacts.size());
  for (const auto& c : ev.contacts) contacts.push_back({c.i, c.j, c.volume, c.force});
  return contacts;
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
    const Action a = strongest(observers, progress_of(g, g.iteration % every == 0));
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
    (void)strongest(observers, progress_of(g, true));  // no step follows: requests are moot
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
  fs.frame.contacts = frame_contacts(r.evaluation);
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

CreepResult OverdampedBackend::creep(const CreepProtocol& p, const CreepStart& start,
                                     std::span<Observer* const> observers) {
  p.validate();
  const OverdampedParams op = p.overdamped_params();
  State x = start.packing;
  x.step = 0;
  x.time = 0.0;
  const Cell h0 = x.cell;  // strains are against the packing's own cell, so they include the step
  x = step_strain_xx(x, p.step_strain_xx);  // t = 0⁺ (replaced by the resume point's state below)
  OverdampedSystem system(start.model, op, p.skin);
  system.evaluate(x);  // fails here, before any output, if the packing cannot be evaluated
  const std::unique_ptr<Integrator> integrator = make_integrator(p.integrator);
  // One rate function for the whole run: the system (neighbour list, workspaces) persists across steps.
  const RateFunction rates = [&system](const State& s, StateRates& r) { system(s, r); };
  FrameSchedule frames(p.schedule());  // generated on the fly: O(1) memory whatever the duration
  std::int64_t n_series = 0;           // dense samples emitted (entry k at k·observables_every)
  if (start.resume) n_series = resume_creep(*start.resume, start.model, frames, x);

  const RunInfo info = creep_run_info(p, start, x, h0);
  for (Observer* o : observers) o->on_start(info);

  auto macro = [&](const Evaluation& ev, double z) { return creep_macro(ev, z, x, h0, op); };
  FrameSample fs;  // reused (its vectors keep their capacity)
  auto emit_frame = [&](std::uint8_t kind) {
    const EvaluationOptions eo;
    const Evaluation& ev = system.evaluate(x, eo);
    fs.contacts = contact_statistics(ev);
    fs.frame = frame_from_state(x);
    fs.frame.step = static_cast<std::int64_t>(x.step);
    fs.frame.time = x.time;
    fs.frame.kind = kind;
    fs.frame.contacts = frame_contacts(ev);
    fs.max_force = 0.0;
    for (const auto& F : ev.force) fs.max_force = std::max(fs.max_force, F.norm());
    fs.max_overlap_volume = ev.max_overlap_volume;
    fs.macro = macro(ev, fs.contacts.z_mean);
    set_frame_observables(fs, ev);
    for (Observer* o : observers) o->on_frame(fs);
  };
  auto emit_sample = [&]() {
    EvaluationOptions eo;
    eo.collect_contacts = false;
    eo.classify_contacts = false;
    const Evaluation& ev = system.evaluate(x, eo);
    const MacroSample m = macro(ev, ev.contacts_per_grain());
    for (Observer* o : observers) o->on_sample(m);
    ++n_series;
  };
  ResumePoint point;
  auto checkpoint = [&](bool final) {
    point.state = x;
    point.n_frames = frames.position() + 1;
    point.n_series = n_series;
    CheckpointInfo ci;
    ci.point = &point;
    ci.final = final;
    ci.skin = system.verlet_list().skin_for(x.cell).skin;
    for (Observer* o : observers) o->on_checkpoint(ci);
  };
  auto finish = [&](bool completed) {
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
  const double dt = p.dt;
  std::uint64_t steps_since_checkpoint = 0;
  while (!frames.done()) {
    const double t_frame = frames.peek().time;
    const double t_series = p.observables_every > 0.0 ? decimal_multiple(n_series, p.observables_every)
                                                      : std::numeric_limits<double>::infinity();
    const double t_event = std::min(t_frame, t_series);
    double h = dt;
    bool land = false;
    if (x.time + dt >= t_event - 1e-9 * dt) {
      h = t_event - x.time;
      land = true;
    }
    if (h > 1e-12 * dt) {
      integrator->step(x, h, rates);
      ++steps_since_checkpoint;
    }
    if (land) {
      x.time = t_event;
      if (t_frame <= t_event) emit_frame(frames.next().kind);
      if (t_series <= t_event) emit_sample();
    }
    const Progress pr = creep_progress(p, x, h0, steps_since_checkpoint, system.verlet_list().skin_in_use());
    const Action a = strongest(observers, pr);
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
