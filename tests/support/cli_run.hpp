// SPDX-License-Identifier: MIT
#pragma once
/// Running the `fling` command line from tests. Header-only: FLING_CLI_PATH (the binary of this build) is
/// defined for the test executable, not for the support library.
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

namespace fling::testing {

struct CliRun {
  int code;            ///< exit code
  std::string output;  ///< stdout and stderr, interleaved
};

/// Runs `fling ARGS` and captures its output.
inline CliRun run_cli(const std::string& args) {
  const std::string cmd = std::string(FLING_CLI_PATH) + " " + args + " 2>&1";
  FILE* pipe = popen(cmd.c_str(), "r");
  if (!pipe) return {-1, "popen failed: " + cmd};
  std::string out;
  std::array<char, 512> buffer{};
  while (fgets(buffer.data(), buffer.size(), pipe)) out += buffer.data();
  const int status = pclose(pipe);
  return {WEXITSTATUS(status), out};
}

/// The repository's scenes/ folder, with a trailing slash.
inline const std::string kScenes = std::string(FLING_SOURCE_DIR) + "/scenes/";

}  // namespace fling::testing
