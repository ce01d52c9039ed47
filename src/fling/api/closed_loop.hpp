// SPDX-License-Identifier: MIT
#pragma once
/// A plan run on the plant with the controller in the loop (`fling control`, Python's fling.control()): open
/// loop (the plan as commanded, as `fling execute`), the DDP backward pass's feedback law u = ū + K (z − z̄)
/// at every step, or model-predictive control — every tick, the remaining horizon re-solved from the plant's
/// measured state, warm-started from the current plan, within a compute budget. Real time is accounted for:
/// a re-plan started at t holds from t + its compute time on (measured, or a fixed latency), the plant runs on
/// the previous plan meanwhile, and the steps under way while it computes are committed to the old plan.
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "fling/api/execute_plan.hpp"
#include "fling/ident/markers.hpp"
#include "fling/scene/scene.hpp"
#include "fling/scene/scene_problem.hpp"

namespace fling {

enum class ControllerKind { open_loop, feedback, mpc };
std::string_view to_string(ControllerKind kind);
/// "open_loop", "feedback" or "mpc"; InputError naming `where` otherwise.
ControllerKind parse_controller(const std::string& name, const std::string& where);

struct ControllerSettings {
  ControllerKind kind = ControllerKind::mpc;
  /// MPC: the time between re-plans, a multiple of the scene's h (0: h). The plan's steps within one tick of
  /// a re-plan's start are committed (they run while it computes).
  double tick = 0;
  int iterations = 1;       ///< MPC: Gauss–Newton iterations per re-plan (≥ 1)
  double time_budget = 0;   ///< MPC: s per re-plan, the solver's time_limit (0: only `iterations`)
  /// What an update's latency is: its measured wall time, or its thread's CPU time (on a shared machine, what
  /// the update itself spent), unless a fixed latency, s, is given (reproducible runs).
  bool cpu_clock = false;
  std::optional<double> latency;
  bool second_order = true;  ///< feedback: DDP's gains (with its tensor terms) or iLQR's
  /// feedback: λ added to Q_uu in the backward pass (larger: gentler gains, for a plant far from the model)
  double gains_lambda = 1e-6;
  /// What the controller sees: empty, the plant's full state; else only these markers, with the plant's
  /// noise, from which a MarkerObserver estimates the model's state at every step.
  std::vector<MarkerSpec> markers;
  std::string markers_file = "markers";  ///< where `markers` came from, for errors
  double observer_energy = 1e-3;  ///< e of MarkerObserver, J
  void validate(const Scene& scene) const;  ///< InputError naming the setting
  /// From "wall", "cpu" or a time in seconds (the command line's --latency); InputError naming `where`.
  void set_latency(const std::string& text, const std::string& where = "--latency");
};

/// One controller update.
struct TickRecord {
  int step = 0;              ///< the model step s whose measured state it read (t_s = s·h)
  double time = 0;           ///< t_s, s
  double compute_seconds = 0;  ///< wall time of the update
  double cpu_seconds = 0;    ///< this thread's CPU time of it
  double latency = 0;        ///< what was accounted: compute_seconds, or the fixed latency
  double applied_at = 0;     ///< the plant time from which its command holds, s
  int iterations = 0;        ///< MPC: solver iterations
  std::string status;        ///< MPC: the solver's status
  double objective = 0;      ///< MPC: the remaining horizon's predicted objective
  std::vector<TaskMetric> predicted;  ///< MPC: the task as this update predicts it (the scene's step numbers)
  std::vector<Vec3> predicted_path;   ///< MPC: the first target's (else velocity's) node mean at steps s … n
};

struct ClosedLoopRun {
  ControllerSettings settings;
  Plant plant;
  CommandedTrajectory command;  ///< what was sent to the robot, as finally known (samples ascending)
  MatX executed;                ///< the joints after tracking, at the plant's steps
  std::vector<VecX> states;     ///< the plant's motion (its finer grid)
  bool ok = false;
  std::string failure;
  std::vector<TaskMetric> task;  ///< on the plant's motion
  std::vector<TickRecord> ticks;
  double tick_period = 0;        ///< s (MPC: settings.tick; feedback: h)
  /// With markers: the estimate's error against the plant at every model step (m): of the tracked nodes'
  /// mean (the first target's, else velocity's: the task's point), and the largest over all nodes; and the
  /// markers' located embedding.
  std::vector<double> estimate_error, estimate_node_error;
  std::vector<Marker> markers;
  double cpu_seconds = 0, seconds = 0;
  /// The largest and the mean latency of an update over the tick period (≤ 1: keeps up with real time).
  double max_real_time_factor() const;
  double mean_real_time_factor() const;
};

/// The scene's "control" section as settings (the rest at their defaults); InputError naming the scene file
/// and the field for a tick that is not a multiple of h.
ControllerSettings controller_defaults(const Scene& scene);

using TickCallback = std::function<void(const TickRecord&)>;

/// Runs the plan `plan` (the scene's steps × n_c, row i = u_i at t_{i+1}) on the plant under the controller.
/// The scene must have a robot and an objective, and per-step controls (a scene whose solver section asks
/// for a spline: load it with closed_loop_scene). InputError for bad settings or plant overrides.
ClosedLoopRun run_closed_loop(const Scene& scene, const MatX& plan, const PlantSpec& plant,
                              const ControllerSettings& settings, const TickCallback& on_tick = {});

/// The scene file's spec without spline controls (MPC re-plans per step), built.
Scene closed_loop_scene(const std::string& path);

/// The result folder: the plant's motion as a simulation's (mesh.pvd, states.csv, robot.pvd, controls.csv =
/// the executed joints, index.html), command.csv (what was sent), ticks.csv (one row per update), path.csv
/// (the plant's path of the first target's, else velocity's, nodes), predictions.csv (MPC: each update's
/// predicted path of them), summary.json last. Returns summary.json's text.
std::string write_closed_loop_folder(const std::string& dir, const Scene& scene, const ClosedLoopRun& run);

}  // namespace fling
