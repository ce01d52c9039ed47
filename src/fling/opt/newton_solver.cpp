// SPDX-License-Identifier: MIT
#include "fling/opt/newton_solver.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

#include "fling/core/error.hpp"
#include "fling/core/serial_products.hpp"
#include "fling/core/interrupt.hpp"
#include "fling/core/stopwatch.hpp"
#include "fling/opt/solve_start.hpp"
#include "fling/opt/full_newton_hessian.hpp"
#include "fling/opt/gauss_newton.hpp"
#include "fling/opt/line_search.hpp"
#include "fling/opt/linearization.hpp"
#include "fling/opt/objective_derivatives.hpp"
#include "fling/opt/spline/decision_map.hpp"
#include "fling/opt/spline/knot_hessian.hpp"

namespace fling {

void NewtonSolverOptions::validate(const std::string& where) const {
  FLING_CHECK(max_iterations >= 0, "", where + "/max_iterations", std::to_string(max_iterations), "must be >= 0");
  FLING_CHECK(time_limit >= 0 && std::isfinite(time_limit), "", where + "/time_limit", std::to_string(time_limit),
              "must be a finite number of seconds >= 0 (0: none)");
  FLING_CHECK(relative_decrease >= 0, "", where + "/relative_decrease", std::to_string(relative_decrease),
              "must be >= 0");
  FLING_CHECK(gradient_tolerance >= 0, "", where + "/gradient_tolerance", std::to_string(gradient_tolerance),
              "must be >= 0");
  FLING_CHECK(max_line_search >= 1, "", where + "/max_line_search", std::to_string(max_line_search), "must be >= 1");
  FLING_CHECK(armijo > 0 && armijo < 0.5, "", where + "/armijo", std::to_string(armijo), "must lie in (0, 0.5)");
  FLING_CHECK(hessian == NewtonHessian::gauss_newton || hessian == NewtonHessian::full ||
                  hessian == NewtonHessian::hybrid || hessian == NewtonHessian::adaptive,
              "", where + "/hessian", std::to_string(static_cast<int>(hessian)), "must be gauss_newton, full, hybrid or adaptive");
  FLING_CHECK(lambda_min > 0 && lambda_max > lambda_min, "", where + "/lambda_min", std::to_string(lambda_min),
              "needs 0 < lambda_min < lambda_max");
  FLING_CHECK(lambda_factor > 1, "", where + "/lambda_factor", std::to_string(lambda_factor), "must be > 1");
}

namespace {

/// H in the decision variables v at the iterate: Gauss–Newton, or (with `tensor`) the exact Hessian where
/// `hessian` asks for it. `exact` reports which one it is.
MatX newton_hessian(const Problem& problem, const DecisionMap& map, const VecX& v, SolveResult& result,
                    const TrajectoryLinearization& lin, const ObjectiveDerivatives& d, const std::vector<VecX>& lambdas,
                    bool tensor, NewtonHessian hessian, double lambda, bool& exact) {
  exact = false;
  if (!tensor) {
    // Gauss–Newton needs only the rows of S the objective's curvature touches (a few targets' nodes), and
    // of those only the combinations in the range of that curvature (a node set's mean: 3 per term).
    const ObjectiveCurvature c = objective_curvature(d);
    if (c.basis.cols() == c.basis.rows()) {  // full rank: the rows themselves (as before)
      const MatX S_rows = sensitivity_rows(problem, result.trajectory, lin, c.rows);
      if (!map.is_spline()) return gauss_newton_hessian(S_rows, c.rows, d);
      // In the knots: S_rows (B⊗I) first, nothing of size (n·n_c)² (cost linear in n).
      MatX H = knot_gauss_newton_hessian(map.samples(), S_rows, c.rows, d);
      map.add_spline_terms_hessian(v, H);
      return H;
    }
    const MatX P = sensitivity_combinations(problem, result.trajectory, lin, c.rows, c.basis);
    if (!map.is_spline()) return gauss_newton_hessian(P, c, d);
    MatX H = knot_gauss_newton_hessian(map.samples(), P, c, d);
    map.add_spline_terms_hessian(v, H);
    return H;
  }
  if (map.is_spline()) {
    // dX/dK by one forward pass in the knots' columns, the tensor terms accumulated step by step.
    KnotHessians k = knot_newton_hessians(problem, result.trajectory, result.controls, lin, d, lambdas, map.samples());
    map.add_spline_terms_hessian(v, k.gauss_newton);
    map.add_spline_terms_hessian(v, k.full);
    exact = hessian == NewtonHessian::full;
    if (!exact) {
      MatX shifted = k.full;
      shifted.diagonal().array() += lambda;
      exact = Eigen::LLT<MatX>(shifted).info() == Eigen::Success;
    }
    return exact ? std::move(k.full) : std::move(k.gauss_newton);
  }
  // The tensor terms need every block of S.
  const MatX S = sensitivity_matrix(problem, result.trajectory, lin);
  const MatX H_gn = gauss_newton_hessian(S, d);
  MatX H_full = map.hessian(v, H_gn + adjoint_tensor_terms(problem, result.trajectory, result.controls, S, lambdas));
  MatX H = map.hessian(v, H_gn);
  // hybrid: the exact Hessian where it is positive definite with the current λ (the damping the step gets
  // anyway), Gauss–Newton elsewhere. Unshifted, a slightly indefinite exact Hessian in a curved valley sent
  // every iteration back to Gauss–Newton, whose model misses the valley's curvature: the two-arm cloth
  // crawled (λ cycling 2.4e-4 ↔ 2.4e-3, O −1e-4 relative per iteration) where the exact one converged.
  exact = hessian == NewtonHessian::full;
  if (!exact) {
    MatX shifted = H_full;
    shifted.diagonal().array() += lambda;
    exact = Eigen::LLT<MatX>(shifted).info() == Eigen::Success;
  }
  return exact ? H_full : H;
}

/// The adaptive Hessian's wait after its exact Hessian was rejected: 1, 2, 4, 4, … iterations of
/// Gauss–Newton before the next attempt (the indefinite stretch of a solve lasts tens of iterations on the
/// cloths; a longer wait would delay the quadratic tail where the exact Hessian turns positive definite).
constexpr int kMaxExactWait = 4;

/// An accepted step that decreased O by less than this, relative, marks Gauss–Newton's linear tail (where a
/// residual remains, its model misses the tensor terms' curvature): adaptive tries the exact Hessian from
/// there on, as after α ≤ 1/4 (docs/benchmarks.md, "What an iteration costs").
constexpr double kLinearTail = 1e-3;

/// The next λ after an accepted step: smaller after a full step, larger after a damped one (the quadratic
/// model overshot: contact, or curvature Gauss–Newton does not see), by √factor after a half step and by the
/// factor after a shorter one. Left unchanged after half steps, λ froze and every step was a half step: the
/// two-arm toss with its 1 cm sheet at 80 steps took α = 1/2 for 48 iterations in a row at λ = 0.26.
void update_damping(Damping& damping, double alpha, double factor) {
  if (alpha == 1.0) damping.lambda /= factor;
  else
    damping.lambda = std::clamp((alpha <= 0.25 ? factor : std::sqrt(factor)) * damping.lambda, damping.floor,
                                damping.ceiling);
}

}  // namespace

SolveResult solve_newton(const Problem& problem, const MatX& U0, const NewtonSolverOptions& options,
                         const std::function<void(const IterationLog&)>& on_iteration, const SolveHooks& hooks) {
  options.validate();
  const SerialEigenProducts serial_products;
  auto start = Clock::now();
  SolveResult result;
  IterationLog log;
  if (!start_solve(problem, U0, result, log)) return result;
  // The decision variables: U, or the spline's knots (U = B K + F, gradient and Hessian by the chain rule).
  const DecisionMap map(problem);

  const double factor = options.lambda_factor;
  Damping damping;
  bool exact_terms = options.hessian == NewtonHessian::full || options.hessian == NewtonHessian::hybrid;
  int exact_wait = 0, exact_backoff = 0;  // adaptive: see kMaxExactWait
  int first_iteration = 0;
  if (hooks.resume) {
    const SolverState& s = hooks.resume->state;
    result.log = hooks.resume->log;
    damping.lambda = s.lambda;
    exact_terms = exact_terms || s.exact_terms;
    exact_wait = s.exact_wait;
    exact_backoff = s.exact_backoff;
    first_iteration = s.iteration;
    if (!result.log.empty()) start = started_seconds_ago(result.log.back().seconds);
  }
  std::vector<StepData> spare_step_data;  // the rejected candidates' and replaced iterates', for the next rollouts
  for (int iteration = first_iteration;; ++iteration) {
    // Derivatives at the current (best) iterate.
    auto t0 = Clock::now();
    const TrajectoryRef t = trajectory_ref(problem, result.trajectory, result.controls);
    const ObjectiveDerivatives d = objective_derivatives(problem, t, true);
    const TrajectoryLinearization lin = linearize(problem, result.trajectory, result.controls);
    const bool adaptive = options.hessian == NewtonHessian::adaptive;
    const int wait_at_start = exact_wait, backoff_at_start = exact_backoff;  // a resume repeats this iteration
    const bool tensor = exact_terms && !(adaptive && exact_wait > 0);
    std::vector<VecX> lambdas;
    const VecX u = map.flatten(map.is_spline() ? result.knots : result.controls);
    const VecX gradient =
        map.gradient(u, adjoint_gradient(problem, result.trajectory, lin, d.dO_dX, d.dO_dU, tensor ? &lambdas : nullptr));
    bool exact = false;
    const MatX H =
        newton_hessian(problem, map, u, result, lin, d, lambdas, tensor, options.hessian, damping.lambda, exact);
    if (adaptive && exact_terms) {
      if (!tensor) --exact_wait;
      else if (exact) exact_backoff = 0;
      else exact_wait = exact_backoff = std::min(std::max(1, 2 * exact_backoff), kMaxExactWait);
    }
    log.derivative_seconds = seconds_since(t0);
    log.iteration = iteration;
    log.objective = result.objective;
    record_dynamics_residual(result.trajectory, log);
    log.gradient_norm = gradient.norm();
    log.seconds = seconds_since(start);
    // The resumed iteration's entry is the checkpoint's last.
    const bool resumed_here = hooks.resume && iteration == first_iteration;
    if ((iteration > 0 || result.log.empty()) && !resumed_here) {
      result.log.push_back(log);
      if (on_iteration) on_iteration(log);
    }
    if (hooks.on_iterate)
      hooks.on_iterate(result, SolverState{iteration, damping.lambda, exact_terms, false, wait_at_start, backoff_at_start});
    if (log.gradient_norm <= options.gradient_tolerance) {
      result.status = SolveStatus::converged_gradient;
      return result;
    }
    if (iteration == options.max_iterations || stop_requested()) {
      result.status = iteration == options.max_iterations ? SolveStatus::max_iterations : SolveStatus::interrupted;
      return result;
    }
    if (out_of_time(options.time_limit, result.log, seconds_since(start))) {
      result.status = SolveStatus::time_limit;
      return result;
    }

    // Direction (H + λI) d = −∇ and backtracking line search; every candidate is a rollout, a failed rollout
    // a rejected candidate. When no step is accepted, retry from the same derivatives with a larger λ
    // (Levenberg–Marquardt): a shorter step turned towards −∇, until λ reaches lambda_max·s.
    const double scale = std::max(H.diagonal().cwiseAbs().mean(), 1e-300);
    damping.floor = options.lambda_min * scale;
    damping.ceiling = options.lambda_max * scale;
    if (damping.lambda < damping.floor) damping.lambda = 0.0;
    double solve_seconds = 0.0;
    int rollouts = 0;
    t0 = Clock::now();
    for (;;) {
      const auto ts = Clock::now();
      Eigen::LLT<MatX> llt;
      for (;;) {
        MatX Hl = H;
        Hl.diagonal().array() += damping.lambda;
        llt.compute(Hl);
        if (llt.info() == Eigen::Success) break;
        if (!damping.grow(factor)) {  // also a NaN in H: no λ makes it positive definite
          result.status = SolveStatus::line_search_failed;
          return result;
        }
      }
      const VecX direction = llt.solve(-gradient);
      const double slope = gradient.dot(direction);
      solve_seconds += seconds_since(ts);
      // A predicted decrease at round-off level of O: nothing left to gain (a line search would only accept
      // noise). With λ ≤ s the damped prediction is a fair lower bound of the undamped one.
      if (damping.lambda <= scale && at_round_off(-slope, result.objective)) {
        result.status = SolveStatus::converged_objective;
        return result;
      }

      const bool last_attempt = damping.last_attempt(factor * factor);
      const double lambda = damping.lambda;
      const LineSearchStep step = backtracking_line_search(
          problem, line_search_halvings(last_attempt, options.max_line_search),
          [&](double alpha, Candidate& c) {
            const VecX v = u + alpha * direction;
            c.controls = map.controls(v);
            if (map.is_spline()) c.knots = map.unflatten(v);
            c.trajectory = simulate(problem, c.controls, false, &spare_step_data);
            return c.trajectory.ok();
          },
          [&](double alpha, double value) { return value <= result.objective + options.armijo * alpha * slope; },
          [&](Candidate& c) { return keep_step_data(problem, c.controls, c.trajectory, &spare_step_data); }, result,
          &spare_step_data);
      rollouts += step.rollouts;
      if (step.accepted) {
        const double alpha = step.alpha;
        const double previous = step.previous_objective;
        if (options.hessian == NewtonHessian::adaptive &&
            (alpha <= 0.25 || previous - result.objective < kLinearTail * std::abs(previous)))
          exact_terms = true;
        log = accepted_step_log(lambda, alpha, exact, rollouts, solve_seconds, seconds_since(t0) - solve_seconds);
        update_damping(damping, alpha, factor);
        // A tiny decrease means convergence only for a full, undamped step: a damped one may just be short.
        // At the largest λ a tiny decrease is all there is: O is not smooth here (measured on the 1 cm
        // two-arm toss: a 1e-7 rad perturbation makes the sheet buckle in some step, O jumps by 40 %), and
        // the next iterations would only repeat this step — stop rather than crawl. Three tiny decreases in a
        // row, whatever their λ, mean the objective has stalled: converged.
        const bool tiny = previous - result.objective <= options.relative_decrease * std::abs(previous);
        const bool undamped_full_step = alpha == 1.0 && lambda <= damping.floor;
        const bool stalled = objective_stalled(result.log, result.objective, options.relative_decrease);
        if ((tiny && (undamped_full_step || last_attempt)) || stalled) {
          finish_solve(problem, iteration + 1, start,
                       undamped_full_step || stalled ? SolveStatus::converged_objective : SolveStatus::line_search_failed,
                       result, log, on_iteration);
          return result;
        }
        break;
      }
      if (last_attempt) {
        result.status = SolveStatus::line_search_failed;
        return result;
      }
      damping.grow(factor * factor);
    }
  }
}

}  // namespace fling
