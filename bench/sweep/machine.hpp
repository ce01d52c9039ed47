// SPDX-License-Identifier: MIT
#pragma once
/// What the sweep's CSV rows say about where they were measured: the numbers only compare within one machine.
#include <string>

namespace fling {

struct MachineInfo {
  std::string hostname;
  std::string cpu_model;  ///< /proc/cpuinfo "model name"
  int cores = 0;          ///< online logical CPUs
  std::string build_type;  ///< CMAKE_BUILD_TYPE the sweep was compiled with
};

MachineInfo read_machine_info();

}  // namespace fling
