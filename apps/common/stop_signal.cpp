#include "stop_signal.hpp"

#include <sys/prctl.h>
#include <unistd.h>

#include <atomic>
#include <csignal>
#include <cstdlib>
#include <string>

namespace creepkit::app {
namespace {

std::atomic<int> g_stop_signal{0};
extern "C" void record_stop_signal(int sig) { g_stop_signal = sig; }

// A child of a parent that named itself in kParentEnv gets SIGTERM when that parent dies (SIGKILL
// included), so it checkpoints and stops instead of writing on as an orphan; a parent already gone by now
// counts as that SIGTERM.
void stop_with_parent() {
  const char* v = std::getenv(kParentEnv);
  if (v == nullptr || *v == '\0') return;
  char* end = nullptr;
  const long parent = std::strtol(v, &end, 10);
  if (end == v || *end != '\0' || parent <= 1) return;
  ::prctl(PR_SET_PDEATHSIG, SIGTERM);
  if (::getppid() != static_cast<pid_t>(parent)) g_stop_signal = SIGTERM;
}

}  // namespace

void relay_stop_with_parent() {
  const char* v = std::getenv(kParentEnv);
  if (v == nullptr || *v == '\0') return;
  ::prctl(PR_SET_PDEATHSIG, SIGTERM);
  ::setenv(kParentEnv, std::to_string(::getpid()).c_str(), 1);
}

void catch_stop_signals() {
  std::signal(SIGINT, record_stop_signal);
  std::signal(SIGTERM, record_stop_signal);
  stop_with_parent();
}

int stop_signal() { return g_stop_signal.load(); }

}  // namespace creepkit::app
