#pragma once
// creepkit-study: child processes (posix_spawn), each with stdout and stderr appended to its own log file
// and stdin from /dev/null, waited for with wait4 (exit status and the child's resource usage). No shell is involved: arguments are passed as is.
#include <sys/types.h>

#include <filesystem>
#include <string>
#include <vector>

namespace creepkit::study {

struct ChildExit {
  pid_t pid = -1;
  int code = 0;        ///< exit status, or 128 + signal if the child was killed
  double wall = 0.0;   ///< seconds since spawn()
  double cpu = 0.0;    ///< user + system CPU seconds of the child (and its waited-for descendants)
  double peak_rss_mb = 0.0;  ///< the child's peak resident set size [MiB] (getrusage ru_maxrss)
};

class ProcessPool {
 public:
  /// Starts argv[0] (a path) with `argv`, output appended to `log`. Throws std::runtime_error naming the
  /// program and the log if the spawn fails.
  pid_t spawn(const std::vector<std::string>& argv, const std::filesystem::path& log);
  /// Blocks until one of this pool's children ends.
  ChildExit wait_any();
  std::size_t running() const { return children_.size(); }

 private:
  struct Child {
    pid_t pid;
    double start;
  };
  std::vector<Child> children_;
};

/// The command as one shell-quotable line (for logs, stamps and --dry-run).
std::string shell_line(const std::vector<std::string>& argv);

}  // namespace creepkit::study
