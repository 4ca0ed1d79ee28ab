#include "creepkit/lammps/mpi_launch.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#ifndef CREEPKIT_MPIEXEC
#define CREEPKIT_MPIEXEC "mpiexec"
#endif

namespace creepkit::lammps {

bool started_by_mpi_launcher() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK"})
    if (std::getenv(v)) return true;
  return false;
}

void relaunch_under_mpiexec(int ranks, int argc, char** argv) {
  std::vector<std::string> args = {CREEPKIT_MPIEXEC, "-n", std::to_string(ranks)};
  if (::geteuid() == 0) args.emplace_back("--allow-run-as-root");
  // More ranks than cores needs Open MPI's --oversubscribe, which also turns off binding ranks to cores
  // and makes idle ranks yield: measured 2.0x slower for 2 ranks on 2 free cores, so only when needed.
  if (ranks > static_cast<int>(std::thread::hardware_concurrency())) args.emplace_back("--oversubscribe");
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  args.push_back(ec ? std::string(argv[0]) : self.string());
  for (int i = 1; i < argc; ++i) args.emplace_back(argv[i]);
  std::vector<char*> cargs;
  for (auto& a : args) cargs.push_back(a.data());
  cargs.push_back(nullptr);
  ::execvp(cargs[0], cargs.data());
  throw std::runtime_error(std::string("--ranks: cannot start ") + CREEPKIT_MPIEXEC + ": " + std::strerror(errno));
}

}  // namespace creepkit::lammps
