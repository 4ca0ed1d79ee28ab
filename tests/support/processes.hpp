#pragma once
// Child processes for the command-line tests: start a program, wait for it, and interrupt a run once its
// checkpoint has been written (the SIGKILL/SIGTERM resume tests of creepkit-creep and creepkit-jam): an
// event, never a delay, decides when the signal is sent.
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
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

/// Starts a run, waits until `ckpt` has been written `writes` times (each checkpoint replaces the file by a
/// rename, so a write is a new (inode, mtime) pair; polled every millisecond, a missed write only delays
/// the signal), sends `sig` and returns wait_status. -1 if the program could not be started, -2 if it
/// ended before the checkpoints (its status is lost then: the caller's run must be one that cannot end on
/// its own within the test). `ckpt` is removed first.
inline int interrupt_after_checkpoints(std::vector<std::string> args, const std::filesystem::path& ckpt, int sig,
                                       int writes = 1) {
  std::filesystem::remove(ckpt);
  const pid_t pid = spawn(std::move(args));
  if (pid <= 0) return -1;
  int seen = 0;
  struct stat last {};
  while (seen < writes) {
    int status = 0;
    if (waitpid(pid, &status, WNOHANG) == pid) return -2;
    struct stat now {};
    if (::stat(ckpt.c_str(), &now) == 0 &&
        (seen == 0 || now.st_ino != last.st_ino || now.st_mtim.tv_sec != last.st_mtim.tv_sec ||
         now.st_mtim.tv_nsec != last.st_mtim.tv_nsec)) {
      last = now;
      ++seen;
      continue;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  kill(pid, sig);
  return wait_status(pid);
}

}  // namespace creepkit::test
