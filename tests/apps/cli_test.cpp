// SPDX-License-Identifier: MIT
// The command line end to end: outputs exist and agree; bad input is one line and a non-zero exit.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <vector>

#include "fling/io/csv.hpp"

#include "support/cli_run.hpp"

namespace {

using fling::testing::CliRun;
using fling::testing::kScenes;
CliRun run(const std::string& args) { return fling::testing::run_cli(args); }

TEST(Cli, SimulateWritesParaViewCsvAndSummary) {
  const auto dir = std::filesystem::temp_directory_path() / ("fling_cli_simulate_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  const CliRun r = run("simulate " + kScenes + "rod_swing.json --steps 6 --out " + dir.string());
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

// Which build made a result: `fling --version` and every solve's summary.json say the instruction set.
TEST(Cli, VersionAndSummaryNameTheBuild) {
  const CliRun r = run("--version");
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("fling "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("(-march="), std::string::npos) << r.output;
  const std::string dir = ::testing::TempDir() + "fling_version_" + std::to_string(getpid());
  const CliRun s = run("solve " + kScenes + "pendulum_hit_1.json --out " + dir + " --quiet --refine 1");
  ASSERT_EQ(s.code, 0) << s.output;
  std::ifstream summary(dir + "/summary.json");
  const nlohmann::json j = nlohmann::json::parse(summary);
  const std::string first_line = r.output.substr(0, r.output.find('\n'));
  EXPECT_EQ(j["build"].get<std::string>(), first_line);
  std::filesystem::remove_all(dir);
}

TEST(Cli, SolveReplansOnAnIdentifiedMaterial) {
  // A parameter file as `fling identify` writes it, over the scene's own: a weaker cable, more drag.
  const std::string dir = ::testing::TempDir() + "fling_material_" + std::to_string(getpid());
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "/identified.json") << R"({"parameters": {"cable": 5000, "damping": 0.3}, "standard_errors": {}})";
  const CliRun s = run("solve " + kScenes + "pendulum_hit_1.json --material " + dir + "/identified.json --out " + dir +
                       "/plan --quiet --refine 1");
  ASSERT_EQ(s.code, 0) << s.output;
  const nlohmann::json summary = nlohmann::json::parse(std::ifstream(dir + "/plan/summary.json"));
  const CliRun nominal = run("solve " + kScenes + "pendulum_hit_1.json --out " + dir + "/nominal --quiet --refine 1");
  ASSERT_EQ(nominal.code, 0) << nominal.output;
  const nlohmann::json plain = nlohmann::json::parse(std::ifstream(dir + "/nominal/summary.json"));
  EXPECT_NE(summary["objective"], plain["objective"]) << "the material must reach the model";
  std::ofstream(dir + "/bad.json") << R"({"parameters": {"stifness": 2}})";
  const CliRun bad = run("solve " + kScenes + "pendulum_hit_1.json --material " + dir + "/bad.json --out " + dir + "/bad --quiet");
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.output.find(dir + "/bad.json"), std::string::npos) << bad.output;
  EXPECT_NE(bad.output.find("stifness"), std::string::npos) << bad.output;
  std::filesystem::remove_all(dir);
}

TEST(Cli, CheckReportsTheScene) {
  const CliRun r = run("check " + kScenes + "pendulum_swing.json");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("1 nodes, 0 tets"), std::string::npos) << r.output;
}

TEST(Cli, BadSceneIsOneLineNamingFileAndField) {
  const auto path = std::filesystem::temp_directory_path() / ("fling_cli_bad.json_" + std::to_string(::getpid()));
  std::ofstream(path) << R"({"object": {"point_mass": {"mass": -1, "position": [0, 0, 0]}}})";
  const CliRun r = run("check " + path.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find(path.string() + ": /object/point_mass/mass = -1: must be positive"), std::string::npos)
      << r.output;
  EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
}

TEST(Cli, ExplicitEulerBlowsUpWithNonZeroExit) {
  const auto dir = std::filesystem::temp_directory_path() / ("fling_cli_explicit_" + std::to_string(::getpid()));
  const CliRun r = run("simulate " + kScenes + "rod_swing.json --explicit -q --out " + dir.string());
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("blew up"), std::string::npos) << r.output;
}

}  // namespace

namespace {

TEST(Cli, RobotSceneWritesRobotFramesAndTheControlsUsed) {
  const auto dir = std::filesystem::temp_directory_path() / ("fling_cli_yumi_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  const CliRun r = run("simulate " + kScenes + "yumi_rod_wave.json --steps 4 -q --out " + dir.string());
  ASSERT_EQ(r.code, 0) << r.output;
  for (const char* f : {"robot.pvd", "robot_0004.vtp", "robot_frames.csv", "controls.csv", "mesh.pvd"})
    EXPECT_TRUE(std::filesystem::exists(dir / f)) << f;
  // controls.csv: u before t = 0 and u_0 … u_3, equal to the scene's CSV at those times (it has a row every h).
  std::ifstream used(dir / "controls.csv"), given(kScenes + "yumi_rod_wave.csv");
  std::string a, b;
  std::getline(given, b);  // the comment line
  std::getline(used, a);
  std::getline(given, b);
  EXPECT_EQ(a, b);  // same header
  for (int k = 0; k <= 4; ++k) {
    ASSERT_TRUE(std::getline(used, a) && std::getline(given, b));
    const double ua = std::stod(a.substr(a.find(',') + 1)), ub = std::stod(b.substr(b.find(',') + 1));
    EXPECT_NEAR(ua, ub, 1e-12) << "row " << k;
  }
  EXPECT_FALSE(std::getline(used, a)) << "one row per frame";
}

TEST(Cli, ControlsWithoutARobotAreAnError) {
  const CliRun r = run("simulate " + kScenes + "rod_swing.json --controls " + kScenes + "yumi_rod_wave.csv -q");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("--controls"), std::string::npos) << r.output;
}

}  // namespace

namespace {

TEST(Cli, SolvePendulumHitsItsTargetAndOutputsAgree) {
  const auto dir = std::filesystem::temp_directory_path() / ("fling_cli_solve_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  const CliRun r = run("solve " + kScenes + "pendulum_hit_1.json -q --out " + dir.string());
  ASSERT_EQ(r.code, 0) << r.output;
  const nlohmann::json s = nlohmann::json::parse(std::ifstream(dir / "summary.json"));
  EXPECT_TRUE(s["converged"].get<bool>()) << s.dump(2);
  EXPECT_LT(s["task"][0]["distance"].get<double>(), 1e-3);
  EXPECT_LT(s["objective"].get<double>(), s["initial_objective"].get<double>());
  EXPECT_EQ(s["linear_solver"], "eigen_ldlt");  // what `automatic` resolved to for a 3-dof system
  EXPECT_TRUE(s["joint_limits"]["within_limits"].get<bool>()) << s["joint_limits"].dump();
  EXPECT_GT(s["joint_limits"]["min_position_margin"].get<double>(), 0.0);
  // A fresh rollout of the written controls reproduces the solve (Newton's rollouts are that rollout).
  EXPECT_TRUE(s["replay"]["reproduced"].get<bool>()) << s["replay"].dump();
  EXPECT_EQ(s["replay"]["max_state_difference"].get<double>(), 0.0);
  // The same joint trajectory at h/2: the same task terms at the same times, near (the time discretization's
  // error: 0.2 mm measured) but not at the coarse states.
  const nlohmann::json& fine = s["refined"];
  ASSERT_TRUE(fine["ok"].get<bool>()) << fine.dump();
  EXPECT_EQ(fine["factor"], 2);
  EXPECT_NEAR(fine["time_step"].get<double>(), 0.5 / 90, 1e-15);  // the scene's h = 1/90 s
  ASSERT_EQ(fine["task"].size(), s["task"].size());
  EXPECT_EQ(fine["task"][0]["name"], s["task"][0]["name"]);
  EXPECT_EQ(fine["task"][0]["step"].get<int>(), 2 * s["task"][0]["step"].get<int>());
  EXPECT_GT(fine["max_state_difference"].get<double>(), 1e-6);
  EXPECT_LT(fine["max_state_difference"].get<double>(), 5e-3);
  EXPECT_LT(fine["task"][0]["distance"].get<double>(), 5e-3);
  // convergence.csv: one row per logged iteration, the last objective = summary's.
  std::ifstream csv(dir / "convergence.csv");
  std::string line, last;
  int rows = -1;
  while (std::getline(csv, line)) ++rows, last = line;
  EXPECT_EQ(rows, s["iterations"].get<int>() + 1);
  const double last_objective = std::stod(last.substr(last.find(',') + 1));
  EXPECT_NEAR(last_objective, s["objective"].get<double>(), 1e-12 * std::abs(last_objective));
  for (const char* f : {"controls.csv", "mesh.pvd", "robot.pvd", "states.csv"}) EXPECT_TRUE(std::filesystem::exists(dir / f)) << f;
  // The solved controls re-evaluate to the same objective.
  const CliRun e = run("evaluate " + kScenes + "pendulum_hit_1.json --controls " + (dir / "controls.csv").string());
  ASSERT_EQ(e.code, 0) << e.output;
  const double evaluated = std::stod(e.output.substr(e.output.find("objective,") + 10));
  EXPECT_NEAR(evaluated, s["objective"].get<double>(), 1e-9 * std::abs(evaluated));
}

TEST(Cli, CtrlCEndsASolveAndStillWritesTheBestIterate) {
  const auto dir = std::filesystem::temp_directory_path() / ("fling_cli_interrupt_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  int fds[2];
  ASSERT_EQ(pipe(fds), 0);
  const std::string scene = kScenes + "whip_1.json";
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    dup2(fds[1], STDOUT_FILENO);
    dup2(fds[1], STDERR_FILENO);
    close(fds[0]);
    execl(FLING_CLI_PATH, FLING_CLI_PATH, "solve", scene.c_str(), "--out", dir.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  close(fds[1]);
  // Read the progress; once the first iteration is reported, send SIGINT as a terminal's Ctrl-C does.
  std::string output;
  bool sent = false;
  std::array<char, 256> buffer{};
  for (ssize_t n; (n = read(fds[0], buffer.data(), buffer.size())) > 0;) {
    output.append(buffer.data(), static_cast<size_t>(n));
    if (!sent && output.find("iter   1") != std::string::npos) sent = kill(pid, SIGINT) == 0;
  }
  close(fds[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(sent) << output;
  ASSERT_TRUE(WIFEXITED(status)) << "killed by the signal instead of stopping: " << output;
  EXPECT_EQ(WEXITSTATUS(status), 1) << output;  // not converged
  EXPECT_NE(output.find("interrupted"), std::string::npos) << output;
  const nlohmann::json s = nlohmann::json::parse(std::ifstream(dir / "summary.json"));
  EXPECT_EQ(s["status"], "interrupted");
  EXPECT_GE(s["iterations"].get<int>(), 1);
  EXPECT_LT(s["objective"].get<double>(), s["initial_objective"].get<double>());
  for (const char* f : {"controls.csv", "joint_trajectory.json", "convergence.csv", "mesh.pvd"}) {
    EXPECT_TRUE(std::filesystem::exists(dir / f)) << f;
  }
}

TEST(Cli, SolveWritesARosJointTrajectoryThatAgreesWithControlsCsv) {
  const auto dir = std::filesystem::temp_directory_path() / ("fling_cli_ros_" + std::to_string(getpid()));
  std::filesystem::remove_all(dir);
  const CliRun r = run("solve " + kScenes + "pendulum_hit_1.json --solver ddp -q --out " + dir.string());
  ASSERT_EQ(r.code, 0) << r.output;
  const nlohmann::json s = nlohmann::json::parse(std::ifstream(dir / "summary.json"));
  EXPECT_TRUE(s["converged"].get<bool>()) << s.dump(2);
  // DDP's forward pass starts each step as rollout() does: a fresh rollout of the written controls is the
  // solve's own trajectory, bit for bit.
  EXPECT_TRUE(s["replay"]["reproduced"].get<bool>()) << s["replay"].dump();
  EXPECT_EQ(s["replay"]["max_state_difference"].get<double>(), 0.0);
  EXPECT_EQ(s["replay"]["objective"].get<double>(), s["objective"].get<double>());
  const fling::JointTrajectory csv = fling::read_joint_trajectory_csv((dir / "controls.csv").string());
  const nlohmann::json ros = nlohmann::json::parse(std::ifstream(dir / "joint_trajectory.json"));
  ASSERT_EQ(ros["joint_names"].get<std::vector<std::string>>(), csv.joint_names);
  ASSERT_EQ(ros["points"].size(), static_cast<size_t>(csv.num_samples()));
  ASSERT_EQ(csv.num_samples(), 61);  // u_{-1} at t = 0, then the 60 steps
  const double h = csv.times[1] - csv.times[0];
  for (int i = 0; i < csv.num_samples(); ++i) {
    const nlohmann::json& p = ros["points"][i];
    const double t = p["time_from_start"]["sec"].get<double>() + 1e-9 * p["time_from_start"]["nanosec"].get<double>();
    EXPECT_NEAR(t, csv.times[i], 1e-9) << i;
    const auto q = p["positions"].get<std::vector<double>>();
    const auto v = p["velocities"].get<std::vector<double>>();
    for (int j = 0; j < csv.num_joints(); ++j) {
      EXPECT_NEAR(q[j], csv.positions(i, j), 1e-12) << i << " " << j;
      if (i > 0 && i + 1 < csv.num_samples()) {  // central differences of the positions
        EXPECT_NEAR(v[j], (csv.positions(i + 1, j) - csv.positions(i - 1, j)) / (2 * h), 1e-9) << i << " " << j;
      }
    }
  }
  EXPECT_EQ(ros["points"][0]["velocities"], nlohmann::json(std::vector<double>(7, 0.0)));  // starts at rest
  // The summary's iteration count and objective agree with the convergence log.
  std::ifstream log(dir / "convergence.csv");
  std::string line, last;
  int rows = -1;
  while (std::getline(log, line)) ++rows, last = line;
  EXPECT_EQ(rows, s["iterations"].get<int>() + 1);
  EXPECT_NEAR(std::stod(last.substr(last.find(',') + 1)), s["objective"].get<double>(), 1e-12 * s["objective"].get<double>());
  std::filesystem::remove_all(dir);
}

TEST(Cli, SolvePendulumWithIpoptMeetsTheDynamicsAndReportsItsStatus) {
  const auto dir = std::filesystem::temp_directory_path() / ("fling_cli_solve_ipopt_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  const CliRun r = run("solve " + kScenes + "pendulum_hit_1.json --solver ipopt -q --out " + dir.string());
  ASSERT_EQ(r.code, 0) << r.output;
  const nlohmann::json s = nlohmann::json::parse(std::ifstream(dir / "summary.json"));
  EXPECT_EQ(s["solver"], "ipopt");
  EXPECT_EQ(s["ipopt"]["status"], "SUCCESS") << s.dump(2);
  EXPECT_EQ(s["status"], "converged_gradient");
  EXPECT_LT(s["ipopt"]["rollout_state_distance"].get<double>(), 1e-8);
  EXPECT_LT(s["ipopt"]["final_constraint_violation"].get<double>(), 1e-8);
  EXPECT_LT(s["task"][0]["distance"].get<double>(), 1e-3);
  EXPECT_NEAR(s["ipopt"]["collocation_objective"].get<double>(), s["objective"].get<double>(), 1e-8 * s["objective"].get<double>());
  std::ifstream csv(dir / "convergence.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_NE(header.find("constraint_violation,constraint_violation_norm,dual_infeasibility"), std::string::npos) << header;
  for (const char* f : {"controls.csv", "mesh.pvd", "robot.pvd", "states.csv"}) EXPECT_TRUE(std::filesystem::exists(dir / f)) << f;
}

// pendulum_hit_4 sets "ipopt_hessian": "full" and "ipopt": {"max_iter": 3000}; the command line wins over both.
TEST(Cli, IpoptTakesTheScenesHessianAndTheCommandLinesIterationCap) {
  const auto dir = std::filesystem::temp_directory_path() / ("fling_cli_ipopt_scene_settings_" + std::to_string(::getpid()));
  const auto solve = [&](const std::string& flags) {
    std::filesystem::remove_all(dir);
    const CliRun r = run("solve " + kScenes + "pendulum_hit_4.json --solver ipopt -q --max-iterations 2 " + flags +
                         " --out " + dir.string());
    EXPECT_EQ(r.code, 1) << r.output;  // not converged in 2 iterations: results written, exit code 1
    return nlohmann::json::parse(std::ifstream(dir / "summary.json"));
  };
  const nlohmann::json scene_settings = solve("");
  EXPECT_EQ(scene_settings["ipopt"]["hessian"], "exact");
  EXPECT_EQ(scene_settings["ipopt"]["proximal_initial"], 1.0);
  EXPECT_EQ(scene_settings["iterations"], 2);
  EXPECT_EQ(scene_settings["status"], "max_iterations");
  EXPECT_EQ(solve("--hessian gauss_newton")["ipopt"]["hessian"], "gauss_newton");
  std::filesystem::remove_all(dir);
}

TEST(Cli, UnknownIpoptOptionIsOneLineNamingIt) {
  const CliRun r = run("solve " + kScenes + "pendulum_hit_1.json --solver ipopt -q --ipopt-option tolerance=1 --out " +
                       (std::filesystem::temp_directory_path() / ("fling_cli_bad_ipopt_" + std::to_string(::getpid()))).string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("--ipopt-option"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("tolerance=1"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("unknown Ipopt option"), std::string::npos) << r.output;
  EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
}

TEST(Cli, StrainRateDampingIsSolvedAndRefusedByNameWhereItIsNotSupported) {
  const std::string out =
      (std::filesystem::temp_directory_path() / ("fling_cli_strain_rate_" + std::to_string(::getpid()))).string();
  const std::string scene = kScenes + "whip_1_damped.json";
  for (const std::string flags : {"--solver ipopt"}) {
    const CliRun r = run("solve " + scene + " -q --max-iterations 1 " + flags + " --out " + out);
    EXPECT_EQ(r.code, 2) << flags << ": " << r.output;
    EXPECT_NE(r.output.find(scene + ": /object/material/strain_rate_viscosity = 200: "), std::string::npos)
        << flags << ": " << r.output;
    EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
  }
  // Newton solves it, with the exact Hessian too, and iLQR and DDP.
  for (const std::string solver : {"--hessian adaptive", "--hessian full", "--solver ilqr", "--solver ddp"}) {
    const CliRun r = run("solve " + scene + " -q --max-iterations 4 " + solver + " --out " + out);
    EXPECT_TRUE(r.code == 0 || r.code == 1) << r.output;  // 1: the iteration cap, not an error
    const nlohmann::json summary = nlohmann::json::parse(std::ifstream(out + "/summary.json"));
    EXPECT_LT(summary["objective"].get<double>(), summary["initial_objective"].get<double>()) << summary.dump();
  }
}

TEST(Cli, EvaluatePrintsTermsAndTheGradient) {
  const CliRun e = run("evaluate " + kScenes + "pendulum_hit_1.json --gradient");
  ASSERT_EQ(e.code, 0) << e.output;
  EXPECT_NE(e.output.find("term,hit,"), std::string::npos) << e.output;
  EXPECT_NE(e.output.find("step,time,joint,dO_du"), std::string::npos);
  EXPECT_EQ(std::count(e.output.begin(), e.output.end(), '\n'), 1 + 3 + 1 + 60 * 7) << e.output.substr(0, 400);
}

}  // namespace

namespace {

TEST(Cli, EveryWritesEveryNthFrameOfTheSeriesAndTheLast) {
  const auto dir = std::filesystem::temp_directory_path() / ("fling_cli_every_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  const CliRun r = run("simulate " + kScenes + "pendulum_swing.json --steps 53 --every 10 --quiet --out " + dir.string());
  ASSERT_EQ(r.code, 0) << r.output;
  int vtu = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) vtu += entry.path().extension() == ".vtu";
  EXPECT_EQ(vtu, 7);  // frames 0, 10, …, 50 and the last, 53
  EXPECT_TRUE(std::filesystem::exists(dir / "mesh_0053.vtu"));
  EXPECT_FALSE(std::filesystem::exists(dir / "mesh_0001.vtu"));
  std::ifstream states(dir / "states.csv");
  int lines = 0;
  for (std::string line; std::getline(states, line);) ++lines;
  EXPECT_EQ(lines, 1 + 54);  // the CSV keeps every state
  EXPECT_NE(run("simulate " + kScenes + "pendulum_swing.json --every 0 --out " + dir.string()).code, 0);
  std::filesystem::remove_all(dir);
}

TEST(Cli, ControlRunsMpcOnAPushedPlantAndAccountsForItsLatency) {
  const auto dir = std::filesystem::temp_directory_path() / ("fling_cli_control_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  const CliRun solve = run("solve " + kScenes + "pendulum_hit_1.json --quiet --out " + (dir / "plan").string());
  ASSERT_EQ(solve.code, 0) << solve.output;
  const auto plant = dir / "pushed.json";
  std::ofstream(plant) << R"({"name": "pushed", "refine": 2,
    "disturbances": [{"nodes": [0], "time": 0.3333333333333333, "impulse": [0, -0.009, 0]}]})";
  const std::string common = "control " + kScenes + "pendulum_hit_1.json --plan " + (dir / "plan").string() + " --plant " +
                             plant.string() + " --quiet";
  const CliRun open = run(common + " --controller open_loop --out " + (dir / "open").string());
  ASSERT_EQ(open.code, 0) << open.output;
  const CliRun mpc = run(common + " --controller mpc --tick 0.022222222222222223 --latency 0.02 --out " + (dir / "mpc").string());
  ASSERT_EQ(mpc.code, 0) << mpc.output;
  const nlohmann::json o = nlohmann::json::parse(std::ifstream(dir / "open" / "summary.json"));
  const nlohmann::json m = nlohmann::json::parse(std::ifstream(dir / "mpc" / "summary.json"));
  EXPECT_EQ(m["status"], "ok");
  EXPECT_EQ(m["controller"]["kind"], "mpc");
  EXPECT_NEAR(m["plant"]["disturbances"][0]["velocity_change"][1].get<double>(), -0.2, 1e-12);
  EXPECT_LT(m["task"][0]["distance"].get<double>(), 0.3 * o["task"][0]["distance"].get<double>());
  ASSERT_GT(m["ticks"].size(), 5u);
  for (const auto& t : m["ticks"]) EXPECT_DOUBLE_EQ(t["applied_at"].get<double>(), t["time"].get<double>() + 0.02);
  EXPECT_NEAR(m["real_time_factor"]["max"].get<double>(), 0.02 / 0.022222222222222223, 1e-12);
  // ticks.csv: a header and a row per update; path.csv and predictions.csv beside it.
  std::ifstream ticks(dir / "mpc" / "ticks.csv");
  std::string line;
  size_t rows = 0;
  while (std::getline(ticks, line)) ++rows;
  EXPECT_EQ(rows, 1 + m["ticks"].size());
  EXPECT_TRUE(std::filesystem::exists(dir / "mpc" / "path.csv"));
  EXPECT_TRUE(std::filesystem::exists(dir / "mpc" / "predictions.csv"));
  EXPECT_TRUE(std::filesystem::exists(dir / "mpc" / "command.csv"));
  const CliRun bad = run(common + " --latency soon --out " + (dir / "bad").string());
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.output.find("--latency = soon"), std::string::npos) << bad.output;
  std::filesystem::remove_all(dir);
}

}  // namespace
