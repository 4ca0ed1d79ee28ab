// Per-grain Falk–Langer fit + D² + strain (docs/model.md §7.2) for N = 4096 and N = 10⁶ grains with ~12
// neighbours each (cutoff neighbours of random points at the number density of a packing, ρ = 0.7 d_p⁻³),
// grains sorted along a Morton (Z-order) curve of their lattice coordinates, as a sorted packing file
// would be. Reports grains per second. Setup (points, neighbour list) outside the timed loop; fixed seeds.
#include "creepkit/analysis/affine_fit.hpp"
#include "creepkit/analysis/neighborhoods.hpp"
#include "creepkit/core/cell.hpp"

#include <benchmark/benchmark.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <memory>
#include <numeric>
#include <random>
#include <vector>

namespace {

using creepkit::analysis::AffineFitResult;
using creepkit::analysis::Neighborhoods;
using creepkit::core::Cell;

std::uint64_t spread_bits(std::uint64_t x) {  // 21 bits → every third bit
  x &= 0x1fffff;
  x = (x | x << 32) & 0x1f00000000ffffULL;
  x = (x | x << 16) & 0x1f0000ff0000ffULL;
  x = (x | x << 8) & 0x100f00f00f00f00fULL;
  x = (x | x << 4) & 0x10c30c30c30c30c3ULL;
  x = (x | x << 2) & 0x1249249249249249ULL;
  return x;
}

struct System {
  Cell ca, cb;
  std::vector<Eigen::Vector3d> sa, sb;
  Neighborhoods nl;
};

const System& system_of(std::size_t n) {
  static std::map<std::size_t, std::unique_ptr<System>> cache;  // benchmark fixture cache (setup once)
  auto& slot = cache[n];
  if (slot) return *slot;
  slot = std::make_unique<System>();
  System& s = *slot;
  const double L = std::cbrt(static_cast<double>(n) / 0.7);
  s.ca = Cell::from_h(L * Eigen::Matrix3d::Identity());
  Eigen::Matrix3d A = Eigen::Matrix3d::Identity();
  A(0, 0) = 1.0 - 1e-4;
  A(1, 1) = A(2, 2) = 1.0 + 4e-5;
  s.cb = Cell::from_h(A * s.ca.h());
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> nd(0.0, 1e-5);
  std::vector<Eigen::Vector3d> pts(n);
  for (auto& p : pts) p = Eigen::Vector3d(u(rng), u(rng), u(rng));
  std::vector<std::uint64_t> code(n);
  for (std::size_t i = 0; i < n; ++i) {
    std::uint64_t c = 0;
    for (int k = 0; k < 3; ++k) c |= spread_bits(static_cast<std::uint64_t>(pts[i](k) * (1 << 20))) << k;
    code[i] = c;
  }
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return code[a] < code[b]; });
  for (std::size_t k = 0; k < n; ++k) {
    s.sa.push_back(pts[order[k]]);
    s.sb.push_back(pts[order[k]] + s.cb.h_inv() * Eigen::Vector3d(nd(rng), nd(rng), nd(rng)));
  }
  s.nl = creepkit::analysis::neighbors_within(s.ca, s.sa, 1.6);
  return s;
}

void BM_AffineFit(benchmark::State& st) {
  const System& s = system_of(static_cast<std::size_t>(st.range(0)));
  const int threads = static_cast<int>(st.range(1));
  creepkit::analysis::AffineFitOptions opt;
  opt.store_tensors = st.range(2) != 0;
  const int saved = omp_get_max_threads();
  omp_set_num_threads(threads);
  creepkit::analysis::AffineFitter fitter(opt);  // buffers reused across frame pairs, as the analyzer does
  fitter.fit(s.nl, s.ca, s.sa, s.cb, s.sb);
  for (auto _ : st) {
    const AffineFitResult& r = fitter.fit(s.nl, s.ca, s.sa, s.cb, s.sb);
    benchmark::DoNotOptimize(r.D2.data());
  }
  omp_set_num_threads(saved);
  st.counters["neighbors_per_grain"] = static_cast<double>(s.nl.index.size()) / static_cast<double>(s.sa.size());
  st.SetItemsProcessed(st.iterations() * st.range(0));
}

// One fit_affine() call, its result arrays allocated afresh each time: the C++ side of the Python binding's
// creepkit.affine_fit, which must hand a new result to Python (bench/python_affine_fit.py compares the two).
void BM_FitAffineOnce(benchmark::State& st) {
  const System& s = system_of(static_cast<std::size_t>(st.range(0)));
  const int saved = omp_get_max_threads();
  omp_set_num_threads(static_cast<int>(st.range(1)));
  for (auto _ : st) {
    const AffineFitResult r = creepkit::analysis::fit_affine(s.nl, s.ca, s.sa, s.cb, s.sb);
    benchmark::DoNotOptimize(r.D2.data());
  }
  omp_set_num_threads(saved);
  st.SetItemsProcessed(st.iterations() * st.range(0));
}

}  // namespace

// Args: N, threads, store_tensors.
BENCHMARK(BM_AffineFit)
    ->Args({4096, 1, 1})->Args({4096, 2, 1})->Args({4096, 1, 0})
    ->Args({1000000, 1, 1})->Args({1000000, 2, 1})->Args({1000000, 1, 0})->Args({1000000, 2, 0})
    ->Unit(benchmark::kMillisecond)->UseRealTime();
// Args: N, threads.
BENCHMARK(BM_FitAffineOnce)->Args({1000000, 1})->Args({1000000, 2})->Unit(benchmark::kMillisecond)->UseRealTime();

BENCHMARK_MAIN();
