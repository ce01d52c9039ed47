// SPDX-License-Identifier: MIT
// The viewer from the command line: `simulate` writes index.html; `fling render` says what is missing.
// Taking the pictures themselves needs Chromium: CTest's "browser" tests (tests/CMakeLists.txt) do that.
#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <cmath>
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

// The page's JSON document (between the data script's tags).
nlohmann::json page_data(const std::filesystem::path& page_path) {
  std::ifstream f(page_path);
  std::stringstream page;
  page << f.rdbuf();
  const std::string html = page.str();
  const std::string open = "id=\"fling-data\">";
  const size_t begin = html.find(open) + open.size();
  return nlohmann::json::parse(html.substr(begin, html.find("</script>", begin) - begin));
}

// A cable's drawn end must be the real one: on a hanging pendulum (robot-carried, and handle-carried) the bob
// stays at the rest length (plus its sub-mm stretch) from the anchor the page draws, in every frame.
TEST(ViewerCli, CablesAreDrawnFromTheirAnchorsAtEveryFrame) {
  for (const std::string scene : {"pendulum_hit_1", "pendulum_swing"}) {
    const auto dir = temp_dir("cable_" + scene);
    const CliRun r = run("simulate " + kScenes + scene + ".json --steps 6 -q --out " + dir.string());
    ASSERT_EQ(r.code, 0) << r.output;
    const nlohmann::json d = page_data(dir / "index.html");
    ASSERT_EQ(d["cables"].size(), 1u) << scene;
    const nlohmann::json& cable = d["cables"][0];
    ASSERT_EQ(cable["anchors"].size(), d["frames"]["count"].get<size_t>()) << scene;
    const int node = cable["node"].get<int>();
    const double rest = cable["rest_length"].get<double>();
    for (size_t k = 0; k < cable["anchors"].size(); ++k) {
      const nlohmann::json& a = cable["anchors"][k];
      const nlohmann::json& x = d["mesh"]["positions"][k];
      double dist2 = 0;
      for (int c = 0; c < 3; ++c) dist2 += std::pow(x[3 * node + c].get<double>() - a[c].get<double>(), 2);
      EXPECT_NEAR(std::sqrt(dist2), rest, 2e-3) << scene << ", frame " << k;
    }
    std::filesystem::remove_all(dir);
  }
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
