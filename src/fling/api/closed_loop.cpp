// SPDX-License-Identifier: MIT
#include "fling/api/closed_loop.hpp"

#include <algorithm>
#include <cmath>
#include <ctime>
#include <deque>
#include <random>

#include "fling/api/execution_json.hpp"
#include "fling/api/marker_observer.hpp"
#include "fling/api/result_folder.hpp"
#include "fling/core/error.hpp"
#include "fling/core/stopwatch.hpp"
#include "fling/opt/ddp_solver.hpp"
#include "fling/io/csv.hpp"
#include "fling/io/output_file.hpp"
#include "fling/opt/newton_solver.hpp"

namespace fling {
namespace {

double thread_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

/// What is being sent to the robot: samples (t, q), ascending, the first at t_1 = h (before it the command
/// runs from the initial configuration, as joint_tracking.hpp reads it). Updates replace its future.
class Command {
 public:
  Command(const Scene& scene, const MatX& plan) : initial_(scene.initial_controls), h_(scene.spec.time_step) {
    for (Eigen::Index i = 0; i < plan.rows(); ++i) push((i + 1) * h_, plan.row(i).transpose());
  }
  /// The command at time t.
  VecX at(double t) const {
    if (t <= 0) return initial_;
    const auto it = std::lower_bound(times_.begin(), times_.end(), t);
    if (it == times_.end()) return q_.back();
    const size_t b = static_cast<size_t>(it - times_.begin());
    const double ta = b == 0 ? 0.0 : times_[b - 1];
    const VecX& qa = b == 0 ? initial_ : q_[b - 1];
    const double r = (t - ta) / (times_[b] - ta);
    return (1 - r) * qa + r * q_[b];
  }
  /// u_i: the command at t_{i+1}.
  VecX step_control(int i) const { return i < 0 ? initial_ : at((i + 1) * h_); }
  /// From time t on: the rows of `rows` (row r is u_{first + r}) whose times t_{first+r+1} lie after t, and a
  /// sample at t on the command as it was, so the command stays continuous where the new plan takes over.
  void replace_after(double t, const MatX& rows, int first) {
    ++version_;
    const VecX now = at(t);
    const double eps = 1e-9 * h_;
    while (!times_.empty() && times_.back() > t + eps) pop();
    if (t > eps && (times_.empty() || times_.back() < t - eps)) push(t, now);
    for (Eigen::Index r = 0; r < rows.rows(); ++r) {
      const double tr = (first + r + 1) * h_;
      if (tr > t + eps) push(tr, rows.row(r).transpose());
    }
  }
  /// Changes with every replace_after: what the plant's joints were tracked from is out of date.
  int version() const { return version_; }
  CommandedTrajectory trajectory() const {
    CommandedTrajectory c;
    c.times = times_;
    c.positions.resize(static_cast<Eigen::Index>(q_.size()), initial_.size());
    for (size_t k = 0; k < q_.size(); ++k) c.positions.row(static_cast<Eigen::Index>(k)) = q_[k].transpose();
    return c;
  }

 private:
  void push(double t, const VecX& q) {
    times_.push_back(t);
    q_.push_back(q);
  }
  void pop() {
    times_.pop_back();
    q_.pop_back();
  }
  VecX initial_;
  double h_;
  std::vector<double> times_;
  std::vector<VecX> q_;
  int version_ = 0;
};

/// The plant in the loop: its simulation, the joints its tracking gives, and what the controller reads.
class PlantLoop {
 public:
  explicit PlantLoop(const Plant& plant) : plant_(plant), sim_(*plant.scene, plant.impulses) {
    const Scene& s = *plant.scene;
    for (int k = 1; k <= s.spec.steps; ++k) step_times_.push_back(k * s.spec.time_step);
  }
  /// Steps the plant up to its step `target` under the command as it is now. The joints of every plant step are
  /// tracked once per version of the command (tracking is causal: a later change leaves earlier rows as they
  /// were), as `fling execute` tracks them.
  bool advance_to(int target, const Command& command) {
    const Scene& s = *plant_.scene;
    if (tracked_version_ != command.version()) {
      const CommandedTrajectory c = command.trajectory();
      tracked_ = track_joint_trajectory(c.times, c.positions, s.initial_controls, plant_.tracking, step_times_,
                                        std::min(1e-3, s.spec.time_step / 4));
      tracked_version_ = command.version();
    }
    while (sim_.steps_done() < target) {
      executed_.push_back(tracked_.row(sim_.steps_done()).transpose());
      if (!sim_.step(s.anchors_for(executed_.back()))) return false;
    }
    return true;
  }
  /// The model's history at model step s (x_s, x_{s−1}, …; before 0 at rest), from the plant's states.
  History measured_history(int s, int refine, int size) const {
    History h;
    for (int l = 0; l < size; ++l) h.push_back(sim_.state((s - l) * refine));
    return h;
  }
  const PlantSimulation& simulation() const { return sim_; }
  MatX executed() const {
    MatX out(static_cast<Eigen::Index>(executed_.size()), plant_.scene->initial_controls.size());
    for (size_t k = 0; k < executed_.size(); ++k) out.row(static_cast<Eigen::Index>(k)) = executed_[k].transpose();
    return out;
  }

 private:
  const Plant& plant_;
  PlantSimulation sim_;
  std::vector<double> step_times_;  ///< t_1 … t_n of the plant
  MatX tracked_;                    ///< the joints at step_times_ under the command's tracked version
  int tracked_version_ = -1;
  std::vector<VecX> executed_;
};

/// The z_i of the feedback law from the measured history and the controls sent.
VecX measured_stage_state(const FeedbackLaw& law, const History& history, const Command& command, int i) {
  const Eigen::Index nx = history[0].size(), nc = law.controls.cols();
  const int p = law.state_blocks[static_cast<size_t>(i)], q = law.control_blocks[static_cast<size_t>(i)];
  VecX z(p * nx + q * nc);
  for (int l = 0; l < p; ++l) z.segment(l * nx, nx) = history[static_cast<size_t>(l)];
  for (int m = 0; m < q; ++m) z.segment(p * nx + m * nc, nc) = command.step_control(i - 1 - m);
  return z;
}

double mean_of(const std::vector<TickRecord>& ticks, double period, bool max) {
  double m = 0;
  for (const TickRecord& t : ticks) m = max ? std::max(m, t.latency / period) : m + t.latency / period;
  return max || ticks.empty() ? m : m / static_cast<double>(ticks.size());
}

}  // namespace

std::string_view to_string(ControllerKind kind) {
  switch (kind) {
    case ControllerKind::open_loop: return "open_loop";
    case ControllerKind::feedback: return "feedback";
    case ControllerKind::mpc: return "mpc";
  }
  return "?";
}

ControllerKind parse_controller(const std::string& name, const std::string& where) {
  if (name == "open_loop") return ControllerKind::open_loop;
  if (name == "feedback") return ControllerKind::feedback;
  if (name == "mpc") return ControllerKind::mpc;
  throw InputError("", where, name, "expected open_loop, feedback or mpc");
}

void ControllerSettings::validate(const Scene& scene) const {
  const double h = scene.spec.time_step;
  FLING_CHECK(tick >= 0 && std::isfinite(tick), "", "--tick", std::to_string(tick), "must be a time >= 0 s");
  const double m = tick / h;
  FLING_CHECK(tick == 0 || (std::abs(m - std::round(m)) <= 1e-9 * m && std::round(m) >= 1), "", "--tick",
              std::to_string(tick), "must be a multiple of the scene's time step h = ", h, " s");
  FLING_CHECK(gains_lambda > 0 && std::isfinite(gains_lambda), "", "--gains-lambda", std::to_string(gains_lambda),
              "must be a finite number > 0");
  FLING_CHECK(observer_energy > 0 && std::isfinite(observer_energy), "", "--observer-energy",
              std::to_string(observer_energy), "must be a finite energy > 0 J");
  FLING_CHECK(iterations >= 1, "", "--iterations", std::to_string(iterations), "must be >= 1");
  FLING_CHECK(time_budget >= 0 && std::isfinite(time_budget), "", "--time-budget", std::to_string(time_budget),
              "must be a time >= 0 s (0: none)");
  FLING_CHECK(!latency || (*latency >= 0 && std::isfinite(*latency)), "", "--latency",
              latency ? std::to_string(*latency) : "", "must be a time >= 0 s");
}

ControllerSettings controller_defaults(const Scene& scene) {
  ControllerSettings s;
  if (!scene.spec.control) return s;
  const ControlSpec& c = *scene.spec.control;
  if (c.tick) {
    const double m = *c.tick / scene.spec.time_step;
    FLING_CHECK(std::abs(m - std::round(m)) <= 1e-9 * m && std::round(m) >= 1, scene.spec.file, c.where + "/tick",
                std::to_string(*c.tick), "must be a multiple of the time step h = ", scene.spec.time_step, " s");
    s.tick = *c.tick;
  }
  if (c.iterations) s.iterations = *c.iterations;
  if (c.time_budget) s.time_budget = *c.time_budget;
  return s;
}

void ControllerSettings::set_latency(const std::string& text, const std::string& where) {
  cpu_clock = text == "cpu";
  latency.reset();
  if (text == "cpu" || text == "wall") return;
  std::size_t used = 0;
  double v = -1;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
  }
  FLING_CHECK(used == text.size() && v >= 0 && std::isfinite(v), "", where, text, "expected wall, cpu or a time >= 0 s");
  latency = v;
}

double ClosedLoopRun::max_real_time_factor() const { return mean_of(ticks, tick_period, true); }
double ClosedLoopRun::mean_real_time_factor() const { return mean_of(ticks, tick_period, false); }

ClosedLoopRun run_closed_loop(const Scene& scene, const MatX& plan, const PlantSpec& plant_spec,
                              const ControllerSettings& settings, const TickCallback& on_tick) {
  FLING_CHECK(scene.spec.objective.has_value(), scene.spec.file, "/objective", "",
              "a closed loop reports its task: the scene needs an objective");
  FLING_CHECK(!scene.spec.solver.spline, scene.spec.file, "/solver/controls/spline", "",
              "the closed loop re-plans per-step controls: load the scene with closed_loop_scene");
  settings.validate(scene);
  const int n = scene.spec.steps, nc = scene.robot->num_controlled();
  FLING_CHECK(plan.rows() == n && plan.cols() == nc, scene.spec.file, "plan", std::to_string(plan.rows()) + " rows",
              "the plan needs one row of ", nc, " joint values per step (", n, ")");
  const std::clock_t cpu = std::clock();
  const auto start = Clock::now();
  const double h = scene.spec.time_step;
  const int hist = scene.model->scheme().history_size();

  ClosedLoopRun run;
  run.settings = settings;
  run.plant = build_plant(scene, plant_spec);
  const int refine = run.plant.spec.refine;
  const double hf = run.plant.scene->spec.time_step;
  const int m = settings.tick > 0 ? static_cast<int>(std::round(settings.tick / h)) : 1;
  run.tick_period = settings.kind == ControllerKind::mpc ? m * h : h;

  Command command(scene, plan);
  PlantLoop loop(run.plant);
  std::optional<FeedbackLaw> law;
  if (settings.kind == ControllerKind::feedback) {
    IlqrOptions o;
    o.second_order = settings.second_order;
    o.lambda = settings.gains_lambda;
    law = feedback_gains(build_problem(scene, scene_objective(scene)), plan, o);
  }
  const std::vector<int> path_nodes = task_path_nodes(scene);
  std::optional<MarkerObserver> observer;
  std::mt19937_64 rng(run.plant.spec.noise.seed);
  std::normal_distribution<double> noise(0.0, 1.0);
  if (!settings.markers.empty()) {
    run.markers = locate_markers(scene.mesh, settings.markers, settings.markers_file);
    observer.emplace(scene, run.markers, run.plant.spec.noise.position, settings.observer_energy);
  }
  // What the controller knows of the object at model step s: the plant's states, or the estimate.
  const auto observed_history = [&](int s, int size) {
    return observer ? observer->history(size) : loop.measured_history(s, refine, size);
  };

  // Updates computed at a tick and not yet in force: each takes over the command at its applied_at.
  struct Update {
    TickRecord record;
    MatX rows;  ///< u_first … as the update wants them (empty: nothing to apply)
    int first = 0;
  };
  std::deque<Update> pending;
  MatX current = plan;  // the plan the controller holds (MPC: its latest)
  bool ok = true;
  for (int s = 0; s < n && ok; ++s) {
    if (observer && s > 0) {
      VecX y = marker_positions(run.markers, loop.simulation().state(s * refine));
      for (Eigen::Index k = 0; k < y.size(); ++k) y[k] += run.plant.spec.noise.position * noise(rng);
      observer->update(command.step_control(s - 1), y);
      const VecX error = observer->estimates().back() - loop.simulation().state(s * refine);
      double worst = 0;
      for (Eigen::Index k = 0; k < error.size() / 3; ++k) worst = std::max(worst, error.segment<3>(3 * k).norm());
      run.estimate_node_error.push_back(worst);
      if (!path_nodes.empty())
        run.estimate_error.push_back((mean_position(observer->estimates().back(), path_nodes) -
                                      mean_position(loop.simulation().state(s * refine), path_nodes)).norm());
    }
    if (law) {
      const auto t0 = Clock::now();
      const double c0 = thread_cpu_seconds();
      const History measured = observed_history(s, law->state_blocks[static_cast<size_t>(s)]);
      const VecX z = measured_stage_state(*law, measured, command, s);
      const size_t i = static_cast<size_t>(s);
      Update u{{}, (law->controls.row(s).transpose() + law->gains[i] * (z - law->nominal[i])).transpose(), s};
      u.record.step = s;
      u.record.time = s * h;
      u.record.compute_seconds = seconds_since(t0);
      u.record.cpu_seconds = thread_cpu_seconds() - c0;
      u.record.latency = settings.latency.value_or(settings.cpu_clock ? u.record.cpu_seconds : u.record.compute_seconds);
      u.record.applied_at = u.record.time + u.record.latency;
      pending.push_back(u);
    }
    if (settings.kind == ControllerKind::mpc && pending.empty() && s % m == 0 && s + m < n) {
      const auto t0 = Clock::now();
      const double c0 = thread_cpu_seconds();
      Update u;
      TickRecord& t = u.record;
      t.step = s;
      t.time = s * h;
      // The steps [s, s + m) run while this update computes: predict them under the plan, re-plan after them.
      const History measured = observed_history(s, hist);
      std::vector<VecX> committed_anchors;
      for (int i = s; i < s + m; ++i) committed_anchors.push_back(scene.anchors_for(current.row(i).transpose()));
      const Trajectory ahead = rollout(*scene.model, measured, committed_anchors);
      if (ahead.ok()) {
        MidMotionStart from;
        from.step = s + m;
        for (int l = 0; l < hist; ++l) from.history.push_back(ahead.state(m - l));
        from.last_controls = current.row(s + m - 1).transpose();
        from.controls_before = s + m >= 2 ? VecX(current.row(s + m - 2).transpose()) : scene.initial_controls;
        const Problem problem = build_remaining_problem(scene, from);
        NewtonSolverOptions o;
        o.max_iterations = settings.iterations;
        o.time_limit = settings.time_budget;
        const SolveResult r = solve_newton(problem, current.bottomRows(n - s - m), o);
        t.iterations = r.iterations();
        t.status = std::string(to_string(r.status));
        t.objective = r.objective;
        u.first = s;
        u.rows.resize(n - s, nc);
        u.rows.topRows(m) = current.middleRows(s, m);
        u.rows.bottomRows(n - s - m) = r.controls;
        // The predicted motion from t_s: the committed steps, then the new plan's rollout.
        std::vector<VecX> predicted(ahead.states.begin(), ahead.states.end());
        predicted.insert(predicted.end(), r.trajectory.states.begin() + 1, r.trajectory.states.end());
        std::vector<VecX> full(static_cast<size_t>(s), predicted.front());  // the task reads only steps > s
        full.insert(full.end(), predicted.begin(), predicted.end());
        for (const TaskMetric& k : task_metrics(scene, full))
          if (k.step > s) t.predicted.push_back(k);
        if (!path_nodes.empty())
          for (const VecX& x : predicted) t.predicted_path.push_back(mean_position(x, path_nodes));
      } else {
        t.status = "prediction_failed";
      }
      t.compute_seconds = seconds_since(t0);
      t.cpu_seconds = thread_cpu_seconds() - c0;
      t.latency = settings.latency.value_or(settings.cpu_clock ? t.cpu_seconds : t.compute_seconds);
      t.applied_at = t.time + t.latency;
      pending.push_back(u);
    }
    for (int j = s * refine; j < (s + 1) * refine && ok; ++j) {
      // The command is a function of time: an update in force from t_a within this plant step changes it
      // after t_a only (Command::replace_after), and the tracking integrates across t_a exactly.
      while (!pending.empty() && pending.front().record.applied_at <= (j + 1) * hf + 1e-12) {
        const Update& u = pending.front();
        if (u.rows.rows() > 0) {
          command.replace_after(u.record.applied_at, u.rows, u.first);
          current.bottomRows(u.rows.rows()) = u.rows;
        }
        run.ticks.push_back(u.record);
        if (on_tick) on_tick(run.ticks.back());
        pending.pop_front();
      }
      ok = loop.advance_to(j + 1, command);
    }
  }
  for (Update& u : pending) {  // in force only after the motion's end: recorded, never applied
    run.ticks.push_back(u.record);
    if (on_tick) on_tick(run.ticks.back());
  }
  run.command = command.trajectory();
  run.executed = loop.executed();
  run.states = loop.simulation().states();
  run.ok = ok;
  if (!ok) run.failure = loop.simulation().failure();
  if (ok) run.task = task_metrics(*run.plant.scene, run.states);
  run.seconds = seconds_since(start);
  run.cpu_seconds = static_cast<double>(std::clock() - cpu) / CLOCKS_PER_SEC;
  return run;
}

Scene closed_loop_scene(const std::string& path) {
  SceneSpec spec = read_scene(path);
  spec.solver.spline.reset();
  return build_scene(spec);
}

std::string write_closed_loop_folder(const std::string& dir, const Scene& scene, const ClosedLoopRun& run) {
  begin_result_folder(dir);
  std::vector<ViewerPrediction> predictions;
  for (const TickRecord& t : run.ticks)
    if (!t.predicted_path.empty())
      predictions.push_back({"update at t = " + std::to_string(t.time) + " s", t.applied_at, t.predicted_path});
  ResultFiles files = write_result_files(dir, *run.plant.scene, run.states, run.executed, "control", {}, 1, predictions);
  JointTrajectory sent{controlled_names(*scene.robot), run.command.times, run.command.positions, ""};
  write_joint_trajectory_csv(path_in(dir, "command.csv"), sent);
  files.add("command", path_in(dir, "command.csv"));
  {
    OutputFile ticks(path_in(dir, "ticks.csv"));
    ticks.stream() << "step,time,compute_seconds,cpu_seconds,latency,applied_at,iterations,status,objective\n";
    for (const TickRecord& t : run.ticks)
      ticks.stream() << t.step << ',' << t.time << ',' << t.compute_seconds << ',' << t.cpu_seconds << ',' << t.latency
                     << ',' << t.applied_at << ',' << t.iterations << ',' << t.status << ',' << t.objective << '\n';
    ticks.close();
    files.add("ticks", ticks.path());
  }
  const std::vector<int> nodes = task_path_nodes(scene);
  if (!nodes.empty()) {
    OutputFile path(path_in(dir, "path.csv"));
    path.stream() << "time,x,y,z\n";
    const double hf = run.plant.scene->spec.time_step;
    for (size_t j = 0; j < run.states.size(); ++j) {
      const Vec3 p = mean_position(run.states[j], nodes);
      path.stream() << static_cast<double>(j) * hf << ',' << p.x() << ',' << p.y() << ',' << p.z() << '\n';
    }
    path.close();
    files.add("path", path.path());
  }
  if (run.settings.kind == ControllerKind::mpc) {
    OutputFile predictions(path_in(dir, "predictions.csv"));
    predictions.stream() << "tick_step,step,time,x,y,z\n";
    const double h = scene.spec.time_step;
    for (const TickRecord& t : run.ticks)
      for (size_t k = 0; k < t.predicted_path.size(); ++k) {
        const Vec3& p = t.predicted_path[k];
        const int step = t.step + static_cast<int>(k);
        predictions.stream() << t.step << ',' << step << ',' << step * h << ',' << p.x() << ',' << p.y() << ',' << p.z()
                             << '\n';
      }
    predictions.close();
    files.add("predictions", predictions.path());
  }
  const std::string summary = closed_loop_summary_json(scene, run, &files);
  write_text_file(path_in(dir, "summary.json"), summary);
  return summary;
}

}  // namespace fling
