// SPDX-License-Identifier: MIT
// `fling solve` killed with SIGKILL at random moments: the output folder always holds either a complete result
// (summary.json) or a resumable checkpoint, never an old or half result that looks finished, and
// `fling solve --resume` then reaches the uninterrupted solve's optimum.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "support/cli_run.hpp"

namespace fling::testing {
namespace {

namespace fs = std::filesystem;

/// Starts `fling solve SCENE --out DIR --quiet --refine 1 [EXTRA...]`, kills it with SIGKILL after `delay` (or
/// lets it finish first), and waits for it.
void solve_and_kill(const std::string& scene, const fs::path& dir, std::chrono::microseconds delay,
                    const std::vector<std::string>& extra = {}) {
  std::vector<std::string> args = {FLING_CLI_PATH, "solve", scene, "--out", dir.string(), "--quiet", "--refine", "1"};
  args.insert(args.end(), extra.begin(), extra.end());
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const int null = ::open("/dev/null", O_WRONLY);
    dup2(null, 1), dup2(null, 2);
    execv(FLING_CLI_PATH, argv.data());
    _exit(127);
  }
  std::this_thread::sleep_for(delay);
  kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
}

nlohmann::json read_json(const fs::path& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);  // throws on a partial file
}

std::string read_bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

TEST(KillResume, EveryKillLeavesACompleteResultOrAResumableCheckpoint) {
  const std::string scene = kScenes + "pendulum_hit_2.json";
  const fs::path root = fs::temp_directory_path() / ("fling_kill_resume_" + std::to_string(getpid()));
  fs::remove_all(root);
  // The uninterrupted solve, and how long it takes.
  const auto t0 = std::chrono::steady_clock::now();
  const CliRun reference = run_cli("solve " + scene + " --out " + (root / "reference").string() + " --quiet --refine 1");
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_EQ(reference.code, 0) << reference.output;
  const double optimum = read_json(root / "reference" / "summary.json")["objective"].get<double>();
  ASSERT_FALSE(fs::exists(root / "reference" / "checkpoint.json"));

  std::mt19937 rng(20261217);
  std::uniform_real_distribution<double> moment(0.0, 1.1 * seconds);
  int complete = 0, resumed = 0, nothing = 0;
  for (int k = 0; k < 20; ++k) {
    const fs::path dir = root / ("run" + std::to_string(k));
    // Half of the runs go into a folder holding an earlier, finished result: it must not survive as one.
    if (k % 2 == 1) fs::copy(root / "reference", dir);
    solve_and_kill(scene, dir, std::chrono::microseconds(static_cast<long>(1e6 * moment(rng))));
    const bool has_summary = fs::exists(dir / "summary.json");
    const bool has_checkpoint = fs::exists(dir / "checkpoint.json");
    if (has_summary) {
      const nlohmann::json summary = read_json(dir / "summary.json");
      EXPECT_EQ(summary["objective"].get<double>(), optimum) << "run " << k;
      ++complete;
      continue;
    }
    if (!has_checkpoint) {  // killed before its first iteration: nothing that looks like a result
      ++nothing;
      continue;
    }
    const CliRun again = run_cli("solve --resume " + dir.string() + " --quiet");
    ASSERT_EQ(again.code, 0) << "run " << k << ": " << again.output;
    const double objective = read_json(dir / "summary.json")["objective"].get<double>();
    EXPECT_NEAR(objective, optimum, 1e-9 * std::abs(optimum)) << "run " << k;
    EXPECT_FALSE(fs::exists(dir / "checkpoint.json"));
    ++resumed;
  }
  std::printf("[kill/resume] %.2f s per solve; 20 kills: %d complete, %d resumed, %d before the first iteration\n",
              seconds, complete, resumed, nothing);
  EXPECT_GT(resumed, 0);
  fs::remove_all(root);
}

/// Kills `fling solve SCENE EXTRA...` `kills` times at random moments of the uninterrupted run and resumes
/// each: every resumed run must write the uninterrupted plan, bit for bit (controls.csv, printed to 17 digits),
/// the same objective and, in the accuracy loop, the same objective at every level. Returns how many
/// checkpoints were of a later accuracy level (0 for other solves).
int expect_kills_resume_bit_for_bit(const std::string& name, const std::string& scene,
                                    const std::vector<std::string>& extra, int kills, unsigned seed) {
  std::string flags;
  for (const std::string& a : extra) flags += " " + a;
  const fs::path root = fs::temp_directory_path() / ("fling_kill_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(root);
  const auto t0 = std::chrono::steady_clock::now();
  const CliRun reference = run_cli("solve " + scene + " --out " + (root / "reference").string() + " --quiet --refine 1" + flags);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_TRUE(reference.code == 0 || reference.code == 1) << reference.output;  // 1: accuracy not reached
  const nlohmann::json summary = read_json(root / "reference" / "summary.json");
  const std::string controls = read_bytes(root / "reference" / "controls.csv");
  const nlohmann::json levels = summary.contains("accuracy") ? summary["accuracy"]["levels"] : nlohmann::json::array();

  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> moment(0.0, seconds);
  int resumed = 0, at_a_level_start = 0, later_levels = 0;
  for (int k = 0; k < kills; ++k) {
    const fs::path dir = root / ("run" + std::to_string(k));
    solve_and_kill(scene, dir, std::chrono::microseconds(static_cast<long>(1e6 * moment(rng))), extra);
    if (fs::exists(dir / "summary.json") || !fs::exists(dir / "checkpoint.json")) continue;
    const nlohmann::json checkpoint = read_json(dir / "checkpoint.json");
    EXPECT_EQ(checkpoint.contains("accuracy"), !levels.empty()) << "run " << k;
    if (checkpoint.contains("accuracy") && !checkpoint["accuracy"]["levels"].empty()) ++later_levels;
    if (!checkpoint.contains("state")) ++at_a_level_start;
    const CliRun again = run_cli("solve --resume " + dir.string() + " --quiet");
    EXPECT_EQ(again.code, reference.code) << "run " << k << ": " << again.output;
    EXPECT_EQ(read_bytes(dir / "controls.csv"), controls) << "run " << k;
    const nlohmann::json resumed_summary = read_json(dir / "summary.json");
    EXPECT_EQ(resumed_summary["objective"].get<double>(), summary["objective"].get<double>()) << "run " << k;
    for (size_t l = 0; l < levels.size(); ++l)
      EXPECT_EQ(resumed_summary["accuracy"]["levels"][l]["objective"], levels[l]["objective"]) << "run " << k << ", level " << l;
    EXPECT_FALSE(fs::exists(dir / "checkpoint.json"));
    ++resumed;
  }
  std::printf("[kill/resume %s] %.2f s per solve; %d kills: %d resumed (%d in a later accuracy level, %d at a level's start)\n",
              name.c_str(), seconds, kills, resumed, later_levels, at_a_level_start);
  EXPECT_GT(resumed, 0);
  fs::remove_all(root);
  return later_levels;
}

// The accuracy loop (whip_1's rod on knots every 25 ms, three levels: 40, 80, 160 steps) checkpoints every
// iteration of every level and the start of each further level.
TEST(KillResume, AnAccuracySolveKilledAnywhereResumesToTheSamePlanBitForBit) {
  const std::vector<std::string> accuracy = {"--knot-spacing", "0.025", "--accuracy", "1e-4", "--accuracy-levels", "3"};
  EXPECT_GT(expect_kills_resume_bit_for_bit("accuracy", kScenes + "whip_1.json", accuracy, 10, 20261225), 0);
}

// A robust plan (whip_1 over its material variants: every candidate rolls out each) checkpoints as Newton does.
TEST(KillResume, ARobustSolveKilledAnywhereResumesToTheSamePlanBitForBit) {
  expect_kills_resume_bit_for_bit("robust", kScenes + "whip_1_robust.json", {}, 5, 20261226);
}

TEST(KillResume, ABadCheckpointIsAClearError) {
  const fs::path dir = fs::temp_directory_path() / ("fling_bad_checkpoint_" + std::to_string(getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "checkpoint.json") << "{\"format\": \"fling-solve-checkpoint-1\", \"scene_file\": 3}";
  const CliRun r = run_cli("solve --resume " + dir.string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("checkpoint.json"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("scene_file"), std::string::npos) << r.output;
  const CliRun none = run_cli("solve --resume " + (dir / "missing").string());
  EXPECT_EQ(none.code, 2) << none.output;
  // A checkpoint that is not a regular file is refused before it is opened (a FIFO would block the read).
  fs::remove(dir / "checkpoint.json");
  ASSERT_EQ(::mkfifo((dir / "checkpoint.json").c_str(), 0600), 0);
  const CliRun fifo = run_cli("solve --resume " + dir.string());
  EXPECT_EQ(fifo.code, 2) << fifo.output;
  EXPECT_NE(fifo.output.find("checkpoint.json"), std::string::npos) << fifo.output;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace fling::testing
