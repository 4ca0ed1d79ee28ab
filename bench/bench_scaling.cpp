// Thread scaling of a whole creep step (docs/benchmarks.md, "Threads"): the jammed N = 4096 packing and
// its 2×2×2 and 4×4×4 replicas (N = 32768, 262144; replicated_packing.hpp), Heun and RKC2 steps of the
// overdamped dynamics (docs/model.md §5) and one rate evaluation, on 1 and 2 threads, in WALL time
// (UseRealTime: the figure of merit for threads). Counters: grain-steps/s (items), list builds per step,
// memory per grain (the bytes held by the State, the Evaluation and the VerletList, by capacity) and the
// process's peak resident set (VmHWM; run one N per process to difference two sizes). BM_StreamTriad is
// the memory-bandwidth control: a = b + s c over 3 × 64 MB, no contact work.
// N = 4096 runs twice: in the file's numbering (morton:0) and renumbered along the Morton curve (morton:1).
// Run: bench-bench_scaling --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
//      [--benchmark_filter=BM_Step/N:4096/] ; arguments are N, threads, (steps) the integrator
//      (0 Heun, 1 RKC2 with 4 stages) and the numbering.
#include "replicated_packing.hpp"

#include "creepkit/core/dynamics/builtin_backend.hpp"
#include "creepkit/core/dynamics/integrator_factory.hpp"

#include <benchmark/benchmark.h>
#include <omp.h>

#include <fstream>
#include <map>
#include <memory>
#include <string>
#include <utility>

namespace ck = creepkit::core;

namespace {

constexpr const char* kIntegrators[] = {"heun", "rkc2:4"};

struct Case {
  ck::State state;
  ck::ContactModel model;
  ck::CreepProtocol protocol;
};

// N = 4096 k³; `morton` matters for N = 4096 only (the replicas are always renumbered).
const Case& get_case(std::int64_t n, bool morton) {
  static std::map<std::pair<std::int64_t, bool>, Case> cache;
  auto it = cache.find({n, morton});
  if (it != cache.end()) return it->second;
  const int k = n == 4096 ? 1 : n == 32768 ? 2 : 4;
  creepkit::io::Packing p = creepkit::bench::replicated_jammed_packing(k, morton);
  Case c{std::move(p.state), std::move(p.model), {}};
  c.protocol.pressure = p.pressure;
  c.protocol.sigma_ext = 1e-2 * p.pressure;
  c.protocol.duration = 1e9;
  c.protocol.skin = p.parameters.contains("skin") ? p.parameters["skin"].get<double>() : ck::kDefaultSkin;
  c.protocol = ck::resolve_creep_protocol(c.protocol, c.model, c.state.cell);
  return cache.emplace(std::make_pair(n, morton), std::move(c)).first->second;
}

template <class T>
double bytes(const std::vector<T>& v) {
  return static_cast<double>(v.capacity() * sizeof(T));
}

double state_bytes(const ck::State& x) {
  return bytes(x.s) + bytes(x.s_unwrapped) + bytes(x.q) + bytes(x.species);
}

double evaluation_bytes(const ck::Evaluation& e) {
  return bytes(e.force) + bytes(e.lattice_force) + bytes(e.moment) + bytes(e.contact_count) +
         bytes(e.grain_flags) + bytes(e.contacts);
}

double list_bytes(const ck::VerletList& nl) {
  const double s0 = static_cast<double>(nl.size()) * sizeof(Eigen::Vector3d);  // build positions (private)
  return bytes(nl.full_offsets()) + bytes(nl.full_indices()) + bytes(nl.full_to_half()) + bytes(nl.half_offsets()) +
         bytes(nl.half_i()) + bytes(nl.half_j()) + s0;
}

// The process's peak resident set [MB] (VmHWM of /proc/self/status; 0 where there is none).
double vm_hwm_mb() {
  std::ifstream in("/proc/self/status");
  std::string key;
  while (in >> key) {
    if (key == "VmHWM:") {
      double kb = 0.0;
      in >> kb;
      return kb / 1024.0;
    }
    in.ignore(4096, '\n');
  }
  return 0.0;
}

void memory_counters(benchmark::State& st, const ck::State& x, const ck::OverdampedSystem& system) {
  const double n = static_cast<double>(x.size());
  st.counters["state+eval+list_B/grain"] =
      (state_bytes(x) + evaluation_bytes(system.last()) + list_bytes(system.verlet_list())) / n;
  st.counters["VmHWM_MB"] = vm_hwm_mb();
}

void BM_Step(benchmark::State& st) {
  omp_set_num_threads(static_cast<int>(st.range(1)));
  const Case& c = get_case(st.range(0), st.range(3) != 0);
  ck::OverdampedSystem system(c.model, c.protocol.overdamped_params(), c.protocol.skin);
  const ck::RateFunction rates = [&system](const ck::State& s, ck::StateRates& r) { system(s, r); };
  const std::unique_ptr<ck::Integrator> integrator = ck::make_integrator(kIntegrators[st.range(2)]);
  ck::State x = c.state;
  integrator->step(x, c.protocol.dt, rates);  // warm-up: first list build and workspace sizing
  const std::uint64_t builds0 = system.verlet_list().n_builds();
  for (auto _ : st) {
    integrator->step(x, c.protocol.dt, rates);
    benchmark::DoNotOptimize(x.cell);
  }
  st.counters["list_builds/step"] =
      static_cast<double>(system.verlet_list().n_builds() - builds0) / static_cast<double>(st.iterations());
  st.SetItemsProcessed(st.iterations() * st.range(0));
  st.SetLabel(kIntegrators[st.range(2)]);
  memory_counters(st, x, system);
}

void BM_RateEvaluation(benchmark::State& st) {
  omp_set_num_threads(static_cast<int>(st.range(1)));
  const Case& c = get_case(st.range(0), st.range(2) != 0);
  ck::OverdampedSystem system(c.model, c.protocol.overdamped_params(), c.protocol.skin);
  ck::StateRates r;
  system(c.state, r);
  for (auto _ : st) {
    system(c.state, r);
    benchmark::DoNotOptimize(r.g_dot);
  }
  st.SetItemsProcessed(st.iterations() * st.range(0));
  memory_counters(st, c.state, system);
}

void BM_StreamTriad(benchmark::State& st) {
  omp_set_num_threads(static_cast<int>(st.range(0)));
  const std::int64_t n = std::int64_t{8} << 20;  // 8 Mi doubles = 64 MB per array
  const std::size_t un = static_cast<std::size_t>(n);
  std::vector<double> a(un), b(un, 1.0), c(un, 2.0);
  for (auto _ : st) {
#pragma omp parallel for schedule(static)
    for (std::int64_t i = 0; i < n; ++i) {
      const std::size_t k = static_cast<std::size_t>(i);
      a[k] = b[k] + 0.5 * c[k];
    }
    benchmark::DoNotOptimize(a.data());
  }
  st.SetBytesProcessed(st.iterations() * n * 3 * static_cast<std::int64_t>(sizeof(double)));
}

// (N, morton): the file's numbering and the Morton one at N = 4096, then the renumbered replicas.
constexpr std::pair<std::int64_t, std::int64_t> kInputs[] = {{4096, 0}, {4096, 1}, {32768, 1}, {262144, 1}};

void step_args(benchmark::internal::Benchmark* b) {
  for (const auto& [n, morton] : kInputs)
    for (std::int64_t integ : {0, 1})
      for (std::int64_t t : {1, 2}) b->Args({n, t, integ, morton});
  b->ArgNames({"N", "threads", "integrator", "morton"})->UseRealTime()->Unit(benchmark::kMillisecond);
}

void eval_args(benchmark::internal::Benchmark* b) {
  for (const auto& [n, morton] : kInputs)
    for (std::int64_t t : {1, 2}) b->Args({n, t, morton});
  b->ArgNames({"N", "threads", "morton"})->UseRealTime()->Unit(benchmark::kMillisecond);
}

}  // namespace

BENCHMARK(BM_Step)->Apply(step_args);
BENCHMARK(BM_RateEvaluation)->Apply(eval_args);
BENCHMARK(BM_StreamTriad)->Arg(1)->Arg(2)->ArgName("threads")->UseRealTime()->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
