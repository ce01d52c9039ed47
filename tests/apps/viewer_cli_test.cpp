// SPDX-License-Identifier: MIT
// The viewer from the command line: `simulate` writes index.html; `fling render` says what is missing.
// Taking the pictures themselves needs Chromium: CTest's "browser" tests (tests/CMakeLists.txt) do that.
#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "support/cli_run.hpp"

namespace {

using fling::testing::CliRun;
using fling::testing::kScenes;
CliRun run(const std::string& args) { return fling::testing::run_cli(args); }

// Per process: ctest runs the tests of this file in parallel processes.
std::filesystem::path temp_dir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("fling_viewer_" + name + "_" + std::to_string(getpid()));
  std::filesystem::remove_all(dir);
  return dir;
}

TEST(ViewerCli, SimulateWritesASelfContainedPage) {
  const auto dir = temp_dir("simulate");
  const CliRun r = run("simulate " + kScenes + "rod_swing.json --steps 4 -q --out " + dir.string());
  ASSERT_EQ(r.code, 0) << r.output;
  std::ifstream f(dir / "index.html");
  std::stringstream page;
  page << f.rdbuf();
  const std::string html = page.str();
  EXPECT_NE(html.find("<script type=\"application/json\" id=\"fling-data\">{"), std::string::npos);
  EXPECT_NE(html.find("\"format\":\"fling-viewer-1\""), std::string::npos);
  if (html.find("built without the viewer") == std::string::npos) {  // FLING_BUILD_VIEWER=OFF writes only the data
    EXPECT_GT(html.size(), 100000u) << "the bundled viewer (three.js) is missing";
  }
  EXPECT_EQ(html.find("src=\"http"), std::string::npos);
  const nlohmann::json summary = nlohmann::json::parse(std::ifstream(dir / "summary.json"));
  EXPECT_EQ(summary["files"]["viewer"], (dir / "index.html").string());
  std::filesystem::remove_all(dir);
}

TEST(ViewerCli, RenderNamesWhatIsMissing) {
  const auto empty = temp_dir("empty");
  std::filesystem::create_directories(empty);
  CliRun r = run("render " + empty.string() + " --out x.png");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("no viewer page"), std::string::npos) << r.output;

  const auto dir = temp_dir("render");
  ASSERT_EQ(run("simulate " + kScenes + "rod_swing.json --steps 4 -q --out " + dir.string()).code, 0);
  const std::string png = (dir / "x.png").string();
  r = run("render " + dir.string() + " --chromium /nonexistent/chromium --out " + png);
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("Chromium not found"), std::string::npos) << r.output;
  r = run("render " + dir.string() + " --frames 0,x --out " + png);
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("--frames = 0,x"), std::string::npos) << r.output;
  r = run("render " + dir.string() + " --frames 0,5 --out " + png);
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("past the last step (4)"), std::string::npos) << r.output;
  r = run("render " + dir.string() + " --convergence --out " + png);
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("no convergence log"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(png));
  std::filesystem::remove_all(empty);
  std::filesystem::remove_all(dir);
}

}  // namespace
