// SPDX-License-Identifier: MIT
#include "fling/api/simulate_scene.hpp"

#include <algorithm>

#include "fling/core/error.hpp"
#include "fling/core/stopwatch.hpp"
#include "fling/sim/explicit_euler.hpp"

namespace fling {

SceneSimulation simulate_scene(const Scene& scene, const SimulateSettings& settings) {
  SceneSimulation out;
  if (scene.has_robot()) {
    if (settings.controls) {
      FLING_CHECK(settings.controls->rows() == scene.spec.steps && settings.controls->cols() == scene.robot->num_controlled(),
                  scene.spec.file, "controls",
                  std::to_string(settings.controls->rows()) + "x" + std::to_string(settings.controls->cols()),
                  "expected ", scene.spec.steps, " × ", scene.robot->num_controlled(), " (steps × controlled joints)");
      out.controls = *settings.controls;
      out.controls_source = "given";
    } else {
      bool held = false;
      out.controls = scene_controls(scene, settings.controls_csv, held);
      out.controls_source = held ? "held at the initial configuration"
                                 : (settings.controls_csv.empty() ? scene.spec.controls_csv : settings.controls_csv);
    }
  } else {
    FLING_CHECK(!settings.controls && settings.controls_csv.empty(), scene.spec.file, "--controls",
                settings.controls_csv, "joint-angle controls need a scene with a \"robot\"");
  }
  const std::vector<VecX> anchors = scene.step_anchors(scene.has_robot() ? &out.controls : nullptr);
  const double h = scene.spec.time_step;
  const auto start = Clock::now();
  out.explicit_euler = settings.explicit_euler;
  if (settings.explicit_euler) {
    const VecX& x0 = scene.initial_history[0];
    const ExplicitEulerResult r =
        explicit_euler_rollout(scene.model->system(), x0, VecX::Zero(x0.size()), anchors, h, scene.spec.damping);
    out.states = r.states;
    out.status = r.blew_up ? "blew_up" : "ok";
    if (r.blew_up) out.blow_up_step = r.blow_up_step;
  } else {
    RolloutOptions options;
    options.on_step = settings.on_step;
    const Trajectory traj = rollout(*scene.model, scene.initial_history, anchors, options);
    for (const StepRecord& r : traj.steps) {
      out.newton_iterations += r.iterations;
      out.max_newton_iterations = std::max(out.max_newton_iterations, r.iterations);
    }
    out.states = traj.states;
    out.status = traj.ok() ? "ok" : "step_failed";
    if (!traj.ok()) out.failure = traj.failure_message(h);
  }
  out.seconds = seconds_since(start);
  return out;
}

}  // namespace fling
