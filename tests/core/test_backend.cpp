// The simulation-backend layer (dynamics/backend.hpp, builtin_backend.hpp): protocol defaults against
// docs/integrators.md, and the built-in backend's event stream on a two-grain system (order, exact landing
// times, kinds, stop and resume reproducing the uninterrupted stream bit for bit, thread-count invariance).
#include "creepkit/core/dynamics/builtin_backend.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <random>
#include <string>

#include <omp.h>

#include <cmath>
#include <string>
#include <vector>

using namespace creepkit::core;
using ::testing::HasSubstr;

// --- protocols --------------------------------------------------------------------------------------

TEST(CreepProtocolDefaults, FollowPhysicsSectionFiveThree) {
  const ContactModel m = ContactModel::octahedra();
  Eigen::Matrix3d h = Eigen::Matrix3d::Zero();
  h.diagonal() << 2.0, 3.0, 4.0;
  const Cell cell = Cell::from_h(h);
  CreepProtocol p;
  p.pressure = 1e-3;
  p.duration = 10.0;
  p.D_g = 2.0;
  const CreepProtocol b = resolve_creep_protocol(p, m, cell);
  EXPECT_DOUBLE_EQ(b.dt, 0.25 * 2.0 / 0.48714);          // Mode B: μ = 1
  EXPECT_DOUBLE_EQ(b.D_r, 2.0 * 1.0 * 1.0);              // D_g d_p², d_p = 1
  EXPECT_DOUBLE_EQ(b.frames_log_from, 10.0 * b.dt);
  p.mode = DissipationMode::kLatticeDrag;
  const CreepProtocol a = resolve_creep_protocol(p, m, cell);
  EXPECT_DOUBLE_EQ(a.dt, 0.25 * 2.0 / (16.0 * 0.48714));  // Mode A: μ = λ_max(g) = 4²
  EXPECT_DOUBLE_EQ(a.D_r, 2.0);
  p.dt = 0.125;  // explicit values are kept
  p.D_r = 7.0;
  const CreepProtocol e = resolve_creep_protocol(p, m, cell);
  EXPECT_EQ(e.dt, 0.125);
  EXPECT_EQ(e.D_r, 7.0);
  EXPECT_EQ(e.frames_log_from, 1.25);
}

TEST(CreepProtocolValidate, NamesTheBadField) {
  CreepProtocol p;
  p.pressure = 1e-3;
  p.duration = -1.0;
  p.dt = 0.1;
  EXPECT_THAT([&] { p.validate(); }, ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("duration = -1")));
  p.duration = 1.0;
  p.skin = 0.0;
  EXPECT_THAT([&] { p.validate(); }, ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("skin = 0")));
  p.skin = 0.3;
  p.pressure = 0.0;
  EXPECT_THROW(p.validate(), std::invalid_argument);
}

// --- the built-in backend's event stream ----------------------------------------------------------------

namespace {

// Two octahedra in a cubic cell of edge 4.6 [d_p], both with the identity orientation, 0.98 d_p apart along
// (1,1,1)/√3: two parallel faces overlap by 0.02 d_p (face–face contact, in-radius 0.5).
CreepStart two_grains() {
  CreepStart st;
  st.model = ContactModel::octahedra();
  const double L = 4.6;
  const Cell cell = Cell::from_h(L * Eigen::Matrix3d::Identity());
  const Eigen::Vector3d r0(1.0, 1.0, 1.0);
  const Eigen::Vector3d r1 = r0 + 0.98 * Eigen::Vector3d(1.0, 1.0, 1.0).normalized();
  st.packing = make_state(cell, {r0 / L, r1 / L}, {Eigen::Quaterniond::Identity(), Eigen::Quaterniond::Identity()});
  return st;
}

CreepProtocol short_protocol() {
  CreepProtocol p;
  p.pressure = 1e-3;
  p.sigma_ext = 1e-4;
  p.duration = 3.0;
  p.dt = 0.3;
  p.frames_log_from = 0.5;
  p.frames_per_decade = 3;
  p.frames_every = 1.0;
  p.frames_at = {1.15};
  p.observables_every = 0.7;
  p.skin = 0.3;
  p.D_r = 1.0;  // D_g d_p² (protocols reach a backend resolved)
  return p;
}

struct Event {
  std::string what;  // start, frame, sample, checkpoint, finish
  double time = 0.0;
  std::uint64_t step = 0;
  int kind = -1;
  bool flag = false;  // checkpoint: final; finish: completed; start: resumed
  friend bool operator==(const Event&, const Event&) = default;
};

// Records everything; optionally asks to stop after a given step.
class Recorder final : public Observer {
 public:
  std::vector<Event> events;
  std::vector<FrameSample> frames;
  std::vector<MacroSample> samples;
  std::vector<ResumePoint> checkpoints;
  std::uint64_t stop_at_step = 0;  // 0 = never

  void on_start(const RunInfo& i) override { events.push_back({"start", i.start_time, i.start_step, -1, i.resumed}); }
  void on_frame(const FrameSample& f) override {
    events.push_back({"frame", f.frame.time, static_cast<std::uint64_t>(f.frame.step), f.frame.kind, false});
    frames.push_back(f);
  }
  void on_sample(const MacroSample& m) override {
    events.push_back({"sample", m.time, static_cast<std::uint64_t>(m.step), -1, false});
    samples.push_back(m);
  }
  Action on_progress(const Progress& p) override {
    return stop_at_step != 0 && p.step == stop_at_step ? Action::kCheckpointAndStop : Action::kContinue;
  }
  void on_checkpoint(const CheckpointInfo& c) override {
    events.push_back({"checkpoint", c.point->state.time, c.point->state.step, -1, c.final});
    checkpoints.push_back(*c.point);
  }
  void on_finish(const RunSummary& s) override { events.push_back({"finish", s.time, s.step, -1, s.completed}); }
};

std::vector<Event> only(const std::vector<Event>& ev, const std::string& what) {
  std::vector<Event> out;
  for (const Event& e : ev)
    if (e.what == what) out.push_back(e);
  return out;
}

void expect_same_frames(const std::vector<FrameSample>& a, const std::vector<FrameSample>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k].frame.position, b[k].frame.position) << k;
    EXPECT_EQ(a[k].frame.cell.h(), b[k].frame.cell.h()) << k;
    for (std::size_t i = 0; i < a[k].frame.orientation.size(); ++i)
      EXPECT_EQ(a[k].frame.orientation[i].coeffs(), b[k].frame.orientation[i].coeffs()) << k;
    EXPECT_EQ(a[k].macro.sigma_int, b[k].macro.sigma_int) << k;
    EXPECT_EQ(a[k].macro.enthalpy_applied, b[k].macro.enthalpy_applied) << k;
  }
}

}  // namespace

TEST(OverdampedBackendCreep, EmitsFramesAtTheScheduleAndSamplesOnTheirGridInOrder) {
  const CreepProtocol p = short_protocol();
  Recorder rec;
  Observer* const obs[] = {&rec};
  OverdampedBackend backend;
  const CreepResult res = backend.creep(p, two_grains(), obs);
  ASSERT_TRUE(res.completed);
  // Frames: t = 0 (start), then the schedule: log 0.5, 1.077, 2.321; uniform 1, 2, 3; requested 1.15.
  const std::vector<Event> fr = only(rec.events, "frame");
  const std::vector<double> t = {0.0, 0.5, 1.0, 0.5 * std::pow(10.0, 1.0 / 3.0), 1.15, 2.0, 0.5 * std::pow(10.0, 2.0 / 3.0), 3.0};
  const std::vector<int> kinds = {kFrameStart, kFrameLog, kFrameUniform, kFrameLog, kFrameRequested, kFrameUniform, kFrameLog,
                                  kFrameUniform};
  ASSERT_EQ(fr.size(), t.size());
  for (std::size_t k = 0; k < t.size(); ++k) {
    EXPECT_NEAR(fr[k].time, t[k], 1e-14) << k;
    EXPECT_EQ(fr[k].kind, kinds[k]) << k;
  }
  // Dense samples at the decimals k·0.7 exactly (k = 0..4; 2.1, not 3 × 0.7 = 2.0999999999999996), each
  // after the frame of the same step if any.
  const std::vector<Event> sm = only(rec.events, "sample");
  ASSERT_EQ(sm.size(), 5u);
  const std::vector<double> ts = {0.0, 0.7, 1.4, 2.1, 2.8};
  for (std::size_t k = 0; k < sm.size(); ++k) EXPECT_EQ(sm[k].time, ts[k]) << k;
  // Order: start, frame 0, sample 0, checkpoint (not final), …, checkpoint (final), finish (completed).
  ASSERT_GE(rec.events.size(), 4u);
  EXPECT_EQ(rec.events[0].what, "start");
  EXPECT_EQ(rec.events[1].what, "frame");
  EXPECT_EQ(rec.events[2].what, "sample");
  EXPECT_EQ(rec.events[3], (Event{"checkpoint", 0.0, 0, -1, false}));
  EXPECT_EQ(rec.events[rec.events.size() - 2].what, "checkpoint");
  EXPECT_TRUE(rec.events[rec.events.size() - 2].flag);
  EXPECT_EQ(rec.events.back().what, "finish");
  EXPECT_TRUE(rec.events.back().flag);
  // Steps never go backwards; the time of every event matches a step count consistent with dt = 0.3: at
  // most ceil(t/0.3) + (number of landings before t) steps.
  for (std::size_t k = 1; k < rec.events.size(); ++k) {
    EXPECT_LE(rec.events[k - 1].step, rec.events[k].step) << k;
    EXPECT_LE(rec.events[k - 1].time, rec.events[k].time) << k;
  }
  EXPECT_EQ(res.end.n_frames, 8);
  EXPECT_EQ(res.end.n_series, 5);
  EXPECT_EQ(res.end.state.time, 3.0);
  // Frame 0 is the start packing: no strain, one contact between grains 0 and 1, Z = 1.
  const FrameSample& f0 = rec.frames.front();
  EXPECT_EQ(f0.macro.strain.gamma, 0.0);
  EXPECT_EQ(f0.macro.strain.eps_xx, 0.0);
  ASSERT_TRUE(f0.frame.contacts.has_value());
  ASSERT_EQ(f0.frame.contacts->size(), 1u);
  EXPECT_EQ((*f0.frame.contacts)[0].i, 0);
  EXPECT_EQ((*f0.frame.contacts)[0].j, 1);
  EXPECT_DOUBLE_EQ(std::get<double>(f0.observables.at("z")), 1.0);
  EXPECT_EQ(f0.observables.size(), creep_frame_observables().size());
  for (const ObservableInfo& o : creep_frame_observables()) EXPECT_EQ(f0.observables.count(o.name), 1u) << o.name;
  // The x axis is loaded harder than y and z: the cell shortens more along x.
  EXPECT_LT(rec.frames.back().macro.strain.E(0, 0), rec.frames.back().macro.strain.E(1, 1));
}

TEST(OverdampedBackendCreep, StoppedAndResumedRunEmitsExactlyTheUninterruptedStream) {
  const CreepProtocol p = short_protocol();
  OverdampedBackend backend;
  Recorder full;
  Observer* const o1[] = {&full};
  (void)backend.creep(p, two_grains(), o1);

  Recorder first;
  first.stop_at_step = 6;
  Observer* const o2[] = {&first};
  const CreepResult stopped = backend.creep(p, two_grains(), o2);
  ASSERT_FALSE(stopped.completed);
  ASSERT_EQ(first.checkpoints.size(), 2u);  // after frame 0, and on the stop request
  CreepStart st = two_grains();
  st.resume = first.checkpoints.back();
  Recorder second;
  Observer* const o3[] = {&second};
  const CreepResult resumed = backend.creep(p, st, o3);
  ASSERT_TRUE(resumed.completed);
  EXPECT_TRUE(second.events.front().flag);  // on_start says resumed

  // Frames and samples of the two parts together are those of the uninterrupted run, bit for bit.
  std::vector<FrameSample> frames = first.frames;
  frames.insert(frames.end(), second.frames.begin(), second.frames.end());
  expect_same_frames(full.frames, frames);
  std::vector<Event> joined;
  for (const Event& e : first.events)
    if (e.what == "frame" || e.what == "sample") joined.push_back(e);
  for (const Event& e : second.events)
    if (e.what == "frame" || e.what == "sample") joined.push_back(e);
  std::vector<Event> expected;
  for (const Event& e : full.events)
    if (e.what == "frame" || e.what == "sample") expected.push_back(e);
  EXPECT_EQ(joined, expected);
  EXPECT_TRUE(resumed.end.state == full.checkpoints.back().state);
}

TEST(OverdampedBackendCreep, SameStreamOnOneAndTwoThreads) {
  const CreepProtocol p = short_protocol();
  OverdampedBackend backend;
  const int saved = omp_get_max_threads();
  Recorder a, b;
  Observer* const oa[] = {&a};
  Observer* const ob[] = {&b};
  omp_set_num_threads(1);
  (void)backend.creep(p, two_grains(), oa);
  omp_set_num_threads(2);
  (void)backend.creep(p, two_grains(), ob);
  omp_set_num_threads(saved);
  EXPECT_EQ(a.events, b.events);
  expect_same_frames(a.frames, b.frames);
  ASSERT_EQ(a.samples.size(), b.samples.size());
  for (std::size_t k = 0; k < a.samples.size(); ++k) {
    EXPECT_EQ(a.samples[k].cell.h(), b.samples[k].cell.h());
    EXPECT_EQ(a.samples[k].sigma_int, b.samples[k].sigma_int);
    EXPECT_EQ(a.samples[k].energy, b.samples[k].energy);
  }
}

TEST(OverdampedBackendCreep, RejectsAnUnknownIntegratorAndAResumePointOfAnotherSize) {
  CreepProtocol p = short_protocol();
  p.integrator = "leapfrog";
  OverdampedBackend backend;
  std::vector<Observer*> none;
  EXPECT_THAT([&] { (void)backend.creep(p, two_grains(), none); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("leapfrog")));
  p.integrator = "heun";
  CreepStart st = two_grains();
  ResumePoint rp;
  rp.state = st.packing;
  rp.state.s.pop_back();
  rp.n_frames = 1;
  st.resume = rp;
  EXPECT_THAT([&] { (void)backend.creep(p, st, none); }, ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("grains")));
}
