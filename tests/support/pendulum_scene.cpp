// SPDX-License-Identifier: MIT
#include "support/pendulum_scene.hpp"

#include "fling/opt/newton_solver.hpp"
#include "fling/scene/scene_problem.hpp"

namespace fling::testing {

const Scene& pendulum_hit_1() {
  static const Scene scene = load_scene(std::string(FLING_SOURCE_DIR) + "/scenes/pendulum_hit_1.json");
  return scene;
}

const MatX& pendulum_hit_1_plan() {
  static const MatX plan = [] {
    const Scene& scene = pendulum_hit_1();
    const Objective objective = scene_objective(scene);
    const Problem problem = build_problem(scene, objective);
    bool held = false;
    return solve_newton(problem, scene_controls(scene, "", held)).controls;
  }();
  return plan;
}

}  // namespace fling::testing
