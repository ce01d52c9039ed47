// SPDX-License-Identifier: MIT
#pragma once
/// A solve's checkpoint (DIR/checkpoint.json during `fling solve`): the best iterate, the solver's state and
/// log, and the settings it runs with, rewritten atomically after every iteration, so a kill loses at most
/// the current iteration and `fling solve --resume DIR` continues exactly where it stopped (the same
/// iterates, bit for bit). Newton, iLQR and DDP; Ipopt's state lives inside Ipopt.
#include <optional>
#include <string>

#include "fling/api/solve_settings.hpp"
#include "fling/opt/solve_result.hpp"

namespace fling {

struct SolveCheckpoint {
  std::string scene_file;
  SolveSettings settings;  ///< solver, hessian, max_iterations, refine, knot_spacing, export_rate
  MatX decision;           ///< the best iterate: U (n × n_c), or a spline's free knots
  SolveResume resume;      ///< the solver state at the start of its next iteration, and the log
};

/// Atomically (io/output_file.hpp).
void write_checkpoint(const std::string& path, const SolveCheckpoint& checkpoint);
/// InputError naming the file and the field for a missing or malformed checkpoint.
SolveCheckpoint read_checkpoint(const std::string& path);

}  // namespace fling
