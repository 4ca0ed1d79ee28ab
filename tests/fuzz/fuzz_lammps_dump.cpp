// Fuzz target: the LAMMPS text dump reader (open_trajectory, format lammps): indexing, every frame's
// atom lines (at most kFrames), the unwrapping of wrapped positions without image counters.
#include "fuzz_support.hpp"

#include "creepkit/io/trajectory_reader.hpp"

#include <algorithm>
#include <stdexcept>

namespace {
constexpr std::int64_t kFrames = 8;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static creepkit::fuzz::InputFile file("dump.lammpstrj");
  const auto& path = file.write(data, size);
  try {
    auto reader = creepkit::io::open_trajectory(path, creepkit::io::TrajectoryFormat::kLammps);
    for (std::int64_t k = 0; k < std::min(reader->n_frames(), kFrames); ++k) {
      const creepkit::core::Frame f = reader->read_frame(k);
      if (f.position.size() != static_cast<std::size_t>(reader->n_grains()))
        creepkit::fuzz::contract_broken("frame size differs from n_grains", "");
    }
    for (const auto& w : reader->warnings()) creepkit::fuzz::check_message(std::runtime_error(w));
  } catch (const std::exception& e) {
    creepkit::fuzz::check_message(e);
  }
  return 0;
}
