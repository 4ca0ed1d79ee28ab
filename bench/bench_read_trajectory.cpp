// Reading a stored trajectory: 1000 frames of 4096 grains (positions, quaternions, ids, image counters,
// symmetric-gauge cells), written once in setup to /tmp with the default options (shuffle + deflate 1).
// Reports frames/s and grains/s for a full sequential pass with creepkit's reader (memory O(N)).
// Second benchmark: the same with contacts (12 per grain → 24576 pairs per frame), 200 frames.
#include "creepkit/io/h5md_writer.hpp"
#include "creepkit/io/trajectory_reader.hpp"

#include <benchmark/benchmark.h>
#include <unistd.h>

#include <filesystem>
#include <random>

namespace ck = creepkit;

namespace {

std::filesystem::path make_trajectory(int frames, int n, bool contacts) {
  const auto path = std::filesystem::temp_directory_path() /
                    ("creepkit_bench_read_" + std::to_string(::getpid()) + (contacts ? "_c" : "") + ".h5md");
  if (std::filesystem::exists(path)) return path;
  std::mt19937_64 rng(20261213);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> g(0.0, 1.0);
  auto w = ck::io::H5mdWriter::create(path, {n, true, true, contacts, {}});
  const double L = std::cbrt(n / 0.6);
  ck::core::Frame f;
  f.id.resize(n);
  for (int i = 0; i < n; ++i) {
    f.id[i] = i + 1;
    f.position.emplace_back(L * u(rng), L * u(rng), L * u(rng));
    f.orientation.push_back(Eigen::Quaterniond(g(rng), g(rng), g(rng), g(rng)).normalized());
    f.image.emplace_back(0, 0, 0);
  }
  for (int k = 0; k < frames; ++k) {
    Eigen::Matrix3d m = Eigen::Matrix3d::Identity() * (L * L);
    m(0, 1) = m(1, 0) = 0.01 * L * L * std::sin(0.01 * k);
    f.cell = ck::core::Cell::from_metric(m);
    f.step = 100 * k;
    f.time = 0.1 * k;
    for (auto& r : f.position) r += 1e-4 * Eigen::Vector3d(g(rng), g(rng), g(rng));
    if (contacts) {
      std::vector<ck::core::Contact> cs;
      cs.reserve(6 * static_cast<std::size_t>(n));
      for (int i = 0; i < n; ++i)
        for (int c = 1; c <= 6; ++c) {
          const int j = (i + 37 * c) % n;
          cs.push_back({std::min(i, j), std::max(i, j), 1e-4, Eigen::Vector3d(1e-3, -2e-3, 5e-4)});
        }
      f.contacts = std::move(cs);
    }
    w.append(f);
  }
  w.close();
  return path;
}

void read_all(benchmark::State& st, int frames, bool contacts) {
  const int n = 4096;
  const auto path = make_trajectory(frames, n, contacts);
  for (auto _ : st) {
    auto r = ck::io::open_trajectory(path);
    double sum = 0;
    for (std::int64_t k = 0; k < r->n_frames(); ++k) {
      const ck::core::Frame f = r->read_frame(k);
      sum += f.position[k % n].x();
    }
    benchmark::DoNotOptimize(sum);
  }
  st.counters["frames/s"] = benchmark::Counter(static_cast<double>(st.iterations()) * frames, benchmark::Counter::kIsRate);
  st.counters["grains/s"] =
      benchmark::Counter(static_cast<double>(st.iterations()) * frames * n, benchmark::Counter::kIsRate);
  st.counters["MB"] = static_cast<double>(std::filesystem::file_size(path)) / 1e6;
}

void BM_ReadTrajectory1000x4096(benchmark::State& st) { read_all(st, 1000, false); }
void BM_ReadTrajectoryWithContacts200x4096(benchmark::State& st) { read_all(st, 200, true); }

}  // namespace

BENCHMARK(BM_ReadTrajectory1000x4096)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);
BENCHMARK(BM_ReadTrajectoryWithContacts200x4096)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  for (const char* suffix : {"", "_c"})
    std::filesystem::remove(std::filesystem::temp_directory_path() /
                            ("creepkit_bench_read_" + std::to_string(::getpid()) + suffix + ".h5md"));
  return 0;
}
