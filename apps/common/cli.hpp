#pragma once
// What every creepkit app shares: --help/--version/--config/--threads/--quiet, the error convention
// (one line "creepkit-<app>: error: <what>" on stderr, non-zero exit), and the version string.
#include <boost/program_options.hpp>

#include <functional>
#include <string>

namespace creepkit::app {

namespace po = boost::program_options;

/// "creepkit-<app> <version> (commit <git>)".
std::string version_string(const std::string& app);

/// Exit codes: 0 success, 1 runtime failure (bad input file, failed run), 2 usage error.
inline constexpr int kExitFailure = 1;
inline constexpr int kExitUsage = 2;

struct CommonOptions {
  int threads = 0;      ///< 0 = OpenMP default
  bool quiet = false;
  std::string config;   ///< optional INI-style config file with the same option names
};

/// Adds --help, --version, --config FILE, --threads N, --quiet to `desc`; `threads_help` replaces the text of
/// --threads where 0 means something else than the OpenMP default.
void add_common_options(po::options_description& desc, CommonOptions& common,
                        const std::string& threads_help = "OpenMP threads (0 = OMP_NUM_THREADS or all cores); results do "
                                                          "not depend on it");

/// Parses argv (and the config file if --config is given; the command line wins). Prints help or the
/// version and returns false if the app should exit 0 right away. Throws po::error on bad usage.
/// `usage` is the one-line synopsis printed above the option list.
bool parse_command_line(int argc, char** argv, const std::string& app, const std::string& usage,
                        const po::options_description& visible, const po::positional_options_description& pos,
                        po::variables_map& vm, const CommonOptions& common,
                        const po::options_description* hidden = nullptr);

/// Runs `body`, turning exceptions into the one-line error convention and exit codes.
int run_app(const std::string& app, const std::function<int()>& body);

/// Sets the OpenMP thread count for this process if threads > 0 (apps only; the library never does).
void apply_threads(int threads);

/// The command line as one string (recorded as provenance in output files).
std::string command_line(int argc, char** argv);

}  // namespace creepkit::app
