// SPDX-License-Identifier: MIT
#pragma once
/// Simulating a scene forward, the one entry point of `fling simulate` and Python's fling.simulate(): the
/// scene's anchors (prescribed handles, or the robot's joint trajectory), an implicit rollout (or explicit
/// Euler, to see it blow up), and what happened.
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "fling/scene/scene.hpp"

namespace fling {

struct SimulateSettings {
  /// Robot scenes: the joint trajectory (#steps × n_c); else `controls_csv`; else the scene's, or hold.
  std::optional<MatX> controls;
  std::string controls_csv;
  bool explicit_euler = false;
  /// Called after every implicit step (i = the step, 0-based).
  std::function<void(int step, const StepData& data)> on_step;
};

struct SceneSimulation {
  std::vector<VecX> states;  ///< x_0 … x_k (k < #steps when a step failed)
  MatX controls;             ///< robot scenes: the joint trajectory used (#steps × n_c)
  std::string controls_source;  ///< robot scenes: "held at the initial configuration", "given" or the CSV's path
  bool explicit_euler = false;  ///< simulated by explicit Euler (Eq. 2) instead of the implicit scheme
  std::string status;        ///< "ok", "step_failed" or (explicit Euler) "blew_up"
  std::string failure;       ///< step_failed: which step and why
  int blow_up_step = -1;     ///< blew_up: the first non-finite step
  int newton_iterations = 0, max_newton_iterations = 0;  ///< implicit: summed and largest per step
  double seconds = 0;        ///< wall time of the rollout
  bool ok() const { return status == "ok"; }
  int steps_done() const { return static_cast<int>(states.size()) - 1; }
};

/// InputError for controls that do not fit the scene (or controls on a scene without a robot).
SceneSimulation simulate_scene(const Scene& scene, const SimulateSettings& settings = {});

}  // namespace fling
