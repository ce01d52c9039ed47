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

/// Where a re-plan starts: the model's states x_s, x_{s−1}, … (as many as its scheme reads) and the controls
/// u_{s−1}, u_{s−2} already sent.
struct MidMotionStart {
  int step = 0;  ///< s ∈ [0, n)
  History history;
  VecX last_controls, controls_before;
};

/// The problem of the scene's remaining horizon from `start` (per-step controls; the scene's spline, if any,
/// is not used): n − s steps, the objective's terms after step s (build_objective's first_step).
Problem build_remaining_problem(const Scene& scene, const MidMotionStart& start);

/// The nodes whose path stands for the task (the predictions' paths, path.csv): the first target's, else the
/// first velocity's; none without either.
std::vector<int> task_path_nodes(const Scene& scene);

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

/// How task_metrics differentiates a velocity: as the scene's objective does (velocity_stencil: the
/// backward difference with per-step controls, the scheme's velocity with a spline), or always with the
/// scheme's own velocity BdfScheme::b (the accuracy loop: its change between h and h/2 is of the scheme's
/// order, where the backward difference's is first order, ∝ h·acceleration).
enum class VelocityEstimate { objective, scheme };

/// Metrics of the rollout `states` (x_0 … x_n) for every target, velocity and placement of the objective.
std::vector<TaskMetric> task_metrics(const Scene& scene, const std::vector<VecX>& states,
                                     VelocityEstimate velocity = VelocityEstimate::objective);

/// The velocity of the mean of `nodes` at step k of `states`, v = Σ_l b_l mean(x_{k−l}) / h (below x_0 the
/// object is at rest: x_{k−l} = x_0 for k − l < 0).
Vec3 mean_velocity(const std::vector<VecX>& states, const std::vector<int>& nodes, int k, const std::vector<double>& b,
                   double h);

}  // namespace fling
