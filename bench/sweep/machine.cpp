// SPDX-License-Identifier: MIT
#include "machine.hpp"

#include <unistd.h>

#include <fstream>

#ifndef FLING_BUILD_TYPE
#define FLING_BUILD_TYPE "unknown"
#endif

namespace fling {

MachineInfo read_machine_info() {
  MachineInfo m;
  char host[256] = {};
  if (gethostname(host, sizeof host - 1) == 0) m.hostname = host;
  std::ifstream cpuinfo("/proc/cpuinfo");
  for (std::string line; std::getline(cpuinfo, line);) {
    if (line.rfind("model name", 0) != 0) continue;
    const auto colon = line.find(':');
    m.cpu_model = colon == std::string::npos ? line : line.substr(line.find_first_not_of(' ', colon + 1));
    break;
  }
  m.cores = static_cast<int>(sysconf(_SC_NPROCESSORS_ONLN));
  m.build_type = FLING_BUILD_TYPE;
  return m;
}

}  // namespace fling
