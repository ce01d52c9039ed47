// SPDX-License-Identifier: MIT
#include "fling/opt/ddp_solver.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

#include "fling/core/error.hpp"
#include "fling/core/interrupt.hpp"
#include "fling/core/stopwatch.hpp"
#include "fling/opt/ddp_sweep.hpp"
#include "fling/opt/line_search.hpp"
#include "fling/opt/linearization.hpp"
#include "fling/opt/objective_derivatives.hpp"
#include "fling/opt/solve_start.hpp"
#include "fling/opt/spline/decision_map.hpp"
#include "fling/opt/spline/knot_sweep.hpp"

namespace fling {

void IlqrOptions::validate(const std::string& where) const {
  FLING_CHECK(max_iterations >= 0, "", where + "/max_iterations", std::to_string(max_iterations), "must be >= 0");
  FLING_CHECK(time_limit >= 0 && std::isfinite(time_limit), "", where + "/time_limit", std::to_string(time_limit),
              "must be a finite number of seconds >= 0 (0: none)");
  FLING_CHECK(max_line_search >= 1, "", where + "/max_line_search", std::to_string(max_line_search), "must be >= 1");
  FLING_CHECK(armijo > 0 && armijo < 1, "", where + "/armijo", std::to_string(armijo), "must lie in (0, 1)");
  FLING_CHECK(lambda >= 0, "", where + "/lambda", std::to_string(lambda), "must be >= 0");
  FLING_CHECK(lambda_factor > 1, "", where + "/lambda_factor", std::to_string(lambda_factor), "must be > 1");
  FLING_CHECK(lambda_min > 0 && lambda_max > lambda_min, "", where + "/lambda_min", std::to_string(lambda_min),
              "needs 0 < lambda_min < lambda_max");
}

namespace {

/// The adaptive λ after an accepted step: Nielsen's update after a full step (by how well the model predicted
/// it, ρ = actual / expected decrease: ÷3 when exactly, kept at half), × factor after a step that needed
/// α ≤ 1/4. A fixed ÷10 after every full step made λ cycle 0.1 ↔ 1 on the two-arm flip, every other step
/// cut to α = 1/4 (measured).
void update_damping(Damping& damping, double alpha, double rho, double factor) {
  if (alpha == 1.0)
    damping.lambda = std::max(damping.lambda * std::max(1.0 / 3.0, 1.0 - std::pow(2.0 * rho - 1.0, 3)), damping.floor);
  else if (alpha <= 0.25)
    damping.lambda = std::min(damping.lambda * factor, damping.ceiling);
}

}  // namespace

SolveResult solve_ilqr(const Problem& problem, const MatX& U0, const IlqrOptions& options,
                       const std::function<void(const IterationLog&)>& on_iteration, const SolveHooks& hooks) {
  options.validate();
  const StageLayout layout = make_stage_layout(problem);
  // With spline controls the stages stay the steps; those that start a knot interval choose its new knot.
  const DecisionMap map(problem);
  const std::vector<KnotStage> knot_schedule =
      problem.spline ? knot_stages(*problem.spline, problem.time_step(), problem.num_steps) : std::vector<KnotStage>{};
  auto start = Clock::now();
  SolveResult result;
  IterationLog log;
  if (!start_solve(problem, U0, result, log)) return result;
  auto t0 = Clock::now();
  Damping damping{options.lambda, options.lambda_min, options.lambda_max};
  // DDP's tensor terms pay near a minimum; far from it they make Q_uu indefinite (measured on the two-arm
  // cloths: λ = 1e3 at O = 28 where iLQR reaches O = 0.04 with λ = 1e-9). So DDP takes iLQR steps until one
  // is accepted in full (α = 1), and from then on its tensor terms wherever the sweep allows them; dropped
  // only for the retry after a failed line search.
  bool full_step_seen = false;
  bool tensor_terms = false;
  // The sweep's products are mid-sized (#z × #x × #x): Eigen's OpenMP-parallel GEMM spends more in its
  // barriers than it gains, 3× slower on a loaded 2-core machine (measured). Stages run in parallel instead
  // (all_stage_transitions); the sweep itself is sequential by nature.
  const SerialEigenProducts serial_products;
  int first_iteration = 0;
  if (hooks.resume) {
    const SolverState& s = hooks.resume->state;
    result.log = hooks.resume->log;
    damping.lambda = s.lambda;
    full_step_seen = s.full_step_seen;
    tensor_terms = s.exact_terms;
    first_iteration = s.iteration;
    if (!result.log.empty()) start = started_seconds_ago(result.log.back().seconds);
  }

  std::vector<StepData> spare_step_data;  // the rejected candidates' and replaced iterates', for the next passes
  SweepWorkspace workspace;  // the sweep's buffers, sized by the first sweep and reused by every later one
  for (int iteration = first_iteration;; ++iteration) {
    t0 = Clock::now();
    const TrajectoryLinearization lin = linearize(problem, result.trajectory, result.controls);
    const ObjectiveDerivatives d = objective_derivatives(problem, trajectory_ref(problem, result.trajectory, result.controls), false);
    log.iteration = iteration;
    log.objective = result.objective;
    record_dynamics_residual(result.trajectory, log);
    const VecX dO_dU = adjoint_gradient(problem, result.trajectory, lin, d.dO_dX, d.dO_dU);
    log.gradient_norm = (map.is_spline() ? map.gradient(map.flatten(result.knots), dO_dU) : dO_dU).norm();
    const bool done = log.gradient_norm <= options.gradient_tolerance || iteration == options.max_iterations;
    std::vector<StageTransition> transitions;
    if (!done) {
      const auto tt = Clock::now();
      transitions = all_stage_transitions(problem, result.trajectory, lin);
      log.transition_seconds = seconds_since(tt);
    }
    log.derivative_seconds = seconds_since(t0);
    log.seconds = seconds_since(start);
    if (!(hooks.resume && iteration == first_iteration)) {  // the resumed iteration's entry is the checkpoint's last
      result.log.push_back(log);
      if (on_iteration) on_iteration(log);
    }
    if (hooks.on_iterate) hooks.on_iterate(result, SolverState{iteration, damping.lambda, tensor_terms, full_step_seen});
    if (done) {
      result.status = log.gradient_norm <= options.gradient_tolerance ? SolveStatus::converged_gradient
                                                                      : SolveStatus::max_iterations;
      return result;
    }
    if (stop_requested()) {
      result.status = SolveStatus::interrupted;
      return result;
    }
    if (out_of_time(options.time_limit, result.log, seconds_since(start))) {
      result.status = SolveStatus::time_limit;
      return result;
    }

    // Backward pass and line search; when no step is accepted, retry from the same iterate (same
    // linearization) with a larger λ — more conservative steps — and without the tensor terms.
    int rollouts = 0;
    double backward_seconds = 0;
    t0 = Clock::now();
    for (;;) {
      BackwardPass bp;
      const auto tb = Clock::now();
      // As Newton's hybrid: the tensor terms when Q_uu + λI stays positive definite with them in every stage,
      // else the iLQR sweep at the same λ (raising λ instead, measured on the two-arm cloths, drove it to
      // 1e2 where the full steps crawled); λ grows only when the iLQR sweep fails too.
      bool tensor = tensor_terms;
      const auto sweep = [&] {
        return map.is_spline() ? knot_backward_pass(problem, layout, knot_schedule, result.trajectory, result.controls,
                                                    result.knots, transitions, damping.lambda, tensor, workspace, bp)
                               : backward_pass(problem, layout, result.trajectory, result.controls, transitions,
                                               damping.lambda, tensor, workspace, bp);
      };
      while (!sweep()) {
        if (tensor) {
          tensor = false;
          continue;
        }
        tensor = tensor_terms;
        if (!damping.grow(options.lambda_factor)) {
          result.status = SolveStatus::line_search_failed;
          return result;
        }
      }
      if (!map.is_spline()) result.feedback_gains = bp.K;  // a law on the knots is not a per-step law
      backward_seconds += seconds_since(tb);
      // A predicted decrease at round-off level of O: nothing left to gain (a line search would only accept
      // noise).
      if (damping.lambda <= options.lambda && at_round_off(-bp.dV1, result.objective)) {
        result.status = SolveStatus::converged_objective;
        return result;
      }

      const bool last_attempt = !options.adaptive || damping.last_attempt(options.lambda_factor);
      const double lambda = damping.lambda;
      const auto expected = [&](double alpha) { return -(alpha * bp.dV1 + alpha * alpha * bp.dV2); };
      const LineSearchStep step = backtracking_line_search(
          problem, line_search_halvings(last_attempt, options.max_line_search),
          [&](double alpha, Candidate& c) {
            return map.is_spline() ? knot_forward_pass(problem, layout, knot_schedule, result.trajectory,
                                                       result.controls, result.knots, bp, alpha, c.trajectory,
                                                       c.controls, c.knots, &spare_step_data)
                                   : forward_pass(problem, layout, result.trajectory, result.controls, bp, alpha,
                                                  c.trajectory, c.controls, &spare_step_data);
          },
          [&](double alpha, double value) {
            const double actual = result.objective - value;
            return actual > 0 && actual >= options.armijo * expected(alpha);
          },
          [&](Candidate& c) { return keep_step_data(problem, c.controls, c.trajectory, &spare_step_data); }, result,
          &spare_step_data);
      rollouts += step.rollouts;
      if (step.accepted) {
        const double alpha = step.alpha, previous = step.previous_objective;
        full_step_seen = full_step_seen || alpha == 1.0;
        tensor_terms = options.second_order && full_step_seen;
        log = accepted_step_log(lambda, alpha, tensor, rollouts, backward_seconds,
                                seconds_since(t0) - backward_seconds);
        if (options.adaptive) {
          const double rho = (previous - result.objective) / std::max(expected(alpha), 1e-300);
          update_damping(damping, alpha, rho, options.lambda_factor);
        }
        // A tiny decrease means convergence only for a full step with at most the initial λ: a damped one may
        // just be short; three in a row, whatever their λ, mean the objective has stalled.
        const bool tiny = previous - result.objective <= options.relative_decrease * std::abs(previous);
        if ((tiny && alpha == 1.0 && lambda <= options.lambda) ||
            objective_stalled(result.log, result.objective, options.relative_decrease)) {
          finish_solve(problem, iteration + 1, start, SolveStatus::converged_objective, result, log, on_iteration);
          return result;
        }
        break;
      }
      if (at_round_off(-bp.dV1, result.objective)) {
        result.status = SolveStatus::converged_objective;  // nothing left to gain above round-off
        return result;
      }
      tensor_terms = false;
      if (last_attempt) {
        result.status = SolveStatus::line_search_failed;
        return result;
      }
      damping.grow(options.lambda_factor);
    }
  }
}

FeedbackLaw feedback_gains(const Problem& problem, const MatX& U, const IlqrOptions& options) {
  options.validate();
  FLING_CHECK(!problem.spline, "", "/solver/controls/spline", "", "feedback gains need per-step controls, not a spline");
  const StageLayout layout = make_stage_layout(problem);
  const SerialEigenProducts serial_products;
  SolveResult nominal;
  IterationLog log;
  FLING_CHECK(start_solve(problem, U, nominal, log), "", "controls", nominal.trajectory.failure_message(problem.time_step()),
              "the plan's rollout failed: no trajectory to feed back around");
  const TrajectoryLinearization lin = linearize(problem, nominal.trajectory, nominal.controls);
  const std::vector<StageTransition> transitions = all_stage_transitions(problem, nominal.trajectory, lin);
  Damping damping{options.lambda, options.lambda_min, options.lambda_max};
  SweepWorkspace workspace;
  BackwardPass bp;
  bool tensor = options.second_order;
  while (!backward_pass(problem, layout, nominal.trajectory, nominal.controls, transitions, damping.lambda, tensor,
                        workspace, bp)) {
    if (tensor) {
      tensor = false;
      continue;
    }
    tensor = options.second_order;
    FLING_CHECK(damping.grow(options.lambda_factor), "", "lambda", std::to_string(damping.lambda),
                "no λ up to lambda_max makes Q_uu + λI positive definite: no feedback law");
  }
  FeedbackLaw law;
  law.gains = bp.K;
  law.controls = nominal.controls;
  law.lambda = damping.lambda;
  law.second_order = tensor;
  law.state_blocks.assign(layout.state_blocks.begin(), layout.state_blocks.end() - 1);
  law.control_blocks.assign(layout.control_blocks.begin(), layout.control_blocks.end() - 1);
  for (int i = 0; i < problem.num_steps; ++i)
    law.nominal.push_back(
        stage_state(layout, nominal.trajectory, nominal.controls, problem.initial_controls, problem.control_before_start, i));
  return law;
}

}  // namespace fling
