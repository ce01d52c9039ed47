// SPDX-License-Identifier: MIT
#pragma once
/// What a camera or motion capture sees of a task: the objective's node sets at their times — a target's mean
/// position, a velocity target's mean velocity, a placement's node positions — and the weighted residuals
/// r = √w (observed − reference) whose ½‖r‖² are the objective's task terms, with their Jacobian dr/dU from
/// the model's sensitivity rows (the trial-to-trial corrector's J).
#include <random>
#include <string>
#include <vector>

#include "fling/opt/linearization.hpp"
#include "fling/scene/scene.hpp"

namespace fling {

struct TaskObservation {
  std::string name;
  std::string kind;  ///< "target" (mean position), "velocity" (mean velocity, towards a target) or "placement"
  int step = 0;      ///< k on the scene's step grid (t = k·h)
  double weight = 1;  ///< w of the term
  std::vector<int> nodes;
  VecX reference;  ///< 3 (target, velocity) or 3·#nodes (placement), m or m/s
};

/// The scene's observable task terms (targets, velocity targets, placements; maximize_along velocities are no
/// residual and are left out). Errors as build_objective's.
std::vector<TaskObservation> task_observations(const Scene& scene);

/// Measurement noise on marker coordinates: a Gaussian of standard deviation `sigma` (m) per coordinate.
struct MarkerNoise {
  double sigma = 0;
  std::mt19937_64* rng = nullptr;  ///< null: no noise
};

/// The observed value of `o` (its reference's size) in the motion `states`, given on a grid `stride` times finer
/// than the observation's (x_{k·stride} is at step k; velocities are backward differences over h = `time_step`,
/// the observation grid's step), each marker position with `noise` added.
VecX observe(const TaskObservation& o, const std::vector<VecX>& states, int stride, double time_step,
             const MarkerNoise& noise = {});

/// The stacked residuals √w (observed − reference) over `observations` (each observed by observe()).
VecX task_residuals(const std::vector<TaskObservation>& observations, const std::vector<VecX>& states, int stride,
                    double time_step, const MarkerNoise& noise = {});

/// The stacked residuals √w (measured − reference) of values already measured (one per observation, each of its
/// reference's size; the caller checks the sizes).
VecX measured_residuals(const std::vector<TaskObservation>& observations, const std::vector<VecX>& measured);

/// The miss of one observation: ‖observed − reference‖ (target: m; velocity: m/s), for a placement the mean
/// over its nodes of ‖x_j − p_j‖ (m).
double observation_miss(const TaskObservation& o, const VecX& observed);

/// dr/dU of task_residuals (no noise, stride 1) at a model rollout that kept its step data: #r × n·n_c, from
/// one multi right-hand-side adjoint pass (sensitivity_rows).
MatX task_residual_jacobian(const std::vector<TaskObservation>& observations, const Problem& problem,
                            Trajectory& traj, const TrajectoryLinearization& lin);

}  // namespace fling
