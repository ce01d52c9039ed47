// SPDX-License-Identifier: MIT
// `fling simulate`: the command-line shell over fling::simulate_scene and write_simulation_folder.
#include <chrono>
#include <cstdio>
#include <memory>
#include <string>

#include "commands.hpp"
#include "fling/api/identify_scene.hpp"
#include "fling/api/result_folder.hpp"
#include "fling/io/output_file.hpp"
#include "fling/api/simulate_scene.hpp"
#include "fling/core/error.hpp"

namespace fling::cli {
namespace {

struct SimulateArgs {
  std::string scene;
  std::string controls;
  std::string out = "out/simulate";
  int steps = 0;
  bool explicit_euler = false;
  int every = 1;  ///< ParaView series: every N-th frame (and the last)
  bool quiet = false;
  std::string markers, motion_out;
  double capture_rate = 100, noise = 0;
  unsigned long long seed = 1;
};

void run_simulate(const SimulateArgs& args) {
  using clock = std::chrono::steady_clock;
  SceneSpec spec = read_scene(args.scene);
  if (args.steps > 0) spec.steps = args.steps;
  const Scene scene = build_scene(spec);
  const double h = spec.time_step;
  SimulateSettings settings;
  settings.controls_csv = args.controls;
  settings.explicit_euler = args.explicit_euler;
  if (scene.has_robot() && args.controls.empty() && spec.controls_csv.empty() && !args.quiet)
    std::fprintf(stderr, "fling simulate: no controls given: the robot holds its initial configuration\n");
  if (!args.quiet)
    std::fprintf(stderr, "fling simulate: %s — %d nodes, %d tets, %s, h = %g s, %d steps, %s\n", spec.name.c_str(),
                 scene.mesh.num_nodes(), scene.mesh.num_tets(),
                 args.explicit_euler ? "explicit Euler" : spec.scheme.name.c_str(), h, spec.steps,
                 std::string(scene.model->linear_solver_name()).c_str());
  const auto start = clock::now();
  const int report_every = std::max(1, spec.steps / 10);
  settings.on_step = [&](int i, const StepData& data) {
    if (args.quiet || !((i + 1) % report_every == 0 || i + 1 == spec.steps)) return;
    const double elapsed = std::chrono::duration<double>(clock::now() - start).count();
    std::fprintf(stderr, "  step %4d/%d  t = %.3f s  Newton %2d  |g| = %.2e N  elapsed %.2f s  eta %.2f s\n", i + 1,
                 spec.steps, (i + 1) * h, data.iterations, data.residual_norm, elapsed,
                 elapsed / (i + 1) * (spec.steps - i - 1));
  };
  const SceneSimulation sim = simulate_scene(scene, settings);
  const ResultFolder folder = write_simulation_folder(args.out, scene, sim, args.every);
  if (folder.files.viewer_frame_stride > 1)
    std::fprintf(stderr, "fling: index.html shows every %d-th frame (and the last) of %zu: its size budget\n",
                 folder.files.viewer_frame_stride, sim.states.size());
  const int done = sim.steps_done();
  std::printf("%s: %s, %d/%d steps in %.3f s (%.2f ms/step); results in %s/ (index.html, mesh.pvd%s, states.csv, summary.json)\n",
              spec.name.c_str(), sim.ok() ? "ok" : (sim.failure.empty() ? "blew up" : sim.failure.c_str()), done,
              spec.steps, sim.seconds, done > 0 ? 1e3 * sim.seconds / done : 0.0, args.out.c_str(),
              scene.has_robot() ? ", robot.pvd, controls.csv" : "");
  if (!args.markers.empty() && sim.steps_done() > 0) {
    const MotionData motion = capture_scene_motion(scene, sim.states, args.markers, args.capture_rate, args.noise, args.seed);
    const std::string path = args.motion_out.empty() ? path_in(args.out, "motion.csv") : args.motion_out;
    write_text_file(path, format_motion_csv(motion));
    std::printf("motion capture: %d markers, %d samples at %g Hz, noise %g m (seed %llu) in %s\n", motion.num_markers(),
                static_cast<int>(motion.times.size()), args.capture_rate, args.noise, args.seed, path.c_str());
  }
  if (!sim.ok()) set_exit_code(1);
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
  cmd->add_option("--every", args->every, "ParaView series: write every N-th frame (and the last); the CSVs and the "
                  "viewer keep all")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--markers", args->markers, "markers CSV: also write a motion-capture CSV of them (motion.csv)");
  cmd->add_option("--capture-rate", args->capture_rate, "motion capture rate, Hz")->capture_default_str()->check(CLI::PositiveNumber);
  cmd->add_option("--noise", args->noise, "Gaussian noise on every captured coordinate, standard deviation, m")->capture_default_str()->check(CLI::NonNegativeNumber);
  cmd->add_option("--seed", args->seed, "seed of the noise")->capture_default_str();
  cmd->add_option("--motion-out", args->motion_out, "where the motion CSV goes (default: OUT/motion.csv)");
  cmd->add_flag("--quiet,-q", args->quiet, "no progress output");
  cmd->callback([args] { run_simulate(*args); });
}

}  // namespace fling::cli
