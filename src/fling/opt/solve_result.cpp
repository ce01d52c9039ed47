// SPDX-License-Identifier: MIT
#include "fling/opt/solve_result.hpp"

#include <algorithm>
#include <cmath>

#include "fling/core/error.hpp"

namespace fling {

std::string_view to_string(SolveStatus status) {
  switch (status) {
    case SolveStatus::converged_objective: return "converged_objective";
    case SolveStatus::converged_gradient: return "converged_gradient";
    case SolveStatus::max_iterations: return "max_iterations";
    case SolveStatus::line_search_failed: return "line_search_failed";
    case SolveStatus::initial_rollout_failed: return "initial_rollout_failed";
    case SolveStatus::converged_acceptable: return "converged_acceptable";
    case SolveStatus::infeasible: return "infeasible";
    case SolveStatus::solver_error: return "solver_error";
    case SolveStatus::interrupted: return "interrupted";
    case SolveStatus::time_limit: return "time_limit";
  }
  return "?";
}

SolveStatus parse_solve_status(const std::string& text, const std::string& file, const std::string& field) {
  for (SolveStatus s : {SolveStatus::converged_objective, SolveStatus::converged_gradient, SolveStatus::max_iterations,
                        SolveStatus::line_search_failed, SolveStatus::initial_rollout_failed,
                        SolveStatus::converged_acceptable, SolveStatus::infeasible, SolveStatus::solver_error,
                        SolveStatus::interrupted, SolveStatus::time_limit})
    if (to_string(s) == text) return s;
  throw InputError(file, field, text, "not a solve status");
}

bool is_converged(SolveStatus status) {
  return status == SolveStatus::converged_objective || status == SolveStatus::converged_gradient ||
         status == SolveStatus::converged_acceptable;
}

void record_dynamics_residual(const Trajectory& traj, IterationLog& log) {
  double max = 0, sum2 = 0;
  if (traj.data.size() == traj.steps.size()) {
    for (const StepData& d : traj.data) max = std::max(max, d.g.lpNorm<Eigen::Infinity>()), sum2 += d.g.squaredNorm();
  } else {
    for (const StepRecord& r : traj.steps) max = std::max(max, r.residual_norm), sum2 += r.residual_norm * r.residual_norm;
  }
  log.constraint_violation = max;
  log.constraint_violation_norm = std::sqrt(sum2);
}

bool out_of_time(double time_limit, const std::vector<IterationLog>& log, double seconds_now) {
  if (time_limit <= 0) return false;
  const double last = log.size() >= 2 ? log.back().seconds - log[log.size() - 2].seconds : 0.0;
  return seconds_now + last > time_limit;
}

}  // namespace fling
