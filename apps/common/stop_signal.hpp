#pragma once
// SIGINT and SIGTERM as a request to checkpoint and stop (creepkit-creep, creepkit-jam): the handler only
// records the signal; the run's observer polls it after every step and asks for kCheckpointAndStop.
namespace creepkit::app {

/// Installs the handler for SIGINT and SIGTERM.
void catch_stop_signals();

/// The last SIGINT/SIGTERM received, or 0.
int stop_signal();

}  // namespace creepkit::app

namespace creepkit::app {

/// Exit status of a run stopped by --stop-at-step: its checkpoint is written and --resume continues it
/// (0 is a finished run, 128 + s a run stopped by signal s).
inline constexpr int kExitStoppedAtStep = 3;

}  // namespace creepkit::app
