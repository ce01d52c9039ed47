// SPDX-License-Identifier: MIT
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "commands.hpp"
#include "results.hpp"
#include "fling/scene/scene.hpp"
#include "fling/sim/explicit_euler.hpp"
#include "fling/core/error.hpp"

namespace fling::cli {
namespace {

struct SimulateArgs {
  std::string scene;
  std::string controls;
  std::string out = "out/simulate";
  int steps = 0;
  bool explicit_euler = false;
  bool quiet = false;
};

void run_simulate(const SimulateArgs& args) {
  using clock = std::chrono::steady_clock;
  SceneSpec spec = read_scene(args.scene);
  if (args.steps > 0) spec.steps = args.steps;
  const Scene scene = build_scene(spec);
  const StepModel& model = *scene.model;
  const double h = spec.time_step;
  MatX controls;
  bool held = false;
  if (scene.has_robot()) {
    controls = scene_controls(scene, args.controls, held);
    if (held && !args.quiet) std::fprintf(stderr, "fling simulate: no controls given: the robot holds its initial configuration\n");
  } else if (!args.controls.empty()) {
    throw InputError(args.scene, "--controls", args.controls, "joint-angle controls need a scene with a \"robot\"");
  }
  const std::vector<VecX> anchors = scene.step_anchors(scene.has_robot() ? &controls : nullptr);
  if (!args.quiet)
    std::fprintf(stderr, "fling simulate: %s — %d nodes, %d tets, %s, h = %g s, %d steps, %s\n", spec.name.c_str(),
                 scene.mesh.num_nodes(), scene.mesh.num_tets(),
                 args.explicit_euler ? "explicit Euler" : spec.scheme.name.c_str(), h, spec.steps,
                 std::string(model.linear_solver_name()).c_str());

  const auto start = clock::now();
  std::vector<VecX> states;
  nlohmann::json summary;
  bool ok = true;
  if (args.explicit_euler) {
    const VecX& x0 = scene.initial_history[0];
    const ExplicitEulerResult r = explicit_euler_rollout(model.system(), x0, VecX::Zero(x0.size()), anchors, h, spec.damping);
    states = r.states;
    ok = !r.blew_up;
    summary["status"] = r.blew_up ? "blew_up" : "ok";
    if (r.blew_up) summary["blow_up_step"] = r.blow_up_step;
  } else {
    RolloutOptions options;
    const int report_every = std::max(1, spec.steps / 10);
    options.on_step = [&](int i, const StepData& data) {
      if (args.quiet || !((i + 1) % report_every == 0 || i + 1 == spec.steps)) return;
      const double elapsed = std::chrono::duration<double>(clock::now() - start).count();
      std::fprintf(stderr, "  step %4d/%d  t = %.3f s  Newton %2d  |g| = %.2e N  elapsed %.2f s  eta %.2f s\n", i + 1,
                   spec.steps, (i + 1) * h, data.iterations, data.residual_norm, elapsed,
                   elapsed / (i + 1) * (spec.steps - i - 1));
    };
    const Trajectory traj = rollout(model, scene.initial_history, anchors, options);
    int total_iterations = 0, max_iterations = 0;
    for (const StepRecord& r : traj.steps) {
      total_iterations += r.iterations;
      max_iterations = std::max(max_iterations, r.iterations);
    }
    ok = traj.ok();
    states = traj.states;
    summary["status"] = ok ? "ok" : "step_failed";
    if (!ok) summary["failure"] = traj.failure_message(h);
    const int done = static_cast<int>(traj.steps.size());
    summary["newton_iterations"] = {{"total", total_iterations},
                                    {"mean_per_step", done ? double(total_iterations) / done : 0.0},
                                    {"max_per_step", max_iterations}};
  }
  const double seconds = std::chrono::duration<double>(clock::now() - start).count();

  write_results(args.out, scene, states, controls, "simulate", {}, summary);
  if (scene.has_robot())
    summary["controls"] = held ? "held at the initial configuration" : (args.controls.empty() ? spec.controls_csv : args.controls);
  summary["scene"] = spec.name;
  summary["scene_file"] = args.scene;
  summary["integrator"] = args.explicit_euler ? "explicit_euler" : spec.scheme.name;
  summary["time_step"] = h;
  summary["damping"] = spec.damping;
  summary["steps_requested"] = spec.steps;
  summary["steps_done"] = static_cast<int>(states.size()) - 1;
  summary["nodes"] = scene.mesh.num_nodes();
  summary["tets"] = scene.mesh.num_tets();
  summary["linear_solver"] = std::string(model.linear_solver_name());
  summary["seconds"] = seconds;
  summary["ms_per_step"] = states.size() > 1 ? 1e3 * seconds / (states.size() - 1) : 0.0;
  summary["equilibrium_iterations"] = scene.equilibrium_iterations;
  std::ofstream(args.out + "/summary.json") << summary.dump(2) << "\n";

  std::printf("%s: %s, %d/%d steps in %.3f s (%.2f ms/step); results in %s/ (index.html, mesh.pvd%s, states.csv, summary.json)\n",
              spec.name.c_str(), ok ? "ok" : summary.value("failure", std::string("blew up")).c_str(),
              static_cast<int>(states.size()) - 1, spec.steps, seconds,
              states.size() > 1 ? 1e3 * seconds / (states.size() - 1) : 0.0, args.out.c_str(),
              scene.has_robot() ? ", robot.pvd, controls.csv" : "");
  if (!ok) set_exit_code(1);
}

}  // namespace

void add_simulate(CLI::App& app) {
  auto args = std::make_shared<SimulateArgs>();
  CLI::App* cmd = app.add_subcommand("simulate", "Simulate a scene forward and write ParaView and CSV output");
  cmd->add_option("scene", args->scene, "scene file (.json)")->required();
  cmd->add_option("--out,-o", args->out, "output folder")->capture_default_str();
  cmd->add_option("--controls", args->controls, "joint trajectory CSV (time, one column per controlled joint)");
  cmd->add_option("--steps", args->steps, "override the scene's number of steps")->check(CLI::PositiveNumber);
  cmd->add_flag("--explicit", args->explicit_euler, "use explicit Euler (Eq. 2) instead: to see it blow up");
  cmd->add_flag("--quiet,-q", args->quiet, "no progress output");
  cmd->callback([args] { run_simulate(*args); });
}

}  // namespace fling::cli
