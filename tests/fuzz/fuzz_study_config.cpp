// Fuzz target: the creepkit-study INI file (parse_study_config: Boost's ini_parser, then every key's
// validation and the cross-key rules).
#include "fuzz_support.hpp"

#include "study_config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static creepkit::fuzz::InputFile file("study.ini");
  const auto& path = file.write(data, size);
  try {
    const creepkit::study::StudyConfig cfg = creepkit::study::parse_study_config(path);
    if (cfg.groups.empty()) creepkit::fuzz::contract_broken("a study without groups was accepted", "");
  } catch (const std::exception& e) {
    creepkit::fuzz::check_message(e);
  }
  return 0;
}
