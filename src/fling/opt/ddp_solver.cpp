// SPDX-License-Identifier: MIT
#include "fling/opt/ddp_solver.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

#include "fling/core/error.hpp"
#include "fling/core/interrupt.hpp"
#include "fling/core/stopwatch.hpp"
#include "fling/opt/line_search.hpp"
#include "fling/opt/solve_start.hpp"
#include "fling/opt/linearization.hpp"
#include "fling/opt/objective_derivatives.hpp"
#include "fling/opt/stage_layout.hpp"
#include "fling/opt/stage_transition.hpp"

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

/// z_i of a trajectory (Eq. 28): x_i … x_{i−p+1}, u_{i−1} … u_{i−q} (earlier than 0: the fixed start).
VecX stage_state(const StageLayout& L, const Trajectory& traj, const MatX& U, const VecX& u_initial,
                 const VecX& u_before, int i) {
  VecX z(L.size());
  for (int l = 0; l < L.state_blocks; ++l) {
    const int k = i - l;
    const VecX& x = k >= 0 ? traj.states[k] : traj.initial_history[std::min<size_t>(-k, traj.initial_history.size() - 1)];
    z.segment(L.state_offset(l), L.num_dofs) = x;
  }
  for (int m = 0; m < L.control_blocks; ++m) {
    const int j = i - 1 - m;
    z.segment(L.control_offset(m), L.num_controls) =
        j >= 0 ? VecX(U.row(j).transpose()) : (j == -2 && u_before.size() > 0 ? u_before : u_initial);
  }
  return z;
}

/// Gradient and Hessian of stage i's cost over w = (z_i, u_i).
void stage_cost_derivatives(const Problem& p, const StageLayout& L, const TrajectoryRef& t, int i, VecX& g, MatX& H) {
  const int nw = L.size() + L.num_controls;
  g.setZero(nw);
  H.setZero(nw, nw);
  VecX gl;
  Triplets hl;
  for (int term : L.stage_terms[i]) {
    const Stencil s = p.terms[term]->stencil();
    const std::vector<int> offsets = stage_offsets(L, s, i);
    std::vector<int> sizes(s.states.size(), L.num_dofs);
    sizes.insert(sizes.end(), s.controls.size(), L.num_controls);
    std::vector<int> local_start(offsets.size());
    for (size_t b = 1; b < offsets.size(); ++b) local_start[b] = local_start[b - 1] + sizes[b - 1];
    auto to_stage = [&](int local) {
      size_t b = 0;
      while (b + 1 < offsets.size() && local >= local_start[b + 1]) ++b;
      return offsets[b] + (local - local_start[b]);
    };
    p.terms[term]->gradient(t, gl);
    for (size_t b = 0; b < offsets.size(); ++b) g.segment(offsets[b], sizes[b]) += gl.segment(local_start[b], sizes[b]);
    hl.clear();
    p.terms[term]->hessian(t, hl);
    for (const Triplet& e : hl) H(to_stage(e.row()), to_stage(e.col())) += e.value();
  }
}

struct BackwardPass {
  std::vector<VecX> k;
  std::vector<MatX> K;
  double dV1 = 0, dV2 = 0;  ///< expected change: α dV1 + α² dV2
};

/// Eigen's own GEMM threads off for the lifetime of the object.
struct SerialEigenProducts {
  SerialEigenProducts() : saved(Eigen::nbThreads()) { Eigen::setNbThreads(1); }
  ~SerialEigenProducts() { Eigen::setNbThreads(saved); }
  SerialEigenProducts(const SerialEigenProducts&) = delete;
  SerialEigenProducts& operator=(const SerialEigenProducts&) = delete;
  int saved;
};

/// Every buffer of the Riccati sweep, sized once per solve (the sweep's matrices are #z square, #z = 626 on
/// the rod: reallocating them per stage cost more in page faults than the products themselves).
struct SweepWorkspace {
  VecX g, Vz, Qz, Qu, Fz_t_v, Fu_t_v;
  MatX H, Vzz, Qzz, Quu, Quz, Quu_reg, QuuK, KtQuz, Vzz_t;
  RiccatiProducts products;
  Eigen::LLT<MatX> llt;
};

/// f_z, f_u of every stage (Eq. 30), independent of λ and of V: computed once per linearization, the stages
/// in parallel (each step has its own factor) when they are big enough to pay for waking the threads.
std::vector<StageTransition> all_stage_transitions(const Problem& p, Trajectory& traj, const TrajectoryLinearization& lin) {
  std::vector<StageTransition> transitions(p.num_steps);
#pragma omp parallel for schedule(dynamic) if (p.num_dofs() >= 96)
  for (int i = 0; i < p.num_steps; ++i) stage_transition_blocks(p, traj, lin, i, transitions[i]);
  return transitions;
}

/// Eqs. 19 and 22 (with DDP's tensor terms when `second_order`). False when some Q_uu + λI is not positive
/// definite (the sweep stops there).
bool backward_pass(const Problem& p, const StageLayout& L, Trajectory& traj, const MatX& U,
                   const std::vector<StageTransition>& transitions, double lambda, bool second_order,
                   SweepWorkspace& w, BackwardPass& out) {
  const int n = p.num_steps, nc = L.num_controls, nz = L.size();
  const TrajectoryRef t = trajectory_ref(p, traj, U);
  stage_cost_derivatives(p, L, t, n, w.g, w.H);
  w.Vz = w.g.head(nz);
  w.Vzz = w.H.topLeftCorner(nz, nz);
  out.k.assign(n, VecX());
  out.K.assign(n, MatX());
  out.dV1 = out.dV2 = 0;
  for (int i = n - 1; i >= 0; --i) {
    const StageTransition& f = transitions[i];
    stage_cost_derivatives(p, L, t, i, w.g, w.H);
    riccati_products(p, L, f, w.Vzz, w.products);
    transition_transpose_times(p, L, f, w.Vz, w.Fz_t_v, w.Fu_t_v);
    w.Qz = w.g.head(nz) + w.Fz_t_v;
    w.Qu = w.g.tail(nc) + w.Fu_t_v;
    // DDP adds V'_x · f_ww through the implicit function theorem.
    if (second_order) w.H += implicit_transition_curvature(p, L, traj, U, i, f, w.Vz.head(L.num_dofs));
    w.Qzz = w.H.topLeftCorner(nz, nz) + w.products.FzVFz;
    w.Quu = w.H.bottomRightCorner(nc, nc) + w.products.FuVFu;
    w.Quz = w.H.bottomLeftCorner(nc, nz) + w.products.FuVFz;
    w.Quu_reg = w.Quu;
    w.Quu_reg.diagonal().array() += lambda;
    w.llt.compute(w.Quu_reg);
    if (w.llt.info() != Eigen::Success) return false;
    out.k[i] = -w.llt.solve(w.Qu);
    out.K[i] = -w.llt.solve(w.Quz);
    const VecX& k = out.k[i];
    const MatX& K = out.K[i];
    out.dV1 += k.dot(w.Qu);
    out.dV2 += 0.5 * k.dot(w.Quu * k);
    w.Vz = w.Qz;
    w.Vz.noalias() += K.transpose() * (w.Quu * k);
    w.Vz.noalias() += K.transpose() * w.Qu;
    w.Vz.noalias() += w.Quz.transpose() * k;
    w.QuuK.noalias() = w.Quu * K;
    w.KtQuz.noalias() = K.transpose() * w.Quz;
    w.Vzz = w.Qzz;
    w.Vzz.noalias() += K.transpose() * w.QuuK;
    w.Vzz += w.KtQuz;
    w.Vzz += w.KtQuz.transpose();
    w.Vzz_t = w.Vzz.transpose();  // keep V exactly symmetric against round-off drift over the stages
    w.Vzz = 0.5 * (w.Vzz + w.Vzz_t);
  }
  return true;
}

/// The forward pass of Eq. 32: ū_i = u_i + α k_i + K_i (z̄_i − z_i), each step simulated with ū_i.
/// Returns false when a step fails (the candidate is rejected).
bool forward_pass(const Problem& p, const StageLayout& L, const Trajectory& traj, const MatX& U, const BackwardPass& bp,
                  double alpha, Trajectory& new_traj, MatX& new_U) {
  const int n = p.num_steps, hist = p.model->scheme().history_size();
  new_U = U;
  new_traj = Trajectory{};
  new_traj.initial_history = traj.initial_history;
  new_traj.states.reserve(n + 1);
  new_traj.states.push_back(traj.states[0]);
  RobotPointsData points(*p.points);
  VecX previous_anchors;  // the last step's: where a branch choice's half steps start (as in rollout())
  std::vector<const VecX*> history(hist);
  for (int i = 0; i < n; ++i) {
    const VecX dz = stage_state(L, new_traj, new_U, p.initial_controls, p.control_before_start, i) -
                    stage_state(L, traj, U, p.initial_controls, p.control_before_start, i);
    new_U.row(i) = (U.row(i).transpose() + alpha * bp.k[i] + bp.K[i] * dz).transpose();
    if (i > 0) previous_anchors = points.a;
    robot_points_forward(*p.points, new_U.row(i).transpose(), points);
    for (int j = 0; j < hist; ++j) history[j] = &new_traj.state(i - j);
    new_traj.data.emplace_back(*p.model);
    StepData& data = new_traj.data.back();
    // From the usual start (the extrapolation), as rollout() does: the nominal trajectory was made the same
    // way, so unchanged controls reproduce it bit for bit, and every accepted trajectory is the one a replay
    // of its controls gives. (A warm start from the nominal state held branches of the sheet's step that the
    // usual start does not reach: a two-arm toss replayed 3.8 cm away, docs/experiments.md.)
    solve_step(*p.model, history, points.a, data, true, nullptr, i > 0 ? &previous_anchors : nullptr);
    new_traj.steps.push_back({data.iterations, data.line_search_halvings, data.residual_norm, data.status, data.factorizations});
    if (data.status != StepStatus::converged) {
      new_traj.failed_step = i;
      return false;
    }
    new_traj.states.push_back(data.x);
  }
  return true;
}

}  // namespace

SolveResult solve_ilqr(const Problem& problem, const MatX& U0, const IlqrOptions& options,
                       const std::function<void(const IterationLog&)>& on_iteration, const SolveHooks& hooks) {
  options.validate();
  FLING_CHECK(!problem.spline, "", "/solver/controls/spline", "",
              "iLQR/DDP on spline controls is not implemented yet (derived in docs/derivatives.md); use --solver newton");
  const StageLayout layout = make_stage_layout(problem);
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

  for (int iteration = first_iteration;; ++iteration) {
    t0 = Clock::now();
    const TrajectoryLinearization lin = linearize(problem, result.trajectory, result.controls);
    const ObjectiveDerivatives d = objective_derivatives(problem, trajectory_ref(problem, result.trajectory, result.controls), false);
    log.iteration = iteration;
    log.objective = result.objective;
    record_dynamics_residual(result.trajectory, log);
    log.gradient_norm = adjoint_gradient(problem, result.trajectory, lin, d.dO_dX, d.dO_dU).norm();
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
    SweepWorkspace workspace;
    for (;;) {
      BackwardPass bp;
      const auto tb = Clock::now();
      // As Newton's hybrid: the tensor terms when Q_uu + λI stays positive definite with them in every stage,
      // else the iLQR sweep at the same λ (raising λ instead, measured on the two-arm cloths, drove it to
      // 1e2 where the full steps crawled); λ grows only when the iLQR sweep fails too.
      bool tensor = tensor_terms;
      while (!backward_pass(problem, layout, result.trajectory, result.controls, transitions, damping.lambda, tensor,
                            workspace, bp)) {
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
      result.feedback_gains = bp.K;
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
            return forward_pass(problem, layout, result.trajectory, result.controls, bp, alpha, c.trajectory,
                                c.controls);
          },
          [&](double alpha, double value) {
            const double actual = result.objective - value;
            return actual > 0 && actual >= options.armijo * expected(alpha);
          },
          result);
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
        // just be short.
        if (alpha == 1.0 && lambda <= options.lambda &&
            previous - result.objective <= options.relative_decrease * std::abs(previous)) {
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
  law.state_blocks = layout.state_blocks;
  law.control_blocks = layout.control_blocks;
  for (int i = 0; i < problem.num_steps; ++i)
    law.nominal.push_back(
        stage_state(layout, nominal.trajectory, nominal.controls, problem.initial_controls, problem.control_before_start, i));
  return law;
}

}  // namespace fling
