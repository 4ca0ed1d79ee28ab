#include "process_pool.hpp"

#include "stop_signal.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <stdexcept>
#include <string>

extern char** environ;

namespace creepkit::study {

namespace {

double now_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace

pid_t ProcessPool::spawn(const std::vector<std::string>& argv, const std::filesystem::path& log) {
  if (argv.empty()) throw std::invalid_argument("ProcessPool::spawn: empty command");
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
  posix_spawn_file_actions_adddup2(&fa, 1, 2);
  std::vector<std::string> copy = argv;
  std::vector<char*> args;
  for (auto& a : copy) args.push_back(a.data());
  args.push_back(nullptr);
  // The children's environment: ours, plus our pid under app::kParentEnv (they stop when we die).
  std::vector<std::string> env_copy;
  for (char** e = environ; *e != nullptr; ++e)
    if (std::strncmp(*e, app::kParentEnv, std::strlen(app::kParentEnv)) != 0 || (*e)[std::strlen(app::kParentEnv)] != '=')
      env_copy.emplace_back(*e);
  env_copy.push_back(std::string(app::kParentEnv) + "=" + std::to_string(::getpid()));
  std::vector<char*> envp;
  for (auto& e : env_copy) envp.push_back(e.data());
  envp.push_back(nullptr);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, args[0], &fa, nullptr, args.data(), envp.data());
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0)
    throw std::runtime_error("cannot start " + argv[0] + ": " + std::strerror(rc) + " (log " + log.string() + ")");
  children_.push_back({pid, now_seconds()});
  return pid;
}

ChildExit ProcessPool::wait_any() {
  if (children_.empty()) throw std::logic_error("ProcessPool::wait_any: no running child");
  while (true) {
    int status = 0;
    struct rusage usage {};
    const pid_t pid = ::wait4(-1, &status, 0, &usage);
    if (pid < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error(std::string("wait4: ") + std::strerror(errno));
    }
    for (std::size_t k = 0; k < children_.size(); ++k) {
      if (children_[k].pid != pid) continue;
      ChildExit e;
      e.pid = pid;
      e.code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      e.wall = now_seconds() - children_[k].start;
      e.cpu = static_cast<double>(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
              1e-6 * static_cast<double>(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
      e.peak_rss_mb = static_cast<double>(usage.ru_maxrss) / 1024.0;  // Linux: kilobytes
      children_.erase(children_.begin() + static_cast<std::ptrdiff_t>(k));
      return e;
    }
  }
}

std::string shell_line(const std::vector<std::string>& argv) {
  std::string s;
  for (const auto& a : argv) {
    if (!s.empty()) s += ' ';
    const bool plain = !a.empty() && a.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789"
                                                         "-_./=:,+@%") == std::string::npos;
    if (plain) {
      s += a;
    } else {
      s += '\'';
      for (char c : a) s += c == '\'' ? std::string("'\\''") : std::string(1, c);
      s += '\'';
    }
  }
  return s;
}

}  // namespace creepkit::study
