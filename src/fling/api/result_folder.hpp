// SPDX-License-Identifier: MIT
#pragma once
/// A result folder: what users look at after `fling simulate` / `fling solve` (or Python's write_results):
/// the mesh's ParaView series and states CSV; for robot scenes the robot's link frames (ParaView + CSV) and
/// the joint trajectory (controls.csv, joint_trajectory.json); the browser viewer's index.html; for solves
/// convergence.csv and DDP's feedback gains; summary.json.
///
/// Durable: every file is written to a temporary and renamed into place (io/output_file.hpp), and
/// summary.json goes last, as the mark that the folder is complete. A run first removes an earlier run's
/// summary.json, so an unfinished run never looks finished.
#include <string>
#include <utility>
#include <vector>

#include "fling/api/simulate_scene.hpp"
#include "fling/api/solve_scene.hpp"
#include "fling/io/viewer_page.hpp"

namespace fling {

/// The files of a result folder by role ("mesh", "states", "controls", …), as summary.json's "files" lists
/// them.
struct ResultFiles {
  std::vector<std::pair<std::string, std::string>> paths;
  int viewer_frame_stride = 1;  ///< index.html shows every this-th frame (and the last): its size budget
  void add(const std::string& role, const std::string& path) { paths.emplace_back(role, path); }
};

/// Creates `dir` and removes an earlier run's summary.json (the folder is incomplete until a new one lands).
void begin_result_folder(const std::string& dir);

/// The folder's series, CSVs and viewer page for `states` (x_0 … x_k) and, for robot scenes, `controls`
/// (rows u_0 … u_{n−1}). `command`: "simulate" or "solve", for the viewer's title; `convergence`: the
/// solver's log (the viewer's convergence plot), empty for a simulation. `every`: the ParaView series hold every
/// every-th frame (and the last) — a long simulation's thousands of files; the CSVs and the viewer all of them.
ResultFiles write_result_files(const std::string& dir, const Scene& scene, const std::vector<VecX>& states,
                               const MatX& controls, const std::string& command,
                               const std::vector<IterationLog>& convergence, int every = 1,
                               const std::vector<ViewerPrediction>& predictions = {});

/// One row per iteration: objective, gradient norm, λ, α, rollouts, the time split, the dynamics' violation.
void write_convergence_csv(const std::string& path, const std::vector<IterationLog>& log);
/// DDP's K_i (n_c × #z per step, z the augmented state of Eq. 28): one row per (step, controlled joint).
void write_feedback_gains_csv(const std::string& path, const Scene& scene, const std::vector<MatX>& gains);

/// A written folder: its files and summary.json's text.
struct ResultFolder {
  ResultFiles files;
  std::string summary;
};
/// Everything of a solve (on plan.scene) into `dir`, summary.json last. A spline plan's controls.csv and
/// joint_trajectory.json are its robot-rate export (exact positions, velocities, accelerations).
ResultFolder write_solve_folder(const std::string& dir, const ScenePlan& plan, int every = 1);
/// Everything of a simulation into `dir`, summary.json last.
ResultFolder write_simulation_folder(const std::string& dir, const Scene& scene, const SceneSimulation& simulation,
                                     int every = 1);

}  // namespace fling
