// Fuzz target: the H5MD trajectory reader (creepkit files and foreign H5MD): the layout checks at open,
// /parameters, and every frame (at most kFrames) with its contacts.
#include "fuzz_support.hpp"

#include "creepkit/io/trajectory_reader.hpp"

#include <algorithm>
#include <stdexcept>

namespace {
constexpr std::int64_t kFrames = 4;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  creepkit::fuzz::quiet_hdf5();
  static creepkit::fuzz::InputFile file("trajectory.h5");
  const auto& path = file.write(data, size);
  try {
    auto reader = creepkit::io::open_trajectory(path, creepkit::io::TrajectoryFormat::kH5md);
    (void)reader->parameters();
    for (std::int64_t k = 0; k < std::min(reader->n_frames(), kFrames); ++k) {
      const creepkit::core::Frame f = reader->read_frame(k);
      if (f.position.size() != static_cast<std::size_t>(reader->n_grains()))
        creepkit::fuzz::contract_broken("frame size differs from n_grains", "");
    }
    for (const auto& w : reader->warnings()) creepkit::fuzz::check_message(std::runtime_error(w));
  } catch (const std::exception& e) {
    creepkit::fuzz::check_message(e);
  }
  creepkit::fuzz::no_open_hdf5_objects();
  return 0;
}
