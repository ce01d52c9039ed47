// SPDX-License-Identifier: MIT
#include "fling/opt/robust/robust_newton.hpp"

#include <Eigen/Cholesky>
#include <chrono>
#include <cmath>

#include "fling/core/interrupt.hpp"
#include "fling/core/serial_products.hpp"
#include "fling/opt/line_search.hpp"

namespace fling {
namespace {

MatX reshaped(const VecX& d, int n, int nc) {
  MatX D(n, nc);
  for (int i = 0; i < n; ++i) D.row(i) = d.segment(static_cast<Eigen::Index>(i) * nc, nc).transpose();
  return D;
}

void keep(SolveResult& r, const RobustEvaluation& e, const MatX& U) {
  r.controls = U;
  const Trajectory& t = e.trajectories[0];  // without its step data (factors are not copyable)
  r.trajectory = Trajectory{};
  r.trajectory.initial_history = t.initial_history;
  r.trajectory.states = t.states;
  r.trajectory.steps = t.steps;
  r.trajectory.failed_step = t.failed_step;
  r.objective = e.objective;
  r.term_values.assign(e.task_values.data(), e.task_values.data() + e.task_values.size());
  r.term_values.push_back(e.controls_value);
}

}  // namespace

SolveResult solve_robust_newton(const RobustProblem& problem, const MatX& U0, const NewtonSolverOptions& options,
                                const std::function<void(const IterationLog&)>& on_iteration, const SolveHooks& hooks) {
  options.validate();
  const SerialEigenProducts serial_products;
  auto start = std::chrono::steady_clock::now();
  const auto since = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
  const int n = problem.num_steps(), nc = problem.num_controls();
  SolveResult r;
  MatX U = U0;
  RobustEvaluation e = robust_evaluate(problem, U, true);
  if (!e.ok) {
    r.status = SolveStatus::initial_rollout_failed;
    r.controls = U;
    return r;
  }
  keep(r, e, U);
  RobustDerivatives d = robust_derivatives(problem, e, U, true);
  double lambda_rel = 0;  // λ relative to s = mean |diag H|
  int first_iteration = 1;
  if (hooks.resume) {  // the iterate is U0; its log entry is the checkpoint's last
    r.log = hooks.resume->log;
    lambda_rel = hooks.resume->state.lambda;
    first_iteration = hooks.resume->state.iteration + 1;
    if (!r.log.empty())
      start -= std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(r.log.back().seconds));
  } else {
    IterationLog first;
    first.objective = e.objective;
    first.gradient_norm = d.gradient.norm();
    first.seconds = since();
    r.log.push_back(first);
    if (on_iteration) on_iteration(first);
    if (hooks.on_iterate) hooks.on_iterate(r, SolverState{0, lambda_rel});
  }
  r.status = SolveStatus::max_iterations;
  for (int it = first_iteration; it <= options.max_iterations; ++it) {
    if (stop_requested()) {
      r.status = SolveStatus::interrupted;
      break;
    }
    if (d.gradient.norm() <= options.gradient_tolerance) {
      r.status = SolveStatus::converged_gradient;
      break;
    }
    const double s = std::max(d.hessian.diagonal().cwiseAbs().mean(), 1e-300);
    bool accepted = false;
    double alpha = 1;
    int rollouts = 0;
    RobustEvaluation candidate;
    MatX Uc;
    for (;;) {  // λ attempts
      MatX A = d.hessian;
      A.diagonal().array() += lambda_rel * s;
      Eigen::LLT<MatX> llt(A);
      if (llt.info() != Eigen::Success) {
        lambda_rel = std::max(options.lambda_min, lambda_rel * options.lambda_factor);
        if (lambda_rel > options.lambda_max) break;
        continue;
      }
      const VecX step = -llt.solve(d.gradient);
      const double slope = d.gradient.dot(step);
      const bool last = lambda_rel * options.lambda_factor * options.lambda_factor > options.lambda_max;
      const int halvings = line_search_halvings(last, options.max_line_search);
      alpha = 1;
      for (int k = 0; k <= halvings; ++k, alpha *= 0.5) {
        Uc = U + alpha * reshaped(step, n, nc);
        candidate = robust_evaluate(problem, Uc, false);
        ++rollouts;
        if (candidate.ok && candidate.objective <= e.objective + options.armijo * alpha * slope &&
            keep_step_data(problem, Uc, candidate)) {
          accepted = true;
          break;
        }
      }
      if (accepted || at_round_off(-slope, e.objective)) break;
      lambda_rel = std::max(options.lambda_min, lambda_rel * options.lambda_factor * options.lambda_factor);
      if (lambda_rel > options.lambda_max) break;
    }
    if (!accepted) {
      r.status = at_round_off(0, e.objective) ? SolveStatus::converged_objective : SolveStatus::line_search_failed;
      break;
    }
    const double previous = e.objective;
    U = Uc;
    e = std::move(candidate);
    keep(r, e, U);
    d = robust_derivatives(problem, e, U, true);
    const bool stalled = objective_stalled(r.log, e.objective, options.relative_decrease);
    IterationLog log;
    log.iteration = it;
    log.objective = e.objective;
    log.gradient_norm = d.gradient.norm();
    log.lambda = lambda_rel * s;
    log.alpha = alpha;
    log.rollouts = rollouts * static_cast<int>(problem.variants.size());
    log.seconds = since();
    r.log.push_back(log);
    if (on_iteration) on_iteration(log);
    if (alpha == 1.0) lambda_rel = lambda_rel / options.lambda_factor < options.lambda_min ? 0 : lambda_rel / options.lambda_factor;
    else if (alpha == 0.5) lambda_rel = std::max(options.lambda_min, lambda_rel * std::sqrt(options.lambda_factor));
    else lambda_rel = std::max(options.lambda_min, lambda_rel * options.lambda_factor);
    if (hooks.on_iterate) hooks.on_iterate(r, SolverState{it, lambda_rel});
    if ((alpha == 1.0 && previous - e.objective <= options.relative_decrease * std::abs(previous)) || stalled) {
      r.status = SolveStatus::converged_objective;
      break;
    }
  }
  return r;
}

}  // namespace fling
