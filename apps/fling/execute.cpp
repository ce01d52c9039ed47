// SPDX-License-Identifier: MIT
// `fling execute` and `fling correct`: command-line shells over fling::execute_plan and fling::correct_plan.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "commands.hpp"
#include "fling/api/correct_plan.hpp"
#include "fling/api/execute_plan.hpp"
#include "fling/core/error.hpp"

namespace fling::cli {
namespace {

struct ExecuteArgs {
  std::string scene, plan, plant, out;
  int refine = 0;  ///< 0: the plant file's
  int trials = 3;
  double tolerance = 0;
  double lambda = CorrectSettings{}.lambda;
  double lead = 0;
  std::string markers;
  double capture_rate = 100;
  bool quiet = false;
};

std::string plan_csv(const std::string& dir) {
  const std::string path = (std::filesystem::path(dir) / "controls.csv").string();
  FLING_CHECK(std::filesystem::exists(path), path, "--plan", dir, "the plan folder has no controls.csv (a `fling solve` result folder)");
  return path;
}

PlantSpec plant_of(const ExecuteArgs& args) {
  PlantSpec p = read_plant(args.plant);
  if (args.refine > 0) p.refine = args.refine;
  return p;
}

void print_misses(const char* what, const std::vector<TaskObservation>& obs, const std::vector<VecX>& values) {
  for (size_t i = 0; i < obs.size() && i < values.size(); ++i)
    std::printf("  %-10s %-14s %-9s miss %.3e %s\n", what, obs[i].name.c_str(), obs[i].kind.c_str(),
                observation_miss(obs[i], values[i]), obs[i].kind == "velocity" ? "m/s" : "m");
}

void run_execute(const ExecuteArgs& args) {
  const Scene scene = load_scene(args.scene);
  PlanExecution e = execute_plan(scene, commanded_from_csv(scene, plan_csv(args.plan)), plant_of(args), 0, args.lead);
  if (!args.markers.empty() && e.run.ok) capture_execution(e, args.markers, args.capture_rate);
  write_execution_folder(args.out, scene, e);
  std::printf("%s on %s: %s (plant h = %g s, %.2f s, %.2f CPU s); results in %s/\n", scene.spec.name.c_str(),
              e.plant.spec.name.c_str(), e.run.ok ? "ok" : e.run.failure.c_str(), e.plant.scene->spec.time_step, e.run.seconds,
              e.cpu_seconds, args.out.c_str());
  print_misses("plant", e.observations, e.run.measured);
  print_misses("model", e.observations, e.model.observed);
  if (!e.run.ok) set_exit_code(1);
}

void run_correct(const ExecuteArgs& args) {
  const Scene scene = load_scene(args.scene);
  const MatX U0 = controls_at_steps(scene, commanded_from_csv(scene, plan_csv(args.plan)));
  CorrectSettings settings;
  settings.trials = args.trials;
  settings.tolerance = args.tolerance;
  settings.lambda = args.lambda;
  settings.lead = args.lead;
  const PlanCorrection c = correct_plan(scene, U0, plant_of(args), settings, [&](const CorrectionTrial& t) {
    if (args.quiet) return;
    std::fprintf(stderr, "  trial %d%s: max position miss %.3e m, Φ %.4e%s\n", t.trial, t.trial == 0 ? " (open loop)" : "",
                 t.max_position_miss, t.measured_objective, t.accepted ? "" : "  (rejected: the next step is held to a quarter of this one)");
  });
  write_correction_folder(args.out, scene, c);
  std::printf("%s on %s: %zu trials, best %d, max position miss %.3e m → %.3e m (%.2f CPU s); results in %s/\n",
              scene.spec.name.c_str(), c.plant.spec.name.c_str(), c.trials.size(), c.best_trial,
              c.trials.front().max_position_miss, c.trials[c.best_trial].max_position_miss, c.cpu_seconds, args.out.c_str());
}

void add_common(CLI::App* cmd, ExecuteArgs& args) {
  cmd->add_option("scene", args.scene, "scene file (.json): the model the plan was made on")->required();
  cmd->add_option("--plan", args.plan, "a plan's result folder (its controls.csv)")->required();
  cmd->add_option("--plant", args.plant, "plant file (.json): what reality differs in (docs/robustness.md)")->required();
  cmd->add_option("--refine", args.refine, "the plant runs at h/N (default: the plant file's, else 4)")->check(CLI::PositiveNumber);
  cmd->add_option("--lead", args.lead,
                  "send the plan this many seconds early (compensates a robot's known tracking delay; default 0)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_flag("--quiet,-q", args.quiet, "no progress output");
}

}  // namespace

void add_execute(CLI::App& app) {
  auto args = std::make_shared<ExecuteArgs>();
  args->out = "out/execute";
  CLI::App* cmd = app.add_subcommand("execute", "Run a plan on a mismatched plant: task metrics, measurements, the model's prediction");
  add_common(cmd, *args);
  cmd->add_option("--markers", args->markers,
                  "markers CSV: also write the plant's motion capture of them (motion.csv, the plant's noise) for `fling identify`");
  cmd->add_option("--capture-rate", args->capture_rate, "motion capture rate, Hz")->capture_default_str()->check(CLI::PositiveNumber);
  cmd->add_option("--out,-o", args->out, "output folder")->capture_default_str();
  cmd->callback([args] { run_execute(*args); });
}

void add_correct(CLI::App& app) {
  auto args = std::make_shared<ExecuteArgs>();
  args->out = "out/correct";
  CLI::App* cmd = app.add_subcommand("correct", "Correct a plan trial by trial on a plant from what is measured");
  add_common(cmd, *args);
  cmd->add_option("--trials", args->trials, "correction trials after the open-loop one")->check(CLI::PositiveNumber)->capture_default_str();
  cmd->add_option("--lambda", args->lambda, "initial Levenberg–Marquardt λ, relative to the mean |diagonal| of the Gauss–Newton Hessian")
      ->capture_default_str();
  cmd->add_option("--tolerance", args->tolerance, "stop once every position miss is at most this, m (0: run all trials)");
  cmd->add_option("--out,-o", args->out, "output folder")->capture_default_str();
  cmd->callback([args] { run_correct(*args); });
}

}  // namespace fling::cli
