// SPDX-License-Identifier: MIT
// Simulates and solves an installed scene through the installed library: what a C++ user of fling writes.
#include <cstdio>

#include "fling/api/simulate_scene.hpp"
#include "fling/api/solve_scene.hpp"

int main() {
  fling::SceneSpec spec = fling::read_scene(std::string(FLING_DATA_DIR) + "/scenes/pendulum_hit_1.json");
  const fling::Scene scene = fling::build_scene(spec);
  const fling::SceneSimulation sim = fling::simulate_scene(scene);
  fling::SolveSettings settings;
  settings.max_iterations = 3;
  settings.refine = 1;
  const fling::ScenePlan plan = fling::solve_scene(scene, settings);
  std::printf("simulate %s %d steps; solve %s %d iterations, objective %.6e (from %.6e)\n", sim.status.c_str(),
              sim.steps_done(), std::string(fling::to_string(plan.result.status)).c_str(), plan.result.iterations(),
              plan.result.objective, plan.result.log.front().objective);
  return sim.ok() && plan.result.objective < plan.result.log.front().objective ? 0 : 1;
}
