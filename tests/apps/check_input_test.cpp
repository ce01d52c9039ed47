// SPDX-License-Identifier: MIT
// `fling check` on bad input (issue #24): one line naming the file, exit 2 (an InputError), never a hang, an
// internal error (exit 3) or seconds of work first; and it reads the scene's controls CSV.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <regex>
#include <tuple>

#include "support/cli_run.hpp"
#include "support/mesh_checks.hpp"
#include "support/timing.hpp"

namespace {

using fling::testing::CliRun;
using fling::testing::kScenes;
using fling::testing::run_cli;
using fling::testing::TempDir;
using fling::testing::cpu_seconds;
using fling::testing::time_bound;

std::string read(const std::string& path) {
  std::ifstream in(path);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

/// yumi_rod_wave.json with absolute paths (so it can live in a temp folder) and its controls from `csv`.
std::string rod_wave_with_controls(const std::string& csv) {
  std::string robots = "\"";  // (built step by step: GCC 12 warns falsely on a chain of + here, -Wrestrict)
  robots += FLING_SOURCE_DIR;
  robots += "/robots/";
  std::string controls = "\"";
  controls += csv;
  controls += "\"";
  const std::string s = std::regex_replace(read(kScenes + "yumi_rod_wave.json"), std::regex("\"\\.\\./robots/"), robots);
  return std::regex_replace(s, std::regex("\"yumi_rod_wave\\.csv\""), controls);
}

TEST(CheckInput, SpecialFilesFailAtOnceWithTheirName) {
  TempDir tmp;
  std::filesystem::create_symlink("/dev/zero", tmp.path("zero.json"));
  std::filesystem::create_directories(tmp.path("dir.json"));
  std::filesystem::create_symlink(tmp.path("b.json"), tmp.path("a.json"));
  std::filesystem::create_symlink(tmp.path("a.json"), tmp.path("b.json"));
  for (const std::string name : {"zero.json", "dir.json", "a.json"}) {
    const double start = cpu_seconds();
    const CliRun r = run_cli("check " + tmp.path(name));
    EXPECT_LT(cpu_seconds() - start, time_bound(5.0)) << name;
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_NE(r.output.find("fling: error: " + tmp.path(name) + ": "), std::string::npos) << r.output;
  }
}

TEST(CheckInput, HugeSizesAreSizeErrorsWithoutWorkFirst) {
  TempDir tmp;
  std::string steps = read(kScenes + "rod_swing.json");
  steps = std::regex_replace(steps, std::regex("\"steps\": *[0-9]+"), "\"steps\": 1000000000");
  const std::string box = R"({"object": {"mesh": {"box": {"nodes": [1000, 1000, 1000], "size": [1, 1, 1]}},
    "density": 1, "material": {"shear_modulus": 1, "bulk_modulus": 1}}})";
  for (const auto& [name, text, expected] :
       {std::tuple<std::string, std::string, std::string>{"steps.json", steps, "/integrator/steps = 1000000000"},
        {"box.json", box, "/object/mesh/box/nodes = [1000,1000,1000]: the number of nodes is 1000000000"}}) {
    const double start = cpu_seconds();
    const CliRun r = run_cli("check " + tmp.write(name, text));
    EXPECT_LT(cpu_seconds() - start, time_bound(2.0)) << name;
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_NE(r.output.find(expected), std::string::npos) << r.output;
    EXPECT_EQ(r.output.find("bad_alloc"), std::string::npos) << r.output;
  }
}

TEST(CheckInput, ReadsTheScenesControlsAndTheirJointLimits) {
  const CliRun ok = run_cli("check " + kScenes + "yumi_rod_wave.json");
  EXPECT_EQ(ok.code, 0) << ok.output;
  EXPECT_NE(ok.output.find("controls: "), std::string::npos) << ok.output;
  EXPECT_NE(ok.output.find("40 steps x 7 joints, within the URDF's position limits"), std::string::npos) << ok.output;

  TempDir tmp;
  std::string far = read(kScenes + "yumi_rod_wave.csv");
  // The shoulder (first joint column) at 3 rad from t = 0.5 s on: beyond its ±2.9409 rad.
  far = std::regex_replace(far, std::regex("\n0\\.500,[-0-9.]+,"), "\n0.500,3.0,",
                           std::regex_constants::format_first_only);
  const std::string csv = tmp.write("far.csv", far);
  const CliRun bad = run_cli("check " + tmp.write("wave.json", rod_wave_with_controls(csv)));
  EXPECT_EQ(bad.code, 2) << bad.output;
  EXPECT_NE(bad.output.find(csv + ": yumi_joint_1_l at step "), std::string::npos) << bad.output;
  EXPECT_NE(bad.output.find("outside the joint's position limits"), std::string::npos) << bad.output;

  const std::string broken = tmp.write("broken.csv", "time,yumi_joint_1_l\n0,0\n0,1\n");
  const CliRun bad_csv = run_cli("check " + tmp.write("wave2.json", rod_wave_with_controls(broken)));
  EXPECT_EQ(bad_csv.code, 2) << bad_csv.output;
  EXPECT_NE(bad_csv.output.find(broken + ": line 3, column 1 (time)"), std::string::npos) << bad_csv.output;
}

TEST(CheckInput, ReportsTheWorstTet) {
  const CliRun r = run_cli("check " + kScenes + "rod_swing.json");
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("mesh quality: worst tet"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("warning"), std::string::npos) << r.output;
}

}  // namespace
