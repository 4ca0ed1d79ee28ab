// mean_d2 TRAJECTORY FRAME_A FRAME_B CUTOFF: the mean non-affine displacement D² [d_p²] between two frames
// of a stored trajectory (creepkit H5MD, any H5MD 1.1 file, LAMMPS text dump), over the grains whose
// affine fit is valid, with the neighbours within CUTOFF [d_p] at FRAME_A (creepkit/analysis/affine_fit.hpp).
#include <creepkit/analysis/affine_fit.hpp>
#include <creepkit/analysis/neighborhoods.hpp>
#include <creepkit/analysis/paired_frames.hpp>
#include <creepkit/io/trajectory_reader.hpp>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <string>

int main(int argc, char** argv) try {
  if (argc != 5) {
    std::fprintf(stderr, "usage: %s TRAJECTORY FRAME_A FRAME_B CUTOFF\n", argv[0]);
    return 2;
  }
  namespace ca = creepkit::analysis;
  const auto reader = creepkit::io::open_trajectory(argv[1]);
  const ca::PairedFrames frames = ca::pair_frames(reader->read_frame(std::stoll(argv[2])),
                                                  reader->read_frame(std::stoll(argv[3])));
  const ca::AffineFitResult fit = ca::fit_affine(ca::neighbors_within(frames, std::stod(argv[4])), frames);
  double sum = 0.0;
  for (std::size_t i = 0; i < fit.size(); ++i)
    if (fit.valid[i]) sum += fit.D2[i];
  const auto n_valid = static_cast<std::int64_t>(fit.size()) - fit.n_invalid;
  std::printf("mean_D2 %.17g valid %lld of %zu\n", sum / static_cast<double>(n_valid),
              static_cast<long long>(n_valid), fit.size());
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "%s: %s\n", argv[0], e.what());
  return 1;
}
