// SPDX-License-Identifier: MIT
#include "sweep_problem.hpp"

#include "fling/opt/spline/knot_objective.hpp"
#include "fling/opt/stage_layout.hpp"

namespace fling {

SweepProblem make_sweep_problem(const std::string& scene_path, int steps, double knot_spacing) {
  SceneSpec spec = read_scene(scene_path);
  if (steps > 0) {
    const double duration = spec.time_step * spec.steps;
    spec.time_step = duration / steps;
    spec.steps = steps;
  }
  if (knot_spacing > 0) spec.solver.spline = SplineSpec{knot_spacing, "--knot-spacing"};
  SweepProblem s{spec.name, build_scene(spec), {}, {}, {}};
  s.objective = scene_objective(s.scene);
  s.problem = build_problem(s.scene, s.objective);
  bool held = false;
  s.initial_controls = scene_controls(s.scene, "", held);
  if (s.problem.spline) {
    s.initial_controls = held ? s.problem.spline->held_knots()
                              : fit_knots(problem_step_samples(s.problem), *s.problem.spline, s.initial_controls);
    s.n_k = s.problem.spline->num_knots();
  }
  s.n_t = s.problem.num_steps;
  s.n_s = s.problem.num_dofs();
  s.n_c = s.problem.num_controls();
  // With knots, the stages also carry the window of four control points (opt/spline/knot_sweep.hpp).
  s.n_z = make_stage_layout(s.problem).max_size() + (s.problem.spline ? 4 * s.n_c : 0);
  s.time_step = s.problem.time_step();
  return s;
}

}  // namespace fling
