// SPDX-License-Identifier: MIT
// The command line end to end: outputs exist and agree; bad input is one line and a non-zero exit.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

namespace {

struct CliRun {
  int code;
  std::string output;
};

CliRun run(const std::string& args) {
  const std::string cmd = std::string(FLING_CLI_PATH) + " " + args + " 2>&1";
  FILE* pipe = popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 512> buffer{};
  while (fgets(buffer.data(), buffer.size(), pipe)) out += buffer.data();
  const int status = pclose(pipe);
  return {WEXITSTATUS(status), out};
}

const std::string kScenes = std::string(FLING_SOURCE_DIR) + "/scenes/";

TEST(Cli, SimulateWritesParaViewCsvAndSummary) {
  const auto dir = std::filesystem::temp_directory_path() / "fling_cli_simulate";
  std::filesystem::remove_all(dir);
  const CliRun r = run("simulate " + kScenes + "default.json --steps 6 --out " + dir.string());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(std::filesystem::exists(dir / "mesh.pvd"));
  EXPECT_TRUE(std::filesystem::exists(dir / "mesh_0006.vtu"));
  EXPECT_FALSE(std::filesystem::exists(dir / "mesh_0007.vtu"));
  const nlohmann::json summary = nlohmann::json::parse(std::ifstream(dir / "summary.json"));
  EXPECT_EQ(summary["status"], "ok");
  EXPECT_EQ(summary["steps_done"], 6);
  EXPECT_EQ(summary["nodes"], 68);
  // states.csv: a header and one row per frame (x_0 … x_6).
  std::ifstream csv(dir / "states.csv");
  std::string line;
  int rows = 0;
  while (std::getline(csv, line)) ++rows;
  EXPECT_EQ(rows, 1 + 7);
}

TEST(Cli, CheckReportsTheScene) {
  const CliRun r = run("check " + kScenes + "pendulum_swing.json");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("1 nodes, 0 tets"), std::string::npos) << r.output;
}

TEST(Cli, BadSceneIsOneLineNamingFileAndField) {
  const auto path = std::filesystem::temp_directory_path() / "fling_cli_bad.json";
  std::ofstream(path) << R"({"object": {"point_mass": {"mass": -1, "position": [0, 0, 0]}}})";
  const CliRun r = run("check " + path.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find(path.string() + ": /object/point_mass/mass = -1: must be positive"), std::string::npos)
      << r.output;
  EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
}

TEST(Cli, ExplicitEulerBlowsUpWithNonZeroExit) {
  const auto dir = std::filesystem::temp_directory_path() / "fling_cli_explicit";
  const CliRun r = run("simulate " + kScenes + "default.json --explicit -q --out " + dir.string());
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("blew up"), std::string::npos) << r.output;
}

}  // namespace
