// SPDX-License-Identifier: MIT
#include "fling/api/evaluate_controls.hpp"

#include <algorithm>

#include "fling/core/error.hpp"
#include "fling/opt/linearization.hpp"
#include "fling/scene/scene_problem.hpp"

namespace fling {

ControlsEvaluation evaluate_controls(const Scene& scene, const MatX& controls, bool with_gradient) {
  const Objective objective = scene_objective(scene);
  const Problem problem = build_problem(scene, objective);
  FLING_CHECK(controls.rows() == problem.num_steps && controls.cols() == problem.num_controls(), scene.spec.file,
              "controls", std::to_string(controls.rows()) + "x" + std::to_string(controls.cols()), "expected ",
              problem.num_steps, " × ", problem.num_controls(), " (steps × controlled joints)");
  ControlsEvaluation e;
  Trajectory traj = simulate(problem, controls, with_gradient);
  e.states = traj.states;
  e.ok = traj.ok();
  if (!e.ok) {
    e.failure = traj.failure_message(problem.time_step());
    return e;
  }
  std::vector<double> values;
  e.objective = objective_value(problem, trajectory_ref(problem, traj, controls), &values);
  for (size_t i = 0; i < values.size(); ++i) {
    auto it = std::find_if(e.terms.begin(), e.terms.end(), [&](const auto& p) { return p.first == problem.term_names[i]; });
    if (it == e.terms.end()) e.terms.emplace_back(problem.term_names[i], values[i]);
    else it->second += values[i];
  }
  if (!with_gradient) return e;
  const VecX g = total_gradient(problem, traj, controls);
  e.gradient.resize(problem.num_steps, problem.num_controls());
  for (int i = 0; i < problem.num_steps; ++i) e.gradient.row(i) = g.segment(i * problem.num_controls(), problem.num_controls()).transpose();
  return e;
}

}  // namespace fling
