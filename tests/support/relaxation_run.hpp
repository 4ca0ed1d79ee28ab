#pragma once
// A fixed-cell stress relaxation run on the committed N = 64 packing (tests/data/packings/oct_n64_p1e-3_s3.h5):
// an affine step strain ε_xx, then Mode B at the fixed strained cell (CreepProtocol::fixed_cell,
// step_strain_xx; docs/relaxation.md), recorded frame by frame and sample by sample.
#include "creepkit/core/dynamics/builtin_backend.hpp"
#include "creepkit/io/packing_file.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace creepkit::test {

inline const std::string kRelaxationPacking = std::string(CREEPKIT_TEST_DATA_DIR) + "/packings/oct_n64_p1e-3_s3.h5";

struct RelaxationCase {
  io::Packing packing;
  core::CreepProtocol protocol;
  core::CreepStart start;
};

/// Step ε (compressive < 0), then `duration` [t_0] at the fixed cell; samples every 2 t_0, 10 log frames a decade.
inline RelaxationCase relaxation_case(double eps, double duration, const std::string& integrator = "heun",
                                      double dt = 0.0) {
  RelaxationCase c;
  c.packing = io::read_packing(kRelaxationPacking);
  c.protocol.pressure = c.packing.pressure;
  c.protocol.duration = duration;
  c.protocol.frames_per_decade = 10;
  c.protocol.observables_every = 2.0;
  c.protocol.skin = c.packing.parameters.at("skin").get<double>();
  c.protocol.fixed_cell = true;
  c.protocol.step_strain_xx = eps;
  c.protocol.integrator = integrator;
  c.protocol.dt = dt;
  c.protocol = core::resolve_creep_protocol(c.protocol, c.packing.model, c.packing.state.cell);
  c.start.packing = c.packing.state;
  c.start.model = c.packing.model;
  return c;
}

class RelaxationRecorder final : public core::Observer {
 public:
  std::vector<core::FrameSample> frames;
  std::vector<core::MacroSample> samples;
  void on_frame(const core::FrameSample& f) override { frames.push_back(f); }
  void on_sample(const core::MacroSample& m) override { samples.push_back(m); }
};

/// Runs the case with the built-in backend; a run that does not complete fails the calling test.
inline RelaxationRecorder run_relaxation(const RelaxationCase& c) {
  RelaxationRecorder r;
  core::Observer* const obs[] = {&r};
  core::OverdampedBackend backend;
  EXPECT_TRUE(backend.creep(c.protocol, c.start, obs).completed);
  return r;
}

}  // namespace creepkit::test
