// SPDX-License-Identifier: MIT
// `fling control`: a command-line shell over fling::run_closed_loop.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "commands.hpp"
#include "fling/api/closed_loop.hpp"
#include "fling/core/error.hpp"

namespace fling::cli {
namespace {

struct ControlArgs {
  std::string scene, plan, plant, out = "out/control";
  std::string controller = "mpc";
  std::optional<double> tick;  ///< unset: the scene's "control" section, else its defaults
  std::optional<int> iterations;
  std::optional<double> time_budget;
  std::string latency = "wall";
  std::string gains = "ddp";
  double gains_lambda = ControllerSettings{}.gains_lambda;
  int refine = 0;
  std::string markers;
  double observer_energy = ControllerSettings{}.observer_energy;
  bool quiet = false;
};

void run_control(const ControlArgs& a) {
  const Scene scene = closed_loop_scene(a.scene);
  const std::string csv = (std::filesystem::path(a.plan) / "controls.csv").string();
  FLING_CHECK(std::filesystem::exists(csv), csv, "--plan", a.plan, "the plan folder has no controls.csv (a `fling solve` result folder)");
  const MatX plan = controls_at_steps(scene, commanded_from_csv(scene, csv));
  PlantSpec plant = read_plant(a.plant);
  if (a.refine > 0) plant.refine = a.refine;
  ControllerSettings s = controller_defaults(scene);
  s.kind = parse_controller(a.controller, "--controller");
  if (a.tick) s.tick = *a.tick;
  if (a.iterations) s.iterations = *a.iterations;
  if (a.time_budget) s.time_budget = *a.time_budget;
  s.set_latency(a.latency);
  FLING_CHECK(a.gains == "ddp" || a.gains == "ilqr", "", "--gains", a.gains, "expected ddp or ilqr");
  s.second_order = a.gains == "ddp";
  s.gains_lambda = a.gains_lambda;
  if (!a.markers.empty()) s.markers = read_markers_csv(a.markers), s.markers_file = a.markers;
  s.observer_energy = a.observer_energy;
  const ClosedLoopRun run = run_closed_loop(scene, plan, plant, s, [&](const TickRecord& t) {
    if (a.quiet || s.kind != ControllerKind::mpc) return;
    std::fprintf(stderr, "  tick at t = %.3f s: %d its (%s), %.1f ms (%.1f CPU ms), in force at %.4f s, objective %.4e\n",
                 t.time, t.iterations, t.status.c_str(), 1e3 * t.compute_seconds, 1e3 * t.cpu_seconds, t.applied_at, t.objective);
  });
  write_closed_loop_folder(a.out, scene, run);
  std::printf("%s on %s under %s: %s (%zu updates, real-time factor max %.2f mean %.2f; %.2f s, %.2f CPU s); results in %s/\n",
              scene.spec.name.c_str(), run.plant.spec.name.c_str(), std::string(to_string(s.kind)).c_str(),
              run.ok ? "ok" : run.failure.c_str(), run.ticks.size(), run.max_real_time_factor(), run.mean_real_time_factor(),
              run.seconds, run.cpu_seconds, a.out.c_str());
  for (const TaskMetric& m : run.task) {
    if (m.kind == "velocity") std::printf("  %-12s speed %.4f m/s at t = %.3f s\n", m.name.c_str(), m.speed, m.time);
    else std::printf("  %-12s miss %.3e m at t = %.3f s\n", m.name.c_str(), m.distance, m.time);
  }
  if (!run.ok) set_exit_code(1);
}

}  // namespace

void add_control(CLI::App& app) {
  auto a = std::make_shared<ControlArgs>();
  CLI::App* cmd = app.add_subcommand("control", "Run a plan on a plant in closed loop: DDP feedback gains or model-predictive control");
  cmd->add_option("scene", a->scene, "scene file (.json): the model the plan was made on")->required();
  cmd->add_option("--plan", a->plan, "a plan's result folder (its controls.csv)")->required();
  cmd->add_option("--plant", a->plant, "plant file (.json): mismatch, tracking, disturbances (docs/robustness.md)")->required();
  cmd->add_option("--controller", a->controller, "open_loop, feedback (DDP's gains at every step) or mpc")->capture_default_str();
  cmd->add_option("--tick", a->tick, "MPC: seconds between re-plans, a multiple of h (default: the scene's control.tick, else h)");
  cmd->add_option("--iterations", a->iterations, "MPC: Gauss-Newton iterations per re-plan (default: the scene's, else 1)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--time-budget", a->time_budget, "MPC: seconds per re-plan, 0: only --iterations (default: the scene's, else 0)");
  cmd->add_option("--latency", a->latency,
                  "an update's latency: its measured wall time (wall), its thread's CPU time (cpu), or a fixed time, s")
      ->capture_default_str();
  cmd->add_option("--gains", a->gains, "feedback: ddp or ilqr")->capture_default_str();
  cmd->add_option("--gains-lambda", a->gains_lambda, "feedback: λ added to Q_uu (larger: gentler gains)")->capture_default_str();
  cmd->add_option("--markers", a->markers, "markers CSV (name,x,y,z or name,node): the controller sees only these, with the plant's noise");
  cmd->add_option("--observer-energy", a->observer_energy, "with --markers: the prior energy scale e of the state estimate, J (larger trusts the markers more)")
      ->capture_default_str();
  cmd->add_option("--refine", a->refine, "the plant runs at h/N (default: the plant file's)")->check(CLI::PositiveNumber);
  cmd->add_option("--out,-o", a->out, "output folder")->capture_default_str();
  cmd->add_flag("--quiet,-q", a->quiet, "no progress output");
  cmd->callback([a] { run_control(*a); });
}

}  // namespace fling::cli
