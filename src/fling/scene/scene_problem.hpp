// SPDX-License-Identifier: MIT
#pragma once
/// A robot scene with an objective as a trajectory-optimization problem, and the task metrics users read
/// in summary.json (distance to each target at its step, speed at each velocity term's step, how close a
/// placed node set lies to its table points).
#include <string>
#include <vector>

#include "fling/opt/problem.hpp"
#include "fling/scene/objective_spec.hpp"
#include "fling/scene/scene.hpp"

namespace fling {

/// The scene's problem: its step model, robot points, start, horizon and `objective`'s terms; with spline
/// controls also the spline (scene_spline) and the joint terms on it (build_spline_terms). Throws
/// InputError (naming the scene file) when the scene has no robot or no objective terms, or a bad spline.
Problem build_problem(const Scene& scene, const Objective& objective);

/// The objective the scene's "objective" section describes (InputError when it has none).
Objective scene_objective(const Scene& scene);

struct TaskMetric {
  std::string name;  ///< the term's name
  std::string kind;  ///< "target", "velocity" or "placement"
  int step = 0;
  double time = 0;          ///< s
  double distance = 0;      ///< target: ‖mean − p‖; placement: mean ‖x_j − p_j‖ (m)
  double max_distance = 0;  ///< placement: max ‖x_j − p_j‖ (m)
  double speed = 0;         ///< velocity: ‖v‖ of the mean (m/s)
  double speed_along = 0;   ///< velocity with a direction: d·v (m/s)
};

/// Metrics of the rollout `states` (x_0 … x_n) for every target, velocity and placement of the objective.
std::vector<TaskMetric> task_metrics(const Scene& scene, const std::vector<VecX>& states);

}  // namespace fling
