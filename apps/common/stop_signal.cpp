#include "stop_signal.hpp"

#include <atomic>
#include <csignal>

namespace creepkit::app {
namespace {

std::atomic<int> g_stop_signal{0};
extern "C" void record_stop_signal(int sig) { g_stop_signal = sig; }

}  // namespace

void catch_stop_signals() {
  std::signal(SIGINT, record_stop_signal);
  std::signal(SIGTERM, record_stop_signal);
}

int stop_signal() { return g_stop_signal.load(); }

}  // namespace creepkit::app
