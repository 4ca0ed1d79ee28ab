// Creep stepping cost: Heun steps of the overdamped metric-cell dynamics (docs/model.md §5) on the
// shipped N = 512 packing (data/packings/oct_n512_p1e-4_s512.h5) and on N = 4096 (the jammed
// data/packings/oct_n4096_p1e-4_s4096.h5 if present, else make_random_packing φ = 0.55, seed 4096), on
// 1 and 2 threads; and the parts of one step: a rate evaluation (forces, moments, stress → rates), a
// neighbour-list build, the integrator's own arithmetic (rates precomputed), and a stored frame (full
// evaluation with contacts and classification, contact statistics, and the H5MD append).
// Counters: steps/s and grain-steps/s (items). CPU time is the process's (all threads).
// Run: bench-creep [--benchmark_filter=...] ; arguments are N and the thread count.
#include "creepkit/core/contact/contact_statistics.hpp"
#include "creepkit/core/dynamics/builtin_backend.hpp"
#include "creepkit/core/dynamics/integrator_factory.hpp"
#include "creepkit/core/random_packing.hpp"
#include "creepkit/io/h5md_writer.hpp"
#include "creepkit/io/packing_file.hpp"
#include "creepkit/io/trajectory_observer.hpp"

#include <benchmark/benchmark.h>
#include <omp.h>

#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <unistd.h>

namespace ck = creepkit::core;
namespace cio = creepkit::io;
namespace fs = std::filesystem;

namespace {

const fs::path kData = fs::path(__FILE__).parent_path().parent_path() / "data" / "packings";

struct Case {
  ck::State state;
  ck::ContactModel model;
  ck::CreepProtocol protocol;
};

const Case& get_case(std::int64_t n) {
  static std::map<std::int64_t, Case> cache;
  auto it = cache.find(n);
  if (it != cache.end()) return it->second;
  Case c;
  const fs::path file = kData / (n == 512 ? "oct_n512_p1e-4_s512.h5" : "oct_n4096_p1e-4_s4096.h5");
  double pressure = 1e-4, skin = 0.3;
  if (fs::exists(file)) {
    const cio::Packing p = cio::read_packing(file);
    c.state = p.state;
    c.model = p.model;
    pressure = p.pressure;
    if (p.parameters.contains("skin")) skin = p.parameters["skin"].get<double>();
  } else {
    c.model = ck::ContactModel::octahedra();
    ck::RandomPackingParams rp;
    rp.n = n;
    rp.seed = static_cast<std::uint64_t>(n);
    c.state = ck::make_random_packing(rp, c.model);
  }
  c.protocol.pressure = pressure;
  c.protocol.sigma_ext = 1e-2 * pressure;
  c.protocol.duration = 1e9;
  c.protocol.skin = skin;
  c.protocol = ck::resolve_creep_protocol(c.protocol, c.model, c.state.cell);
  return cache.emplace(n, std::move(c)).first->second;
}

void set_threads(benchmark::State& st) { omp_set_num_threads(static_cast<int>(st.range(1))); }

void BM_CreepStep(benchmark::State& st) {
  set_threads(st);
  const Case& c = get_case(st.range(0));
  ck::OverdampedSystem system(c.model, c.protocol.overdamped_params(), c.protocol.skin);
  const ck::RateFunction rates = [&system](const ck::State& s, ck::StateRates& r) { system(s, r); };
  const std::unique_ptr<ck::Integrator> integrator = ck::make_integrator("heun");
  ck::State x = c.state;
  integrator->step(x, c.protocol.dt, rates);  // warm-up: first list build and workspace sizing
  const std::uint64_t builds0 = system.verlet_list().n_builds();
  for (auto _ : st) {
    integrator->step(x, c.protocol.dt, rates);
    benchmark::DoNotOptimize(x.cell);
  }
  st.counters["steps/s"] = benchmark::Counter(static_cast<double>(st.iterations()), benchmark::Counter::kIsRate);
  st.counters["list_builds/step"] =
      static_cast<double>(system.verlet_list().n_builds() - builds0) / static_cast<double>(st.iterations());
  st.SetItemsProcessed(st.iterations() * st.range(0));
}

void BM_RateEvaluation(benchmark::State& st) {
  set_threads(st);
  const Case& c = get_case(st.range(0));
  ck::OverdampedSystem system(c.model, c.protocol.overdamped_params(), c.protocol.skin);
  ck::StateRates r;
  system(c.state, r);
  for (auto _ : st) {
    system(c.state, r);
    benchmark::DoNotOptimize(r.g_dot);
  }
  st.SetItemsProcessed(st.iterations() * st.range(0));
}

void BM_VerletListBuild(benchmark::State& st) {
  set_threads(st);
  const Case& c = get_case(st.range(0));
  ck::VerletList nl(c.model.interaction_range(), c.protocol.skin);
  for (auto _ : st) {
    nl.build(c.state.cell, c.state.s);
    benchmark::DoNotOptimize(nl.n_pairs());
  }
  st.SetItemsProcessed(st.iterations() * st.range(0));
}

// The integrator alone: Heun with rates copied from a precomputed evaluation (no contact work).
void BM_HeunArithmetic(benchmark::State& st) {
  set_threads(st);
  const Case& c = get_case(st.range(0));
  ck::OverdampedSystem system(c.model, c.protocol.overdamped_params(), c.protocol.skin);
  ck::StateRates fixed;
  system(c.state, fixed);
  const ck::RateFunction rates = [&fixed](const ck::State&, ck::StateRates& r) { r = fixed; };
  const std::unique_ptr<ck::Integrator> integrator = ck::make_integrator("heun");
  ck::State x = c.state;
  for (auto _ : st) {
    integrator->step(x, 1e-3 * c.protocol.dt, rates);
    benchmark::DoNotOptimize(x.cell);
  }
  st.SetItemsProcessed(st.iterations() * st.range(0));
}

// One stored frame: what OverdampedBackend and TrajectoryObserver do per frame (full evaluation with
// contacts and types, statistics, observables, H5MD append with flush).
class FrameCapture final : public ck::Observer {
 public:
  void on_frame(const ck::FrameSample& f) override { frame_ = f; }
  ck::Action on_progress(const ck::Progress&) override { return ck::Action::kCheckpointAndStop; }
  const ck::FrameSample& frame() const { return frame_; }

 private:
  ck::FrameSample frame_;
};

void BM_FrameEvaluation(benchmark::State& st) {
  set_threads(st);
  const Case& c = get_case(st.range(0));
  ck::OverdampedSystem system(c.model, c.protocol.overdamped_params(), c.protocol.skin);
  const ck::EvaluationOptions eo;
  system.evaluate(c.state, eo);
  for (auto _ : st) {
    const ck::Evaluation& ev = system.evaluate(c.state, eo);
    const ck::ContactStatistics cs = ck::contact_statistics(ev);
    benchmark::DoNotOptimize(cs.z_no_rattlers);
  }
  st.SetItemsProcessed(st.iterations() * st.range(0));
}

void BM_FrameWrite(benchmark::State& st) {
  set_threads(st);
  const Case& c = get_case(st.range(0));
  // Frame 0 of a real run, captured by an observer (the run stops at the first step).
  ck::CreepStart start;
  start.packing = c.state;
  start.model = c.model;
  FrameCapture cap;
  ck::Observer* const obs[] = {&cap};
  ck::OverdampedBackend backend;
  (void)backend.creep(c.protocol, start, obs);
  const fs::path out = fs::temp_directory_path() / ("bench_creep_" + std::to_string(::getpid()) + ".h5");
  cio::H5mdWriter w = cio::H5mdWriter::create(out, cio::creep_trajectory_layout(st.range(0)));
  for (auto _ : st) w.append(cap.frame().frame, cap.frame().observables);
  w.close();
  fs::remove(out);
  st.SetItemsProcessed(st.iterations() * st.range(0));
}

void args(benchmark::internal::Benchmark* b) {
  for (std::int64_t n : {512, 4096})
    for (std::int64_t t : {1, 2}) b->Args({n, t});
  b->ArgNames({"N", "threads"})->MeasureProcessCPUTime()->Unit(benchmark::kMillisecond);
}

}  // namespace

BENCHMARK(BM_CreepStep)->Apply(args);
BENCHMARK(BM_RateEvaluation)->Apply(args);
BENCHMARK(BM_VerletListBuild)->Apply(args);
BENCHMARK(BM_HeunArithmetic)->Apply(args);
BENCHMARK(BM_FrameEvaluation)->Apply(args);
BENCHMARK(BM_FrameWrite)->Apply(args);

BENCHMARK_MAIN();
