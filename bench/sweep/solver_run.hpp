// SPDX-License-Identifier: MIT
#pragma once
/// One solver run on a sweep problem, reporting every iteration with wall and CPU time since the first
/// log entry (iteration 0: the initial rollout), so that time / iteration excludes the start.
#include <functional>
#include <string>

#include "fling/opt/solve_result.hpp"
#include "sweep_problem.hpp"

namespace fling {

struct SolverSetting {
  std::string solver = "newton";  ///< newton | ddp | ilqr | ipopt
  double lambda = 1e-6;           ///< iLQR/DDP: λ added to Q_uu (the start value when adaptive)
  bool adaptive = true;           ///< iLQR/DDP: adaptive λ schedule, else λ fixed
  int max_iterations = 10;
  /// Also measure the dynamics' violation at every iterate: max |g| over the steps. For Newton/DDP the
  /// iterate is re-simulated (outside the timed part); Ipopt reports its own iterate's violation.
  bool track_violation = false;
};

struct IterationSample {
  IterationLog log;
  double wall = 0, cpu = 0;  ///< s since iteration 0 (the callback's own measuring excluded)
  double violation = -1;     ///< max |g| (N); −1 when not tracked
};

/// True when this build has the Ipopt solver (fling_ipopt linked).
bool have_ipopt();

/// Runs the solver; `on_sample` sees every iteration including 0. Returns the solver's status name.
std::string run_solver(const SweepProblem& p, const SolverSetting& setting,
                       const std::function<void(const IterationSample&)>& on_sample);

}  // namespace fling
