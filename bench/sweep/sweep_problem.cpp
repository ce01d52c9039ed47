// SPDX-License-Identifier: MIT
#include "sweep_problem.hpp"

#include "fling/opt/stage_layout.hpp"

namespace fling {

SweepProblem make_sweep_problem(const std::string& scene_path, int steps) {
  SceneSpec spec = read_scene(scene_path);
  if (steps > 0) {
    const double duration = spec.time_step * spec.steps;
    spec.time_step = duration / steps;
    spec.steps = steps;
  }
  SweepProblem s{spec.name, build_scene(spec), {}, {}, {}};
  s.objective = scene_objective(s.scene);
  s.problem = build_problem(s.scene, s.objective);
  bool held = false;
  s.initial_controls = scene_controls(s.scene, "", held);
  s.n_t = s.problem.num_steps;
  s.n_s = s.problem.num_dofs();
  s.n_c = s.problem.num_controls();
  s.n_z = make_stage_layout(s.problem).size();
  s.time_step = s.problem.time_step();
  return s;
}

}  // namespace fling
