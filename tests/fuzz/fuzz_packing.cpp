// Fuzz target: packing files (read_packing: the model from /parameters, the last frame as a State),
// what creepkit-creep and creepkit-jam read first.
#include "fuzz_support.hpp"

#include "creepkit/io/packing_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  creepkit::fuzz::quiet_hdf5();
  static creepkit::fuzz::InputFile file("packing.h5");
  const auto& path = file.write(data, size);
  try {
    const creepkit::io::Packing p = creepkit::io::read_packing(path);
    if (p.state.size() == 0) creepkit::fuzz::contract_broken("a packing without grains was accepted", "");
  } catch (const std::exception& e) {
    creepkit::fuzz::check_message(e);
  }
  creepkit::fuzz::no_open_hdf5_objects();
  return 0;
}
