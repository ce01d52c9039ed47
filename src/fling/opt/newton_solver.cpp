// SPDX-License-Identifier: MIT
#include "fling/opt/newton_solver.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <chrono>
#include <cmath>

#include "fling/core/error.hpp"
#include "fling/core/interrupt.hpp"
#include "fling/opt/solve_start.hpp"
#include "fling/opt/full_newton_hessian.hpp"
#include "fling/opt/gauss_newton.hpp"
#include "fling/opt/linearization.hpp"
#include "fling/opt/spline/decision_map.hpp"

namespace fling {

void NewtonSolverOptions::validate(const std::string& where) const {
  FLING_CHECK(max_iterations >= 0, "", where + "/max_iterations", std::to_string(max_iterations), "must be >= 0");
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

/// Halvings of α per line search while λ can still grow (α ≥ 1/64); the last one, at lambda_max, uses
/// max_line_search.
constexpr int kDampedHalvings = 7;

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

}  // namespace

SolveResult solve_newton(const Problem& problem, const MatX& U0, const NewtonSolverOptions& options,
                         const std::function<void(const IterationLog&)>& on_iteration) {
  options.validate();
  const auto start = Clock::now();
  SolveResult result;
  IterationLog log;
  if (!start_solve(problem, U0, result, log)) return result;
  auto t0 = Clock::now();
  // The decision variables: U, or the spline's knots (U = B K + F, gradient and Hessian by the chain rule).
  const DecisionMap map(problem);

  double lambda = 0.0;
  bool exact_terms = options.hessian == NewtonHessian::full || options.hessian == NewtonHessian::hybrid;
  for (int iteration = 0;; ++iteration) {
    // Derivatives at the current (best) iterate.
    t0 = Clock::now();
    const TrajectoryRef t = trajectory_ref(problem, result.trajectory, result.controls);
    const ObjectiveDerivatives d = objective_derivatives(problem, t, true);
    const TrajectoryLinearization lin = linearize(problem, result.trajectory, result.controls);
    const bool tensor = exact_terms;
    std::vector<VecX> lambdas;
    const VecX u = map.flatten(map.is_spline() ? result.knots : result.controls);
    const VecX gradient =
        map.gradient(u, adjoint_gradient(problem, result.trajectory, lin, d.dO_dX, d.dO_dU, tensor ? &lambdas : nullptr));
    MatX H;
    bool exact = false;
    if (tensor) {
      // The tensor terms need every block of S.
      const MatX S = sensitivity_matrix(problem, result.trajectory, lin);
      const MatX H_gn = gauss_newton_hessian(S, d);
      MatX H_full = map.hessian(u, H_gn + adjoint_tensor_terms(problem, result.trajectory, result.controls, S, lambdas));
      H = map.hessian(u, H_gn);
      // hybrid: the exact Hessian where it is positive definite with the current λ (the damping the step gets
      // anyway), Gauss–Newton elsewhere. Unshifted, a slightly indefinite exact Hessian in a curved valley sent
      // every iteration back to Gauss–Newton, whose model misses the valley's curvature: the two-arm cloth
      // crawled (λ cycling 2.4e-4 ↔ 2.4e-3, O −1e-4 relative per iteration) where the exact one converged.
      exact = options.hessian == NewtonHessian::full;
      if (!exact) {
        MatX shifted = H_full;
        shifted.diagonal().array() += lambda;
        exact = Eigen::LLT<MatX>(shifted).info() == Eigen::Success;
      }
      if (exact) H = std::move(H_full);
    } else {
      // Gauss–Newton needs only the rows of S the objective's curvature touches (a few targets' nodes).
      const std::vector<int> rows = hessian_state_rows(d);
      H = map.hessian(u, gauss_newton_hessian(sensitivity_rows(problem, result.trajectory, lin, rows), rows, d));
    }
    log.derivative_seconds = since(t0);
    log.iteration = iteration;
    log.objective = result.objective;
    record_dynamics_residual(result.trajectory, log);
    log.gradient_norm = gradient.norm();
    log.seconds = since(start);
    if (iteration > 0 || result.log.empty()) {
      result.log.push_back(log);
      if (on_iteration) on_iteration(log);
    }
    if (log.gradient_norm <= options.gradient_tolerance) {
      result.status = SolveStatus::converged_gradient;
      return result;
    }
    if (iteration == options.max_iterations || stop_requested()) {
      result.status = iteration == options.max_iterations ? SolveStatus::max_iterations : SolveStatus::interrupted;
      return result;
    }

    // Direction (H + λI) d = −∇ and backtracking line search; every candidate is a rollout, a failed rollout
    // a rejected candidate. When no step is accepted, retry from the same derivatives with a larger λ
    // (Levenberg–Marquardt): a shorter step turned towards −∇, until λ reaches lambda_max·s.
    const double scale = std::max(H.diagonal().cwiseAbs().mean(), 1e-300);
    const double lambda_floor = options.lambda_min * scale;
    if (lambda < lambda_floor) lambda = 0.0;
    double solve_seconds = 0.0;
    bool nothing_left = false;
    int rollouts = 0;
    bool accepted = false;
    t0 = Clock::now();
    for (;;) {
      const auto ts = Clock::now();
      Eigen::LLT<MatX> llt;
      for (;;) {
        MatX Hl = H;
        Hl.diagonal().array() += lambda;
        llt.compute(Hl);
        if (llt.info() == Eigen::Success) break;
        lambda = std::max(lambda_floor, options.lambda_factor * lambda);
        if (!(lambda <= options.lambda_max * scale)) {  // also a NaN in H: no λ makes it positive definite
          result.status = SolveStatus::line_search_failed;
          return result;
        }
      }
      const VecX direction = llt.solve(-gradient);
      const double slope = gradient.dot(direction);
      solve_seconds += since(ts);
      // A predicted decrease at round-off level of O: nothing left to gain (a line search would only accept
      // noise). With λ ≤ s the damped prediction is a fair lower bound of the undamped one.
      nothing_left = lambda <= scale && -slope <= kRoundOffDecrease * std::abs(result.objective);
      if (nothing_left) break;

      // While λ can still grow, a few halvings: a larger λ turns the step, a tiny α only shortens it.
      const bool last_attempt = lambda * options.lambda_factor * options.lambda_factor > options.lambda_max * scale;
      const int halvings = last_attempt ? options.max_line_search : std::min(options.max_line_search, kDampedHalvings);
      double alpha = 1.0;
      for (int halving = 0; halving < halvings; ++halving, alpha *= 0.5) {
        const VecX v = u + alpha * direction;
        const MatX candidate = map.controls(v);
        Trajectory traj = simulate(problem, candidate, true);
        ++rollouts;
        if (!traj.ok()) continue;
        std::vector<double> terms;
        double value = objective_value(problem, trajectory_ref(problem, traj, candidate), &terms);
        value += map.spline_terms(v, &terms);
        if (value > result.objective + options.armijo * alpha * slope) continue;
        const double previous = result.objective;
        result.controls = candidate;
        if (map.is_spline()) result.knots = map.unflatten(v);
        result.trajectory = std::move(traj);
        result.objective = value;
        result.term_values = std::move(terms);
        accepted = true;
        if (options.hessian == NewtonHessian::adaptive && alpha <= 0.25) exact_terms = true;
        log = IterationLog{};
        log.lambda = lambda;
        log.alpha = alpha;
        log.exact_hessian = exact;
        log.rollouts = rollouts;
        log.solve_seconds = solve_seconds;
        log.rollout_seconds = since(t0) - solve_seconds;
        // The next λ: smaller after a full step, larger after a damped one (the quadratic model overshot:
        // contact, or curvature Gauss–Newton does not see), by √factor after a half step and by the factor
        // after a shorter one. Left unchanged after half steps, λ froze and every step was a half step: the
        // two-arm toss with its 1 cm sheet at 80 steps took α = 1/2 for 48 iterations in a row at λ = 0.26.
        if (alpha == 1.0) lambda /= options.lambda_factor;
        else
          lambda = std::clamp((alpha <= 0.25 ? options.lambda_factor : std::sqrt(options.lambda_factor)) * lambda,
                              lambda_floor, options.lambda_max * scale);
        // A tiny decrease means convergence only for a full, undamped step: a damped one may just be short.
        // At the largest λ a tiny decrease is all there is: O is not smooth here (measured on
        // the 1 cm two-arm toss: a 1e-7 rad perturbation makes the sheet buckle in some step, O jumps by 40 %),
        // and the next iterations would only repeat this step — stop rather than crawl.
        const bool tiny = previous - value <= options.relative_decrease * std::abs(previous);
        const bool undamped_full_step = alpha == 1.0 && log.lambda <= lambda_floor;
        if (tiny && (undamped_full_step || last_attempt)) {
          finish_solve(problem, iteration + 1, start,
                       undamped_full_step ? SolveStatus::converged_objective : SolveStatus::line_search_failed, result,
                       log, on_iteration);
          return result;
        }
        break;
      }
      if (accepted || last_attempt) break;
      lambda = std::max(lambda_floor, options.lambda_factor * options.lambda_factor * lambda);
    }
    if (!accepted) {
      result.status = nothing_left ? SolveStatus::converged_objective : SolveStatus::line_search_failed;
      return result;
    }
  }
}

}  // namespace fling
