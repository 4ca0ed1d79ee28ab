// Helper for the python-driven io checks (tests/python/*.py). Not a user tool.
//   io_tool sample OUT.h5md OUT.txt   write a 5-frame, 7-grain trajectory in the symmetric gauge and the
//                                     simulation-frame h and positions as text (%.17g) for independent checks
//   io_tool slow OUT.h5md N_FRAMES MS write frames of 64 grains every MS milliseconds, printing
//                                     "flushed <frames>" after each append (append flushes)
//   io_tool dump FILE                 print what creepkit's reader returns: "frames F complete C" then per
//                                     frame "frame k step S" and one line of %.17g positions per grain
#include "creepkit/io/h5md_writer.hpp"
#include "creepkit/io/trajectory_reader.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>

namespace ck = creepkit;

namespace {

int sample(const char* h5, const char* txt) {
  const int n = 7;
  auto w = ck::io::H5mdWriter::create(h5, {n, true, false, false, {{"pressure", "Y", false}}},
                                      {{"pressure", 1e-4}}, {"io_tool", "io_tool sample", 1});
  std::FILE* out = std::fopen(txt, "w");
  if (!out) return 1;
  for (int k = 0; k < 5; ++k) {
    Eigen::Matrix3d g;
    g << 36 + k, 2.5 + 0.3 * k, -1.2, 2.5 + 0.3 * k, 30 - 0.5 * k, 0.8 * k, -1.2, 0.8 * k, 42;
    ck::core::Frame f;
    f.step = 1000 * k;
    f.time = 0.25 * k;
    f.cell = ck::core::Cell::from_metric(g);
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector3d s(std::fmod(0.137 * i + 0.011 * k, 1.0), std::fmod(0.291 * i + 0.5, 1.0),
                              std::fmod(0.713 * i + 0.003 * k * k, 1.0));
      f.position.push_back(f.cell.to_cartesian(s));
      f.orientation.push_back(Eigen::Quaterniond(0.9, 0.3, -0.2, 0.25 + 0.01 * i).normalized());
      f.id.push_back(i + 1);
    }
    w.append(f, {{"pressure", 1e-4 * (1 + k)}});
    std::fprintf(out, "frame %d %lld %.17g\n", k, static_cast<long long>(f.step), f.time);
    const Eigen::Matrix3d& h = f.cell.h();
    std::fprintf(out, "h");
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) std::fprintf(out, " %.17g", h(r, c));
    std::fprintf(out, "\n");
    for (const auto& r : f.position) std::fprintf(out, "r %.17g %.17g %.17g\n", r.x(), r.y(), r.z());
  }
  w.close();
  return std::fclose(out) == 0 ? 0 : 1;
}

int slow(const char* h5, int frames, int ms) {
  const int n = 64;
  auto w = ck::io::H5mdWriter::create(h5, {n, false, false, false, {}});
  for (int k = 0; k < frames; ++k) {
    ck::core::Frame f;
    f.step = k;
    f.time = 0.5 * k;
    f.cell = ck::core::Cell::from_lammps(10, 11, 12, 0.5, 0.25, -0.75);  // triangular: stored as is
    for (int i = 0; i < n; ++i) {
      f.position.emplace_back(0.125 * i + 0.001 * k, 0.0625 * i, 10.0 - 0.0078125 * i - 0.002 * k);
      f.id.push_back(i);
    }
    w.append(f);
    std::printf("flushed %d\n", k + 1);
    std::fflush(stdout);
    std::this_thread::sleep_for(std::chrono::milliseconds(ms));
  }
  w.close();
  return 0;
}

int dump(const char* file) {
  auto r = ck::io::open_trajectory(file);
  const auto c = r->complete();
  std::printf("frames %lld complete %d\n", static_cast<long long>(r->n_frames()), c ? int(*c) : -1);
  for (std::int64_t k = 0; k < r->n_frames(); ++k) {
    const auto f = r->read_frame(k);
    std::printf("frame %lld step %lld\n", static_cast<long long>(k), static_cast<long long>(f.step));
    for (const auto& x : f.position) std::printf("%.17g %.17g %.17g\n", x.x(), x.y(), x.z());
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const std::string cmd = argc > 1 ? argv[1] : "";
    if (cmd == "sample" && argc == 4) return sample(argv[2], argv[3]);
    if (cmd == "slow" && argc == 5) return slow(argv[2], std::atoi(argv[3]), std::atoi(argv[4]));
    if (cmd == "dump" && argc == 3) return dump(argv[2]);
    std::fprintf(stderr, "usage: io_tool sample OUT.h5md OUT.txt | slow OUT.h5md N MS | dump FILE\n");
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "io_tool: error: %s\n", e.what());
    return 1;
  }
}
