// Fuzz target: the parsers of option values. The first byte picks the parser, the rest is the text:
//   0 parse_number_list (the second byte: the expected count, 0..3), 1 parse_checkpoint_every,
//   2 make_integrator, 3 parse_dissipation_mode, 4 parse_trajectory_format, 5 parse_finite_number.
// Besides the message contract: what they accept is what they promise (finite numbers, positive
// intervals).
#include "fuzz_support.hpp"

#include "checkpoint_every.hpp"
#include "parse_numbers.hpp"

#include "creepkit/core/dynamics/integrator_factory.hpp"
#include "creepkit/core/dynamics/overdamped.hpp"
#include "creepkit/io/trajectory_reader.hpp"

#include <cmath>
#include <string>

namespace {

void number_list(const std::string& text, std::size_t expected) {
  const std::vector<double> v = creepkit::app::parse_number_list(text, "--option", expected);
  if (expected && v.size() != expected) creepkit::fuzz::contract_broken("wrong count accepted", text);
  for (double x : v)
    if (!std::isfinite(x)) creepkit::fuzz::contract_broken("non-finite number accepted", text);
}

void checkpoint_every(const std::string& text) {
  const creepkit::app::CheckpointEvery c = creepkit::app::parse_checkpoint_every(text);
  const bool steps = c.steps > 0 && c.seconds == 0.0;
  const bool seconds = c.steps == 0 && c.seconds > 0.0 && std::isfinite(c.seconds);
  if (!steps && !seconds) creepkit::fuzz::contract_broken("an interval that is neither steps nor seconds", text);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 2) return 0;
  const std::string text(reinterpret_cast<const char*>(data) + 2, size - 2);
  try {
    switch (data[0] % 6) {
      case 0: number_list(text, data[1] % 4); break;
      case 1: checkpoint_every(text); break;
      case 2: (void)creepkit::core::make_integrator(text); break;
      case 3: (void)creepkit::core::parse_dissipation_mode(text); break;
      case 4: (void)creepkit::io::parse_trajectory_format(text); break;
      default: {
        const auto v = creepkit::app::parse_finite_number(text);
        if (v && !std::isfinite(*v)) creepkit::fuzz::contract_broken("non-finite number accepted", text);
      }
    }
  } catch (const std::exception& e) {
    creepkit::fuzz::check_message(e);
  }
  return 0;
}
