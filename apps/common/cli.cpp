#include "cli.hpp"

#include "creepkit/version.hpp"

#include <omp.h>

#include <exception>
#include <fstream>
#include <iostream>

namespace creepkit::app {

std::string version_string(const std::string& app) {
  return app + " " + kVersion + " (commit " + kGitCommit + ")";
}

void add_common_options(po::options_description& desc, CommonOptions& common, const std::string& threads_help) {
  desc.add_options()                                                             //
      ("help,h", "print this help and exit")                                     //
      ("version", "print the version (and git commit) and exit")                 //
      ("config", po::value<std::string>(&common.config),
       "read options from this file too (INI style: name = value, same names as the long options; the "
       "command line wins)")                                                      //
      ("threads", po::value<int>(&common.threads)->default_value(0), threads_help.c_str())  //
      ("quiet,q", po::bool_switch(&common.quiet), "no progress output on stderr");
}

bool parse_command_line(int argc, char** argv, const std::string& app, const std::string& usage,
                        const po::options_description& visible, const po::positional_options_description& pos,
                        po::variables_map& vm, const CommonOptions& /*common*/,
                        const po::options_description* hidden) {
  po::options_description all;
  all.add(visible);
  if (hidden) all.add(*hidden);
  po::store(po::command_line_parser(argc, argv).options(all).positional(pos).run(), vm);
  if (vm.count("help")) {
    std::cout << "Usage: " << usage << "\n\n" << visible << "\n";
    return false;
  }
  if (vm.count("version")) {
    std::cout << version_string(app) << "\n";
    return false;
  }
  if (vm.count("config")) {
    const std::string path = vm["config"].as<std::string>();
    std::ifstream in(path);
    if (!in) throw po::error("--config " + path + ": cannot open file");
    po::store(po::parse_config_file(in, all), vm);
  }
  po::notify(vm);
  return true;
}

int run_app(const std::string& app, const std::function<int()>& body) {
  try {
    return body();
  } catch (const po::error& e) {
    std::cerr << app << ": error: " << e.what() << " (see " << app << " --help)\n";
    return kExitUsage;
  } catch (const std::exception& e) {
    std::cerr << app << ": error: " << e.what() << "\n";
    return kExitFailure;
  }
}

void apply_threads(int threads) {
  if (threads > 0) omp_set_num_threads(threads);
}

std::string command_line(int argc, char** argv) {
  std::string s;
  for (int k = 0; k < argc; ++k) {
    if (k) s += ' ';
    s += argv[k];
  }
  return s;
}

}  // namespace creepkit::app
