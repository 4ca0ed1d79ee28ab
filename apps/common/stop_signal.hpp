#pragma once
// SIGINT and SIGTERM as a request to checkpoint and stop (creepkit-creep, creepkit-jam): the handler only
// records the signal; the run's observer polls it after every step and asks for kCheckpointAndStop.
namespace creepkit::app {

/// The environment variable by which a parent (creepkit-study) names its pid to its children.
inline constexpr const char* kParentEnv = "CREEPKIT_STOP_WITH_PARENT";

/// Installs the handler for SIGINT and SIGTERM; where kParentEnv names this process's parent, also asks
/// for SIGTERM when that parent dies (prctl PR_SET_PDEATHSIG), so a killed study leaves no orphan writing.
void catch_stop_signals();

/// For a process about to exec a launcher (mpiexec) whose children do the work: where kParentEnv names
/// this process's parent, asks for SIGTERM when that parent dies (kept across exec; the launcher forwards
/// it to its children) and names this process in kParentEnv instead, the pid the launcher keeps and the
/// children's parent. So a killed study still stops every rank with a checkpoint.
void relay_stop_with_parent();

/// The last SIGINT/SIGTERM received, or 0.
int stop_signal();

}  // namespace creepkit::app

namespace creepkit::app {

/// Exit status of a run stopped by --stop-at-step: its checkpoint is written and --resume continues it
/// (0 is a finished run, 128 + s a run stopped by signal s).
inline constexpr int kExitStoppedAtStep = 3;

}  // namespace creepkit::app
