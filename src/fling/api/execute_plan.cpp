// SPDX-License-Identifier: MIT
#include "fling/api/execute_plan.hpp"

#include <algorithm>
#include <cmath>
#include <ctime>

#include "fling/api/execution_json.hpp"
#include "fling/api/result_folder.hpp"
#include "fling/core/error.hpp"
#include "fling/core/stopwatch.hpp"
#include "fling/ident/markers.hpp"
#include "fling/io/csv.hpp"
#include "fling/io/output_file.hpp"
#include "fling/io/vtk_series.hpp"
#include "fling/scene/refined_scene.hpp"
#include "fling/scene/scene_overrides.hpp"

namespace fling {
namespace {

VecX per_joint(const std::vector<double>& values, int nc, const std::string& file, const std::string& field) {
  if (values.empty()) return VecX::Zero(nc);
  FLING_CHECK(values.size() == 1 || static_cast<int>(values.size()) == nc, file, field, std::to_string(values.size()) + " values",
              "give one value for every joint or one per controlled joint (", nc, ")");
  return values.size() == 1 ? VecX(VecX::Constant(nc, values[0])) : VecX(Eigen::Map<const VecX>(values.data(), nc));
}

std::vector<double> step_times(double h, int n) {
  std::vector<double> t(n);
  for (int i = 0; i < n; ++i) t[i] = (i + 1) * h;
  return t;
}

}  // namespace

CommandedTrajectory commanded_from_csv(const Scene& scene, const std::string& path) {
  FLING_CHECK(scene.has_robot(), scene.spec.file, "/robot", "", "executing a plan needs a robot scene");
  const JointTrajectory traj = read_joint_trajectory_csv(path);
  const std::vector<std::string> names = controlled_names(*scene.robot);
  CommandedTrajectory c;
  c.times = traj.times;
  c.positions.resize(traj.num_samples(), static_cast<Eigen::Index>(names.size()));
  for (size_t j = 0; j < names.size(); ++j) {
    const auto it = std::find(traj.joint_names.begin(), traj.joint_names.end(), names[j]);
    FLING_CHECK(it != traj.joint_names.end(), path, "header", "", "no column for the controlled joint ", names[j]);
    c.positions.col(static_cast<Eigen::Index>(j)) = traj.positions.col(it - traj.joint_names.begin());
  }
  if (std::abs(c.times.front()) <= 1e-12)
    for (Eigen::Index j = 0; j < c.positions.cols(); ++j)
      FLING_CHECK(std::abs(c.positions(0, j) - scene.initial_controls[j]) <= 1e-9, path, names[j] + " at t = 0",
                  std::to_string(c.positions(0, j)), "differs from the scene's initial configuration ", scene.initial_controls[j]);
  return c;
}

CommandedTrajectory commanded_from_controls(const Scene& scene, const MatX& controls) {
  return {step_times(scene.spec.time_step, static_cast<int>(controls.rows())), controls};
}

MatX controls_at_steps(const Scene& scene, const CommandedTrajectory& command) {
  const Eigen::Index nc = command.positions.cols();
  return track_joint_trajectory(command.times, command.positions, scene.initial_controls,
                                {VecX::Zero(nc), VecX::Zero(nc)}, step_times(scene.spec.time_step, scene.spec.steps));
}

CommandedTrajectory sampled_at_rate(const Scene& scene, const CommandedTrajectory& command, double rate) {
  FLING_CHECK(rate > 0 && std::isfinite(rate), "", "rate", std::to_string(rate), "must be a finite rate > 0 Hz");
  const double end = command.times.empty() ? 0.0 : command.times.back();
  CommandedTrajectory out;  // uniform, through the last sample (held after it)
  const long last = static_cast<long>(std::ceil(end * rate - 1e-9));
  for (long k = 0; k <= std::max(last, 1L); ++k) out.times.push_back(static_cast<double>(k) / rate);
  const Eigen::Index nc = command.positions.cols();
  out.positions = track_joint_trajectory(command.times, command.positions, scene.initial_controls,
                                         {VecX::Zero(nc), VecX::Zero(nc)}, out.times);
  out.positions.row(0) = scene.initial_controls.transpose();
  return out;
}

JointTrajectory to_joint_trajectory(const Scene& scene, const CommandedTrajectory& c) {
  JointTrajectory jt;
  jt.joint_names = controlled_names(*scene.robot);
  jt.times = c.times;
  jt.positions = c.positions;
  return jt;
}

CommandedTrajectory advanced(const CommandedTrajectory& command, double lead) {
  FLING_CHECK(std::isfinite(lead) && lead >= 0, "", "lead", std::to_string(lead), "must be a finite time >= 0 s");
  if (lead == 0) return command;
  FLING_CHECK(!command.times.empty() && lead < command.times.back(), "", "lead", std::to_string(lead),
              "must be shorter than the command (", command.times.empty() ? 0.0 : command.times.back(), " s)");
  CommandedTrajectory sent;
  std::vector<Eigen::Index> kept;
  for (size_t k = 0; k < command.times.size(); ++k)
    if (command.times[k] > lead) {
      sent.times.push_back(command.times[k] - lead);
      kept.push_back(static_cast<Eigen::Index>(k));
    }
  sent.positions = command.positions(kept, Eigen::all);
  return sent;
}

Plant build_plant(const Scene& model_scene, const PlantSpec& spec) {
  FLING_CHECK(model_scene.has_robot(), model_scene.spec.file, "/robot", "", "a plant runs a robot scene's joint trajectory");
  Plant p;
  p.spec = spec;
  const int nc = model_scene.robot->num_controlled();
  p.tracking.delay = per_joint(spec.tracking.delay, nc, spec.file, "/tracking/delay");
  p.tracking.lag = per_joint(spec.tracking.lag, nc, spec.file, "/tracking/lag");
  SceneSpec s = refined_spec(apply_overrides(model_scene.spec, spec.overrides, spec.file), spec.refine);
  s.name = model_scene.spec.name + " on " + spec.name;
  p.scene = std::make_shared<const Scene>(build_scene(s));
  p.impulses = resolve_disturbances(*p.scene, spec);
  return p;
}

PlantRun run_plant(const Plant& plant, const std::vector<TaskObservation>& observations, const Scene& model_scene,
                   const CommandedTrajectory& command, int trial) {
  const auto start = Clock::now();
  const Scene& s = *plant.scene;
  PlantRun r;
  const double h = s.spec.time_step;
  r.executed = track_joint_trajectory(command.times, command.positions, s.initial_controls, plant.tracking,
                                      step_times(h, s.spec.steps), std::min(1e-3, h / 4));
  PlantSimulation sim(s, plant.impulses);
  const std::vector<VecX> anchors = s.step_anchors(&r.executed);
  for (const VecX& a : anchors)
    if (!sim.step(a)) break;
  r.states = sim.states();
  r.ok = sim.failure().empty();
  if (!r.ok) {
    r.failure = sim.failure();
    r.seconds = seconds_since(start);
    return r;
  }
  r.task = task_metrics(s, r.states);
  std::mt19937_64 rng(plant.spec.noise.seed + static_cast<std::uint64_t>(trial));
  const MarkerNoise noise{plant.spec.noise.position, &rng};
  const double H = model_scene.spec.time_step;
  for (const TaskObservation& o : observations) r.measured.push_back(observe(o, r.states, plant.spec.refine, H, noise));
  r.residual = measured_residuals(observations, r.measured);
  r.seconds = seconds_since(start);
  return r;
}

TrialMeasurement measurement_of(const PlantRun& run) {
  TrialMeasurement m;
  m.ok = run.ok;
  if (run.ok)
    m.values = run.measured;
  else
    m.failure = run.failure;
  return m;
}

ModelPrediction predict(const Scene& scene, const std::vector<TaskObservation>& observations,
                        const CommandedTrajectory& command) {
  ModelPrediction m;
  m.controls = controls_at_steps(scene, command);
  const Trajectory t = rollout(*scene.model, scene.initial_history, scene.step_anchors(&m.controls));
  m.states = t.states;
  m.ok = t.ok();
  if (!m.ok) {
    m.failure = t.failure_message(scene.spec.time_step);
    return m;
  }
  m.task = task_metrics(scene, m.states);
  for (const TaskObservation& o : observations) m.observed.push_back(observe(o, m.states, 1, scene.spec.time_step));
  m.residual = task_residuals(observations, m.states, 1, scene.spec.time_step);
  return m;
}

PlanExecution execute_plan(const Scene& scene, const CommandedTrajectory& command, const PlantSpec& plant, int trial,
                           double lead) {
  FLING_CHECK(scene.spec.objective.has_value(), scene.spec.file, "/objective", "",
              "executing a plan reports its task: the scene needs an objective");
  const std::clock_t cpu = std::clock();
  PlanExecution e;
  e.observations = task_observations(scene);
  e.plant = build_plant(scene, plant);
  e.lead = lead;
  e.run = run_plant(e.plant, e.observations, scene, advanced(command, lead), trial);
  e.model = predict(scene, e.observations, command);
  e.cpu_seconds = static_cast<double>(std::clock() - cpu) / CLOCKS_PER_SEC;
  return e;
}

void capture_execution(PlanExecution& e, const std::string& markers_csv, double rate) {
  FLING_CHECK(rate > 0 && std::isfinite(rate), "", "--capture-rate", std::to_string(rate), "must be a rate > 0 Hz");
  const Scene& s = *e.plant.scene;
  const std::vector<Marker> markers = locate_markers(s.mesh, read_markers_csv(markers_csv), markers_csv);
  e.capture = capture_motion(markers, e.run.states, s.spec.time_step, rate, e.plant.spec.noise.position,
                             e.plant.spec.noise.seed);
}

std::string write_execution_folder(const std::string& dir, const Scene& scene, const PlanExecution& e) {
  begin_result_folder(dir);
  std::vector<ViewerPrediction> predicted;
  const std::vector<int> nodes = task_path_nodes(scene);
  if (!nodes.empty() && e.model.ok) {
    predicted.push_back({"the model's prediction", 0.0, {}});
    for (const VecX& x : e.model.states) predicted.back().points.push_back(mean_position(x, nodes));
  }
  ResultFiles files = write_result_files(dir, *e.plant.scene, e.run.states, e.run.executed, "execute", {}, 1, predicted);
  files.add("prediction", write_vtk_series(dir, "prediction", scene.mesh, e.model.states, scene.spec.time_step));
  write_states_csv(path_in(dir, "prediction_states.csv"), e.model.states, scene.spec.time_step);
  files.add("prediction_states", path_in(dir, "prediction_states.csv"));
  if (e.capture.num_markers() > 0) {
    write_text_file(path_in(dir, "motion.csv"), format_motion_csv(e.capture));
    files.add("motion", path_in(dir, "motion.csv"));
  }
  write_measurement_json(path_in(dir, "measured.json"), scene, e.observations, measurement_of(e.run));
  files.add("measured", path_in(dir, "measured.json"));
  const std::string summary = execution_summary_json(scene, e, &files);
  write_text_file(path_in(dir, "summary.json"), summary);
  return summary;
}

}  // namespace fling
