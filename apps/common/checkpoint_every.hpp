#pragma once
// --checkpoint-every: a wall-time ("10min", "90s") or step ("5000steps") interval, shared by the apps that
// checkpoint (creepkit-creep: creep steps; creepkit-jam: FIRE iterations).
#include <cstdint>
#include <string>

namespace creepkit::app {

struct CheckpointEvery {
  double seconds = 600.0;  ///< > 0: a checkpoint when this much wall time has passed since the last one
  std::int64_t steps = 0;  ///< > 0: a checkpoint every this many steps (then seconds = 0)
};

/// Parses "10min", "90s" or "5000steps" (positive numbers). Throws boost::program_options::error naming
/// the option and the value otherwise.
CheckpointEvery parse_checkpoint_every(const std::string& text);

}  // namespace creepkit::app
