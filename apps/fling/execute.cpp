// SPDX-License-Identifier: MIT
// `fling execute` and `fling correct`: command-line shells over fling::execute_plan, fling::correct_plan (a
// simulated plant) and fling::TrialCorrector with its state on disk (a robot's throws, one call each).
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "commands.hpp"
#include "fling/api/correct_plan.hpp"
#include "fling/api/corrector_files.hpp"
#include "fling/api/execute_plan.hpp"
#include "fling/api/trial_recording.hpp"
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
  double rate = 0;
  std::string markers;
  double capture_rate = 100;
  int trial = 0;
  std::string state, measured;
  std::string record, robot_markers;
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
  PlanExecution e = execute_plan(scene, commanded_from_csv(scene, plan_csv(args.plan)), plant_of(args), args.trial, args.lead);
  if (!args.markers.empty() && e.run.ok) capture_execution(e, args.markers, args.capture_rate);
  write_execution_folder(args.out, scene, e);
  if (!args.record.empty()) {
    FLING_CHECK(!args.markers.empty() && !args.robot_markers.empty(), "", "--record", args.record,
                "a recording needs the object's markers (--markers) and the robot's (--robot-markers)");
    const std::vector<Marker> object = locate_markers(scene.mesh, read_markers_csv(args.markers), args.markers);
    const std::vector<RobotMarker> robot = read_robot_markers_csv(args.robot_markers, *scene.robot);
    const CommandedTrajectory sent = advanced(commanded_from_csv(scene, plan_csv(args.plan)), args.lead);
    write_trial_recording(args.record, scene, record_execution(e, scene, sent, object, robot, args.trial));
    std::printf("recorded as a lab would hand it over (markers.csv, encoders.csv, command.csv; truth.json apart) in %s/\n",
                args.record.c_str());
  }
  std::printf("%s on %s: %s (plant h = %g s, %.2f s, %.2f CPU s); results in %s/\n", scene.spec.name.c_str(),
              e.plant.spec.name.c_str(), e.run.ok ? "ok" : e.run.failure.c_str(), e.plant.scene->spec.time_step, e.run.seconds,
              e.cpu_seconds, args.out.c_str());
  print_misses("plant", e.observations, e.run.measured);
  print_misses("model", e.observations, e.model.observed);
  if (!e.run.ok) set_exit_code(1);
}

CorrectSettings correct_settings(const ExecuteArgs& args) {
  CorrectSettings settings;
  settings.trials = args.trials;
  settings.tolerance = args.tolerance;
  settings.lambda = args.lambda;
  settings.lead = args.lead;
  settings.rate = args.rate;
  return settings;
}

void print_trial(const TrialRecord& t) {
  std::fprintf(stderr, "  trial %d%s: %s", t.trial, t.trial == 0 ? " (open loop)" : "", t.ok ? "" : "failed");
  if (t.ok) std::fprintf(stderr, "max position miss %.3e m, Φ %.4e", t.max_position_miss, t.measured_objective);
  std::fprintf(stderr, "%s\n", t.accepted ? "" : "  (rejected: the next step is held to a quarter of this one)");
}

/// On a simulated plant: the whole loop (its state in --state too, when given).
void run_correct_on_plant(const Scene& scene, const ExecuteArgs& args) {
  const MatX U0 = controls_at_steps(scene, commanded_from_csv(scene, plan_csv(args.plan)));
  const CorrectSettings settings = correct_settings(args);
  const PlanCorrection c = correct_plan(scene, U0, plant_of(args), settings, [&](const CorrectionTrial& t, const CorrectorState& s) {
    if (!args.state.empty()) write_corrector_state(args.state, scene, StoredCorrection{settings, s, {}});
    if (!args.quiet) print_trial(t);
  });
  write_correction_folder(args.out, scene, c);
  std::printf("%s on %s: %zu trials, best %d, max position miss %.3e m → %.3e m (%.2f CPU s); results in %s/\n",
              scene.spec.name.c_str(), c.plant.spec.name.c_str(), c.trials.size(), c.best_trial,
              c.trials.front().max_position_miss, c.trials[c.best_trial].max_position_miss, c.cpu_seconds, args.out.c_str());
}

/// On a robot: one call per throw. The first call (no state yet) starts from --plan; with --measured it
/// records that throw (the plan's own, trial 0), without it writes trial_0/ for the robot to run first.
void run_correct_from_files(const Scene& scene, const ExecuteArgs& args, const std::vector<std::string>& given) {
  std::optional<MatX> plan;
  if (!args.plan.empty()) plan = controls_at_steps(scene, commanded_from_csv(scene, plan_csv(args.plan)));
  const StoredCorrection c = advance_correction(scene, args.state, plan, correct_settings(args), given, args.measured);
  if (!args.measured.empty() && !args.quiet) print_trial(c.state.trials.back());
  const TrialRecord& best = c.state.trials.empty() ? c.state.next : c.state.trials[static_cast<size_t>(c.state.best_trial)];
  if (c.state.finished)
    std::printf("%s: correction finished after %zu trials; best trial %d (max position miss %.3e m): %s/trial_%d/\n",
                scene.spec.name.c_str(), c.state.trials.size(), best.trial, best.max_position_miss, args.state.c_str(), best.trial);
  else
    std::printf("%s: send %s/trial_%d/joint_trajectory.json (or command.csv: %g Hz%s) to the robot next, then `fling correct %s "
                "--state %s --measured TRIAL_DIR`\n", scene.spec.name.c_str(), args.state.c_str(), c.state.next.trial,
                c.settings.rate > 0 ? c.settings.rate : 1 / scene.spec.time_step,
                c.settings.lead > 0 ? ", sent early by the lead" : "", args.scene.c_str(), args.state.c_str());
}

void add_common(CLI::App* cmd, ExecuteArgs& args) {
  cmd->add_option("scene", args.scene, "scene file (.json): the model the plan was made on")->required();
  cmd->add_option("--plan", args.plan, "a plan's result folder (its controls.csv)");
  cmd->add_option("--plant", args.plant, "plant file (.json): what reality differs in (docs/robustness.md)");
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
  cmd->get_option("--plan")->required();
  cmd->get_option("--plant")->required();
  cmd->add_option("--trial", args->trial, "the trial's number: the plant's noise is drawn from its seed + this")
      ->check(CLI::NonNegativeNumber)->capture_default_str();
  cmd->add_option("--markers", args->markers,
                  "markers CSV: also write the plant's motion capture of them (motion.csv, the plant's noise) for `fling identify`");
  cmd->add_option("--capture-rate", args->capture_rate, "motion capture rate, Hz")->capture_default_str()->check(CLI::PositiveNumber);
  cmd->add_option("--record", args->record,
                  "also write what a lab would hand over of this throw to this folder: motion capture of --markers and "
                  "--robot-markers in the plant's \"recording\" frame, clock and rate, the encoder log, the command sent "
                  "(and truth.json, for tests)");
  cmd->add_option("--robot-markers", args->robot_markers, "markers on the robot (name,link,x,y,z), e.g. robots/yumi/gripper_markers.csv");
  cmd->add_option("--out,-o", args->out, "output folder")->capture_default_str();
  cmd->callback([args] { run_execute(*args); });
}

void add_correct(CLI::App& app) {
  auto args = std::make_shared<ExecuteArgs>();
  args->out = "out/correct";
  CLI::App* cmd = app.add_subcommand(
      "correct",
      "Correct a plan trial by trial from what is measured: on a robot one throw per call (--state DIR --measured TRIAL), or "
      "the whole loop on a simulated --plant");
  add_common(cmd, *args);
  cmd->add_option("--state", args->state,
                  "the corrector's folder: state.json and every trial's plan (trial_<k>/); kept between calls, one per throw");
  cmd->add_option("--measured", args->measured,
                  "what the robot's last throw measured: a trial folder with measured.json (`fling execute` or `fling ingest` "
                  "writes it) or the file");
  cmd->add_option("--trials", args->trials, "correction trials after the open-loop one")->check(CLI::PositiveNumber)->capture_default_str();
  cmd->add_option("--lambda", args->lambda, "initial Levenberg–Marquardt λ, relative to the mean |diagonal| of the Gauss–Newton Hessian")
      ->capture_default_str();
  cmd->add_option("--tolerance", args->tolerance, "stop once every position miss is at most this, m (0: run all trials)");
  cmd->add_option("--rate", args->rate, "--state: what the robot is sent is sampled at its controller's rate, Hz (default: the plan's steps)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--out,-o", args->out, "output folder (--plant)")->capture_default_str();
  cmd->callback([args, cmd] {
    const Scene scene = load_scene(args->scene);
    if (!args->plant.empty()) {
      FLING_CHECK(args->measured.empty(), "", "--measured", args->measured, "measurements come from the --plant: give one of them");
      FLING_CHECK(!args->plan.empty(), "", "--plan", "", "the plant runs a plan: give --plan DIR");
      run_correct_on_plant(scene, *args);
      return;
    }
    FLING_CHECK(!args->state.empty(), "", "--state", "", "give --plant PLANT.json (a simulated plant) or --state DIR (a robot's throws)");
    std::vector<std::string> given;
    for (const char* option : {"--trials", "--lambda", "--tolerance", "--lead", "--rate"})
      if (cmd->count(option) > 0) given.push_back(option);
    run_correct_from_files(scene, *args, given);
  });
}

}  // namespace fling::cli
