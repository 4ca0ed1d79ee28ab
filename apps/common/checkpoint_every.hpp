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

/// Parses "10min", "90s" or "5000steps" (positive finite numbers; a step count a whole number up to 9e18).
/// Throws boost::program_options::error naming the option and the value (quoted with core::excerpt) otherwise.
CheckpointEvery parse_checkpoint_every(const std::string& text);

/// True when a checkpoint is due after `steps` steps and `seconds` of wall time since the last one.
inline bool checkpoint_due(const CheckpointEvery& every, std::int64_t steps, double seconds) {
  return (every.steps > 0 && steps >= every.steps) || (every.seconds > 0 && seconds >= every.seconds);
}

}  // namespace creepkit::app
