// Whole-configuration force/moment/stress evaluation and neighbour-list build on dense random packings of
// octahedra. Packings: make_random_packing (φ = 0.55, relaxed, seed 42) for N = 512 and 4096;
// N = 32768 is the N = 4096 packing tiled 2×2×2 (identical local structure, for the linear-scaling check).
// Counters: grains per second (items), contacts per grain (2 N_c / N), candidate pairs per grain.
// Run: bench-forces --benchmark_filter=... ; threads are the second argument.
#include "creepkit/core/contact/evaluate.hpp"
#include "creepkit/core/verlet_list.hpp"
#include "creepkit/core/random_packing.hpp"

#include <benchmark/benchmark.h>
#include <omp.h>

#include <cmath>
#include <map>
#include <memory>
#include <vector>

namespace ck = creepkit::core;

namespace {

const ck::ContactModel& model() {
  static const ck::ContactModel m = ck::ContactModel::octahedra();
  return m;
}

struct Packing {
  ck::State state;
  std::unique_ptr<ck::VerletList> nl;
};

const Packing& packing(std::int64_t n) {
  static std::map<std::int64_t, Packing> cache;
  auto it = cache.find(n);
  if (it != cache.end()) return it->second;
  Packing p;
  if (n == 32768) {
    p.state = ck::replicate_packing(packing(4096).state, 2);
  } else {
    ck::RandomPackingParams rp;
    rp.n = n;
    rp.seed = 42;
    p.state = ck::make_random_packing(rp, model());
  }
  p.nl = std::make_unique<ck::VerletList>(model().interaction_range(), ck::kDefaultSkin);
  p.nl->build(p.state.cell, p.state.s);
  return cache.emplace(n, std::move(p)).first->second;
}

struct ThreadScope {
  int saved;
  explicit ThreadScope(int t) : saved(omp_get_max_threads()) { omp_set_num_threads(t); }
  ~ThreadScope() { omp_set_num_threads(saved); }
};

void set_counters(benchmark::State& st, const Packing& p, const ck::Evaluation& ev) {
  const double n = static_cast<double>(p.state.size());
  st.SetItemsProcessed(st.iterations() * static_cast<std::int64_t>(p.state.size()));
  st.counters["contacts_per_grain"] = ev.contacts_per_grain();
  st.counters["pairs_per_grain"] = static_cast<double>(p.nl->n_pairs()) / n;
  st.counters["threads"] = static_cast<double>(omp_get_max_threads());
}

// Default evaluation: forces, lattice forces, moments, energy, stresses, contact list with types.
void BM_EvaluateConfiguration(benchmark::State& st) {
  const Packing& p = packing(st.range(0));
  const ThreadScope threads(static_cast<int>(st.range(1)));
  ck::Evaluation ev;
  ck::EvaluationWorkspace ws;
  ck::evaluate_configuration(p.state, model(), *p.nl, ev, ws);  // warm-up: sizes the workspace
  for (auto _ : st) {
    ck::evaluate_configuration(p.state, model(), *p.nl, ev, ws);
    benchmark::DoNotOptimize(ev.energy);
  }
  set_counters(st, p, ev);
}

// What a dynamics step needs: no labels, no contact list, no staleness check.
void BM_EvaluateConfigurationLean(benchmark::State& st) {
  const Packing& p = packing(st.range(0));
  const ThreadScope threads(static_cast<int>(st.range(1)));
  ck::EvaluationOptions opt;
  opt.classify_contacts = false;
  opt.collect_contacts = false;
  opt.check_neighbor_list = false;
  ck::Evaluation ev;
  ck::EvaluationWorkspace ws;
  ck::evaluate_configuration(p.state, model(), *p.nl, ev, ws, opt);
  for (auto _ : st) {
    ck::evaluate_configuration(p.state, model(), *p.nl, ev, ws, opt);
    benchmark::DoNotOptimize(ev.energy);
  }
  set_counters(st, p, ev);
}

// The alternative scheme, for comparison: full list, every pair evaluated twice (once per grain), each
// grain summing its own F_i, M_i directly. Forces only (no stress), same per-grain geometry.
void BM_FullListTwice(benchmark::State& st) {
  const Packing& p = packing(st.range(0));
  const ThreadScope threads(static_cast<int>(st.range(1)));
  const std::int64_t n = static_cast<std::int64_t>(p.state.size());
  std::vector<ck::GrainGeometry> geo(static_cast<std::size_t>(n));
  std::vector<Eigen::Vector3d> F(static_cast<std::size_t>(n)), M(static_cast<std::size_t>(n));
  const Eigen::Matrix3d h = p.state.cell.h();
  for (auto _ : st) {
#pragma omp parallel for schedule(static)
    for (std::int64_t i = 0; i < n; ++i)
      geo[static_cast<std::size_t>(i)] = ck::make_grain_geometry(model().shapes[0], p.state.q[static_cast<std::size_t>(i)]);
#pragma omp parallel for schedule(dynamic, 32)
    for (std::int64_t i = 0; i < n; ++i) {
      Eigen::Vector3d f = Eigen::Vector3d::Zero(), m = Eigen::Vector3d::Zero();
      const std::size_t ui = static_cast<std::size_t>(i);
      for (const std::int32_t j : p.nl->neighbors(i)) {
        const std::size_t uj = static_cast<std::size_t>(j);
        Eigen::Vector3d ds = p.state.s[uj] - p.state.s[ui];
        for (int k = 0; k < 3; ++k) ds(k) -= std::round(ds(k));
        const Eigen::Vector3d d = h * ds;
        const double rs = geo[ui].circumradius + geo[uj].circumradius;
        if (!(d.squaredNorm() < rs * rs)) continue;
        const ck::PairResult r = ck::evaluate_pair(geo[ui], geo[uj], d, model().law, false);
        f += r.force_i;
        m += r.moment_i;
      }
      F[ui] = f;
      M[ui] = m;
    }
    benchmark::DoNotOptimize(F.data());
  }
  st.SetItemsProcessed(st.iterations() * n);
}

void BM_VerletListBuild(benchmark::State& st) {
  const Packing& p = packing(st.range(0));
  const ThreadScope threads(static_cast<int>(st.range(1)));
  ck::VerletList nl(model().interaction_range(), ck::kDefaultSkin);
  for (auto _ : st) {
    nl.build(p.state.cell, p.state.s);
    benchmark::DoNotOptimize(nl.n_pairs());
  }
  st.SetItemsProcessed(st.iterations() * static_cast<std::int64_t>(p.state.size()));
  st.counters["pairs_per_grain"] = static_cast<double>(nl.n_pairs()) / static_cast<double>(p.state.size());
}

void BM_RebuildCheck(benchmark::State& st) {
  const Packing& p = packing(st.range(0));
  const ThreadScope threads(static_cast<int>(st.range(1)));
  for (auto _ : st) benchmark::DoNotOptimize(p.nl->needs_rebuild(p.state.cell, p.state.s));
  st.SetItemsProcessed(st.iterations() * static_cast<std::int64_t>(p.state.size()));
}

void sizes(benchmark::internal::Benchmark* b) {
  for (std::int64_t n : {512, 4096, 32768})
    for (std::int64_t t : {1, 2}) b->Args({n, t});
  b->ArgNames({"N", "threads"})->Unit(benchmark::kMillisecond)->UseRealTime();
}

}  // namespace

BENCHMARK(BM_EvaluateConfiguration)->Apply(sizes);
BENCHMARK(BM_EvaluateConfigurationLean)->Apply(sizes);
BENCHMARK(BM_FullListTwice)->Apply(sizes);
BENCHMARK(BM_VerletListBuild)->Apply(sizes);
BENCHMARK(BM_RebuildCheck)->Apply(sizes);

BENCHMARK_MAIN();
