// SPDX-License-Identifier: MIT
#pragma once
/// A solve's checkpoint (DIR/checkpoint.json during `fling solve`): the best iterate, the solver's state and
/// log, and the settings it runs with, rewritten atomically after every iteration, so a kill loses at most
/// the current iteration and `fling solve --resume DIR` continues exactly where it stopped (the same
/// iterates, bit for bit). Newton, iLQR and DDP, single solves and the accuracy loop (with the levels done);
/// Ipopt's state lives inside Ipopt.
#include <optional>
#include <string>
#include <vector>

#include "fling/api/solve_settings.hpp"
#include "fling/opt/solve_result.hpp"

namespace fling {

struct SolveCheckpoint {
  std::string scene_file;
  /// solver, hessian, max_iterations, refine, knot_spacing, export_rate, accuracy, accuracy_levels
  SolveSettings settings;
  MatX decision;  ///< the best iterate: U (n × n_c), or a spline's free knots; at a level's start its initial one
  /// The solver state at the start of its next iteration, and the log; unset at an accuracy level's start.
  std::optional<SolveResume> resume;
  /// An accuracy-controlled solve: the levels done (decision and resume are the next level's).
  std::optional<std::vector<AccuracyLevel>> accuracy_levels;
};

/// Atomically (io/output_file.hpp).
void write_checkpoint(const std::string& path, const SolveCheckpoint& checkpoint);
/// write_checkpoint to settings.checkpoint of a solve of `scene_file` at `decision`, with the solver's state
/// (unset at an accuracy level's start) and, for an accuracy-controlled solve, the levels done.
void write_solve_checkpoint(const std::string& scene_file, const SolveSettings& settings, const MatX& decision,
                            std::optional<SolveResume> state, const std::vector<AccuracyLevel>* levels_done = nullptr);
/// InputError naming the file and the field for a missing or malformed checkpoint.
SolveCheckpoint read_checkpoint(const std::string& path);

}  // namespace fling
