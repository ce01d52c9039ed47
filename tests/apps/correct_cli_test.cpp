// SPDX-License-Identifier: MIT
// Issue 35: `fling correct --state DIR --measured TRIAL` one throw per call gives the same plans as the loop on a
// simulated plant (`--plant`), byte for byte; what does not fit a state is refused.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "support/cli_run.hpp"
#include "support/mesh_checks.hpp"

namespace fling {
namespace {

using testing::contains;
using testing::run_cli;

std::string text_of(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(CorrectCli, ThrowsOneCallEachMakeThePlantLoopsPlans) {
  testing::TempDir dir;
  const std::string scene = testing::kScenes + "pendulum_hit_1.json";
  const std::string plant = dir.write("plant.json", R"({"name": "mismatched",
      "overrides": {"density": {"scale": 1.2}, "damping": 0.5, "cable_stiffness": {"scale": 0.5}},
      "tracking": {"delay": 0.015, "lag": 0.01}, "noise": {"position": 1e-4, "seed": 5}})");
  const std::string plan = dir.path("plan"), loop = dir.path("loop"), state = dir.path("state");
  ASSERT_EQ(run_cli("solve " + scene + " --quiet --out " + plan).code, 0);
  const std::string settings = " --trials 2 --lead 0.01";
  const testing::CliRun on_plant = run_cli("correct " + scene + " --plan " + plan + " --plant " + plant + settings + " -q --out " + loop);
  ASSERT_EQ(on_plant.code, 0) << on_plant.output;

  const testing::CliRun started = run_cli("correct " + scene + " --plan " + plan + " --state " + state + settings);
  ASSERT_EQ(started.code, 0) << started.output;
  EXPECT_TRUE(contains(started.output, "trial_0/joint_trajectory.json")) << started.output;
  int k = 0;
  for (; k < 10; ++k) {
    const std::string trial = state + "/trial_" + std::to_string(k), recorded = dir.path("recorded_" + std::to_string(k));
    const testing::CliRun ran = run_cli("execute " + scene + " --plan " + trial + " --plant " + plant + " --lead 0.01 --trial " +
                                        std::to_string(k) + " --out " + recorded);
    ASSERT_EQ(ran.code, 0) << ran.output;
    const testing::CliRun corrected = run_cli("correct " + scene + " --state " + state + " --measured " + recorded);
    ASSERT_EQ(corrected.code, 0) << corrected.output;
    EXPECT_EQ(text_of(trial + "/controls.csv"), text_of(loop + "/trial_" + std::to_string(k) + "/controls.csv")) << "trial " << k;
    if (contains(corrected.output, "finished")) break;
  }
  EXPECT_EQ(k, 2) << "trials 0, 1, 2";
  EXPECT_FALSE(std::filesystem::exists(state + "/trial_3"));

  // A throw recorded twice is refused (here on a fresh state that has recorded trial 0).
  const std::string twice = dir.path("twice");
  ASSERT_EQ(run_cli("correct " + scene + " --plan " + plan + " --state " + twice + settings).code, 0);
  ASSERT_EQ(run_cli("correct " + scene + " --state " + twice + " --measured " + dir.path("recorded_0")).code, 0);
  const testing::CliRun again = run_cli("correct " + scene + " --state " + twice + " --measured " + dir.path("recorded_0"));
  EXPECT_NE(again.code, 0);
  EXPECT_TRUE(contains(again.output, "recorded already, as trial 0")) << again.output;
  // A finished correction takes no throw; a started one takes no new plan or settings.
  const std::string recorded = dir.path("recorded_0");
  EXPECT_TRUE(contains(run_cli("correct " + scene + " --state " + state + " --measured " + recorded).output, "finished"));
  EXPECT_NE(run_cli("correct " + scene + " --state " + state + " --measured " + recorded).code, 0);
  const std::string other = dir.path("other");
  ASSERT_EQ(run_cli("correct " + scene + " --plan " + plan + " --state " + other).code, 0);
  const testing::CliRun replanned = run_cli("correct " + scene + " --plan " + plan + " --state " + other);
  EXPECT_NE(replanned.code, 0);
  EXPECT_TRUE(contains(replanned.output, "--plan"));
  const testing::CliRun retuned = run_cli("correct " + scene + " --state " + other + " --lambda 1e-3 --measured " + recorded);
  EXPECT_NE(retuned.code, 0);
  EXPECT_TRUE(contains(retuned.output, "--lambda"));
  const testing::CliRun neither = run_cli("correct " + scene + " --plan " + plan);
  EXPECT_NE(neither.code, 0);
  EXPECT_TRUE(contains(neither.output, "--state"));
}

TEST(CorrectCli, TheRealRobotLoopRunsOnRecordedFilesAlone) {
  // plan → throw (the plant as the lab: a recording in its own frame and clock) → ingest → correct, as commands.
  testing::TempDir dir;
  const std::string scene = testing::kScenes + "pendulum_hit_1.json";
  const std::string plant = dir.write("lab.json", R"({"name": "lab", "overrides": {"density": {"scale": 1.15}, "damping": 0.4},
      "tracking": {"delay": 0.02, "lag": 0.008}, "noise": {"position": 1e-4, "seed": 2},
      "recording": {"mocap": {"rate": 150, "rotation": [0.4, -1.1, 0.7], "translation": [1.1, 0.3, -0.6], "clock_offset": 0.21,
                              "noise": 1e-4, "dropout": 0.05},
                    "encoders": {"rate": 500, "noise": 1e-5, "dropout": 0.01}}})");
  const std::string markers = dir.write("markers.csv", "name,node\nmass,0\n");
  const std::string robot_markers = std::string(FLING_SOURCE_DIR) + "/robots/yumi/gripper_markers.csv";
  const std::string plan = dir.path("plan"), state = dir.path("state");
  ASSERT_EQ(run_cli("solve " + scene + " --quiet --out " + plan).code, 0);
  ASSERT_EQ(run_cli("correct " + scene + " --plan " + plan + " --state " + state + " --trials 1").code, 0);
  for (int k = 0; k < 2; ++k) {
    const std::string trial = state + "/trial_" + std::to_string(k), lab = dir.path("lab_" + std::to_string(k));
    const testing::CliRun ran = run_cli("execute " + scene + " --plan " + trial + " --plant " + plant + " --trial " + std::to_string(k) +
                                        " --markers " + markers + " --robot-markers " + robot_markers + " --record " + lab +
                                        " --out " + dir.path("plant_" + std::to_string(k)));
    ASSERT_EQ(ran.code, 0) << ran.output;
    EXPECT_FALSE(std::filesystem::exists(lab + "/measured.json")) << "the recording holds only what a lab would hand over";
    const testing::CliRun ingested = run_cli("ingest " + scene + " " + lab + " --markers " + markers + " --robot-markers " + robot_markers);
    ASSERT_EQ(ingested.code, 0) << ingested.output;
    EXPECT_TRUE(contains(ingested.output, "robot = mocap +0.21")) << ingested.output;
    EXPECT_TRUE(contains(ingested.output, "delay 20.0")) << ingested.output;
    const testing::CliRun corrected = run_cli("correct " + scene + " --state " + state + " --measured " + lab);
    ASSERT_EQ(corrected.code, 0) << corrected.output;
  }
  EXPECT_TRUE(contains(text_of(state + "/state.json"), "\"finished\": true"));
  // The same throw as the C3D a mocap system writes (an independent writer; its clock starts at the first frame):
  // the same measurement, the clocks' offset shifted by the CSV's first time.
  const std::string lab = dir.path("lab_0"), c3d = dir.path("lab_c3d");
  std::filesystem::create_directories(c3d);
  ASSERT_EQ(std::system((std::string(FLING_PYTHON3) + " " + FLING_SOURCE_DIR + "/tests/support/c3d_writer.py --from-csv " + lab +
                         "/markers.csv " + c3d + "/markers.c3d").c_str()), 0);
  for (const char* f : {"encoders.csv", "command.csv"}) std::filesystem::copy_file(lab + "/" + f, c3d + "/" + f);
  const testing::CliRun from_c3d = run_cli("ingest " + scene + " " + c3d + " --markers " + markers + " --robot-markers " + robot_markers);
  ASSERT_EQ(from_c3d.code, 0) << from_c3d.output;
  const nlohmann::json a = nlohmann::json::parse(text_of(lab + "/ingest.json")), b = nlohmann::json::parse(text_of(c3d + "/ingest.json"));
  std::istringstream csv(text_of(lab + "/markers.csv"));
  std::string line;
  std::getline(csv, line);
  std::getline(csv, line);
  const double first = std::stod(line.substr(0, line.find(',')));
  EXPECT_NEAR(b["clock"]["offset"].get<double>(), a["clock"]["offset"].get<double>() + first, 1e-5);
  const nlohmann::json ma = nlohmann::json::parse(text_of(lab + "/measured.json")), mb = nlohmann::json::parse(text_of(c3d + "/measured.json"));
  for (size_t i = 0; i < ma["observations"].size(); ++i)
    for (size_t d = 0; d < ma["observations"][i]["value"].size(); ++d)
      EXPECT_NEAR(mb["observations"][i]["value"][d].get<double>(), ma["observations"][i]["value"][d].get<double>(), 1e-5);
  // A recording without the robot's markers cannot be registered.
  const testing::CliRun bad = run_cli("ingest " + scene + " " + dir.path("lab_0") + " --markers " + markers + " --robot-markers " + markers);
  EXPECT_EQ(bad.code, 2);
  EXPECT_TRUE(contains(bad.output, "markers.csv")) << bad.output;
}

}  // namespace
}  // namespace fling
