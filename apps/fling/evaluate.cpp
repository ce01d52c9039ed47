// SPDX-License-Identifier: MIT
#include <algorithm>
#include <cstdio>
#include <map>
#include <memory>
#include <string>

#include "commands.hpp"
#include "fling/opt/linearization.hpp"
#include "fling/scene/scene_problem.hpp"

namespace fling::cli {
namespace {

struct EvaluateArgs {
  std::string scene;
  std::string controls;
  bool gradient = false;
};

void run_evaluate(const EvaluateArgs& args) {
  const Scene scene = load_scene(args.scene);
  const Objective objective = scene_objective(scene);
  const Problem problem = build_problem(scene, objective);
  bool held = false;
  const MatX U = scene_controls(scene, args.controls, held);
  Trajectory traj = simulate(problem, U, args.gradient);
  if (!traj.ok()) {
    std::printf("status,rollout_failed,%s\n", traj.failure_message(problem.time_step()).c_str());
    set_exit_code(1);
    return;
  }
  const TrajectoryRef t = trajectory_ref(problem, traj, U);
  std::vector<double> values;
  std::printf("objective,%.17g\n", objective_value(problem, t, &values));
  std::vector<std::pair<std::string, double>> by_name;
  for (size_t i = 0; i < values.size(); ++i) {
    auto it = std::find_if(by_name.begin(), by_name.end(), [&](const auto& p) { return p.first == problem.term_names[i]; });
    if (it == by_name.end()) by_name.emplace_back(problem.term_names[i], values[i]);
    else it->second += values[i];
  }
  for (const auto& [name, value] : by_name) std::printf("term,%s,%.17g\n", name.c_str(), value);
  if (!args.gradient) return;
  const VecX g = total_gradient(problem, traj, U);
  const std::vector<std::string> joints = controlled_names(*scene.robot);
  std::printf("step,time,joint,dO_du\n");
  for (int i = 0; i < problem.num_steps; ++i)
    for (int j = 0; j < problem.num_controls(); ++j)
      std::printf("%d,%.17g,%s,%.17g\n", i, (i + 1) * problem.time_step(), joints[j].c_str(),
                  g[i * problem.num_controls() + j]);
}

}  // namespace

void add_evaluate(CLI::App& app) {
  auto args = std::make_shared<EvaluateArgs>();
  CLI::App* cmd = app.add_subcommand("evaluate", "Print the objective (and each term, and optionally dO/dU) of a joint trajectory");
  cmd->add_option("scene", args->scene, "scene file (.json) with a robot and an objective")->required();
  cmd->add_option("--controls", args->controls, "joint trajectory CSV (default: the scene's controls, or hold)");
  cmd->add_flag("--gradient", args->gradient, "also print dO/du_i for every step and joint (adjoint method), as CSV");
  cmd->callback([args] { run_evaluate(*args); });
}

}  // namespace fling::cli
