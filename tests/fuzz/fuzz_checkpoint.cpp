// Fuzz target: checkpoints (read_checkpoint), what --resume reads.
#include "fuzz_support.hpp"

#include "creepkit/io/checkpoint.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  creepkit::fuzz::quiet_hdf5();
  static creepkit::fuzz::InputFile file("checkpoint.h5");
  const auto& path = file.write(data, size);
  try {
    const creepkit::io::Checkpoint ck = creepkit::io::read_checkpoint(path);
    if (ck.state.s.size() != ck.state.q.size()) creepkit::fuzz::contract_broken("checkpoint with s and q of different sizes", "");
  } catch (const std::exception& e) {
    creepkit::fuzz::check_message(e);
  }
  creepkit::fuzz::no_open_hdf5_objects();
  return 0;
}
