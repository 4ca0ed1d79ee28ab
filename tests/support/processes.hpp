#pragma once
// Child processes for the command-line tests: start a program, wait for it, and interrupt a run once its
// checkpoint file exists (the SIGKILL/SIGTERM resume tests of creepkit-creep and creepkit-jam).
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

namespace creepkit::test {

/// Starts args[0] (a path) with the arguments; -1 if it cannot be started.
inline pid_t spawn(std::vector<std::string> args) {
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  if (posix_spawn(&pid, argv[0], nullptr, nullptr, argv.data(), environ) != 0) return -1;
  return pid;
}

/// The exit status of a finished child: its exit code, or 128 + the signal that ended it.
inline int wait_status(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

/// Runs the program to its end; returns wait_status.
inline int run(std::vector<std::string> args) {
  const pid_t pid = spawn(std::move(args));
  return pid > 0 ? wait_status(pid) : -1;
}

/// Starts a run, waits (up to 120 s, polling every `poll`) until `ckpt` exists, waits `settle` more, sends
/// `sig` and returns wait_status (-1 if the program could not be started). `ckpt` is removed first.
inline int interrupt(std::vector<std::string> args, const std::filesystem::path& ckpt, int sig,
                     std::chrono::milliseconds poll, std::chrono::milliseconds settle) {
  std::filesystem::remove(ckpt);
  const pid_t pid = spawn(std::move(args));
  if (pid <= 0) return -1;
  const auto t0 = std::chrono::steady_clock::now();
  while (!std::filesystem::exists(ckpt) && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(120))
    std::this_thread::sleep_for(poll);
  std::this_thread::sleep_for(settle);
  kill(pid, sig);
  return wait_status(pid);
}

}  // namespace creepkit::test
