// SPDX-License-Identifier: MIT
#pragma once
/// Running a plan on a plant that is not the model (`fling execute`, Python's fling.execute()): the plant is
/// the scene with PlantSpec's overrides at h/refine, driven by the plan's joint trajectory through the robot's
/// joint tracking (delay, lag); what it reports is the task on the plant's motion, what a camera would measure
/// of it (with the plant's noise), and the model's prediction of the same plan beside it.
#include <memory>
#include <string>
#include <vector>

#include "fling/api/corrector_files.hpp"
#include "fling/api/plant_simulation.hpp"
#include "fling/ident/motion_data.hpp"
#include "fling/io/csv.hpp"
#include "fling/robot/joint_tracking.hpp"
#include "fling/scene/plant_spec.hpp"
#include "fling/scene/scene.hpp"
#include "fling/scene/scene_problem.hpp"
#include "fling/scene/task_observations.hpp"

namespace fling {

/// A joint trajectory as commanded to the robot: samples in the scene's controlled-joint order.
struct CommandedTrajectory {
  std::vector<double> times;  ///< ascending, s
  MatX positions;             ///< #times × n_c
};
/// From a joint trajectory CSV (DIR/controls.csv of a plan; a spline plan's is its finer export). InputError
/// naming the file for a missing or unknown joint, or a first sample (t = 0) that is not the initial
/// configuration.
CommandedTrajectory commanded_from_csv(const Scene& scene, const std::string& path);
/// As a joint trajectory file holds it (the scene's controlled joints' names).
JointTrajectory to_joint_trajectory(const Scene& scene, const CommandedTrajectory& command);
/// From per-step controls (row i = u_i at t_{i+1}).
CommandedTrajectory commanded_from_controls(const Scene& scene, const MatX& controls);
/// The command sampled at the scene's steps (linear interpolation): #steps × n_c.
MatX controls_at_steps(const Scene& scene, const CommandedTrajectory& command);
/// The command sampled at `rate` Hz from t = 0 (the initial configuration) through its last sample (linear between
/// samples, held after the last): what a robot's controller takes at its own rate. InputError for a rate that is not > 0.
CommandedTrajectory sampled_at_rate(const Scene& scene, const CommandedTrajectory& command, double rate);
/// The command sent `lead` seconds early, q_sent(t) = q(t + lead): what compensates a robot's known tracking
/// delay d (lead = d; the joints then follow q itself after t = d, and move towards it from the start before).
/// The samples after `lead`, shifted; the robot ramps from its initial configuration to the first. InputError
/// for a lead that is negative, not finite, or not before the command's last sample.
CommandedTrajectory advanced(const CommandedTrajectory& command, double lead);

/// The plant, built once: its scene (overrides, h/refine, its own initial equilibrium) and tracking.
struct Plant {
  PlantSpec spec;
  std::shared_ptr<const Scene> scene;
  JointTracking tracking;  ///< per controlled joint
  std::vector<ResolvedImpulse> impulses;  ///< its disturbances on its grid
};
/// InputError naming the plant file for overrides that do not fit the scene (a material on a point mass, a
/// delay list of the wrong length, a push off the grid, ...), or a scene without a robot.
Plant build_plant(const Scene& model_scene, const PlantSpec& spec);

struct PlantRun {
  MatX executed;  ///< the joints after tracking, at the plant's steps (#steps·refine × n_c)
  std::vector<VecX> states;  ///< the plant's motion x_0 … (on its finer grid)
  bool ok = false;
  std::string failure;
  std::vector<TaskMetric> task;   ///< on the plant's motion (the truth, no noise)
  std::vector<VecX> measured;     ///< per observation: what is measured (with the plant's noise)
  VecX residual;                  ///< √w (measured − reference), stacked
  double seconds = 0;
};
/// One trial: noise from seed + trial.
PlantRun run_plant(const Plant& plant, const std::vector<TaskObservation>& observations, const Scene& model_scene,
                   const CommandedTrajectory& command, int trial);

/// What a plant run reports to a corrector (measured.json): its observations, or that the throw failed.
TrialMeasurement measurement_of(const PlantRun& run);

struct ModelPrediction {
  MatX controls;  ///< the command at the model's steps
  std::vector<VecX> states;
  bool ok = false;
  std::string failure;
  std::vector<TaskMetric> task;
  std::vector<VecX> observed;  ///< per observation, noise-free
  VecX residual;
};
ModelPrediction predict(const Scene& model_scene, const std::vector<TaskObservation>& observations,
                        const CommandedTrajectory& command);

struct PlanExecution {
  std::vector<TaskObservation> observations;
  Plant plant;
  PlantRun run;
  ModelPrediction model;
  /// A motion capture of the plant's run (capture_execution), for `fling identify`; empty: none.
  MotionData capture;
  double lead = 0;  ///< s: the command went to the plant this much early (advanced())
  double cpu_seconds = 0;
};

/// Markers (a markers CSV) on the plant's motion at `rate` Hz with the plant's noise and seed, in the
/// identification's format: execution.capture. InputError naming the file for a marker outside the mesh.
void capture_execution(PlanExecution& execution, const std::string& markers_csv, double rate);
/// The plan on the plant (sent `lead` s early: advanced()), and the model's prediction of the plan itself.
/// InputError as build_plant's and advanced()'s, or a scene without objective.
PlanExecution execute_plan(const Scene& scene, const CommandedTrajectory& command, const PlantSpec& plant, int trial = 0,
                           double lead = 0);

/// The result folder of an execution: the plant's motion as a simulation's folder (mesh.pvd, states.csv,
/// robot.pvd, controls.csv = the executed joints, index.html), the model's prediction beside it
/// (prediction.pvd, prediction_states.csv), motion.csv (its capture, if any), measured.json (what a corrector
/// reads: write_measurement_json), summary.json last
/// (execution_json.hpp). Returns its text.
std::string write_execution_folder(const std::string& dir, const Scene& scene, const PlanExecution& execution);

}  // namespace fling
