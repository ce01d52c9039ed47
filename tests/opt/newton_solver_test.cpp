// SPDX-License-Identifier: MIT
// The Gauss–Newton Hessian (Eq. 11) and the batch Newton solver (Algorithm 1).
#include "fling/opt/newton_solver.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "fling/core/finite_diff.hpp"
#include "fling/core/interrupt.hpp"
#include "fling/opt/gauss_newton.hpp"
#include "fling/opt/line_search.hpp"
#include "fling/opt/linearization.hpp"
#include "fling/opt/terms/node_target_term.hpp"
#include "fling/opt/terms/node_velocity_term.hpp"
#include "support/pendulum_problem.hpp"
#include "support/random.hpp"
#include "support/whip_problem.hpp"
#include "support/robot_systems.hpp"
#include "support/test_objective_terms.hpp"

namespace fling::testing {
namespace {

TEST(GaussNewton, IsTheExactHessianWhereTheAdjointVanishes) {
  // Targets placed at the rollout's own states: ∂O/∂X = 0 there, so λ = 0, the tensor terms of Eq. 10
  // vanish and Gauss–Newton is the exact Hessian of O(U).
  const CarriedSystem c = yumi_gripped_bar();
  const int steps = 3;
  Problem p = carried_problem(c, BdfScheme::bdf1(), 0.01, steps);
  MatX U(steps, p.num_controls());
  for (int k = 0; k < steps; ++k) U.row(k) = (c.u0 + uniform_vector(p.num_controls(), -0.02, 0.02)).transpose();
  const Trajectory base = simulate(p, U, false);
  ASSERT_TRUE(base.ok());
  const int last = c.system.num_nodes() - 1;
  p.terms.push_back(test_node_term(last, steps, base.states[steps].segment<3>(3 * last), 100, 0));
  p.terms.push_back(test_node_term(0, 1, base.states[1].head<3>(), 40, 0));

  Trajectory traj = simulate(p, U, true);
  const ObjectiveDerivatives d = objective_derivatives(p, trajectory_ref(p, traj, U), true);
  const TrajectoryLinearization lin = linearize(p, traj, U);
  const MatX H = gauss_newton_hessian(sensitivity_matrix(p, traj, lin), d);

  const int nc = p.num_controls();
  auto gradient = [&](const VecX& u) -> VecX {
    MatX Uu(steps, nc);
    for (int k = 0; k < steps; ++k) Uu.row(k) = u.segment(k * nc, nc).transpose();
    Trajectory tr = simulate(p, Uu, true);
    const ObjectiveDerivatives dd = objective_derivatives(p, trajectory_ref(p, tr, Uu), false);
    return adjoint_gradient(p, tr, linearize(p, tr, Uu), dd.dO_dX, dd.dO_dU);
  };
  VecX u(steps * nc);
  for (int k = 0; k < steps; ++k) u.segment(k * nc, nc) = U.row(k).transpose();
  const FdReport r = check_jacobian(gradient, u, H, {.step = 1e-6});
  EXPECT_TRUE(r.passes(1e-5)) << r.summary();
}

TEST(NewtonSolver, PendulumReachesItsTargetMonotonicallyAndFast) {
  std::vector<VecX> still;
  const Problem p = pendulum_problem(25, Vec3(0.06, -0.04, 0.03), 1e-7, &still);
  std::vector<IterationLog> seen;
  const SolveResult r = solve_newton(p, hold_controls(p), {}, [&](const IterationLog& l) { seen.push_back(l); });
  ASSERT_TRUE(is_converged(r.status)) << to_string(r.status);
  ASSERT_EQ(seen.size(), r.log.size());
  for (size_t k = 1; k < r.log.size(); ++k) EXPECT_LE(r.log[k].objective, r.log[k - 1].objective) << "iteration " << k;
  const Vec3 target = still.back().head<3>() + Vec3(0.06, -0.04, 0.03);
  const double distance = (r.trajectory.states.back().head<3>() - target).norm();
  std::printf("[newton] pendulum: %d iterations, objective %.3e -> %.3e, target distance %.2e m, status %s\n",
              r.iterations(), r.log.front().objective, r.objective, distance, std::string(to_string(r.status)).c_str());
  EXPECT_LT(distance, 2e-3);
  // Fast convergence: while the target term dominates, every iteration cuts the objective by 50× or more
  // (a Gauss–Newton step on a nearly zero-residual problem). The tail, where only the tiny smoothing term
  // is left to decide the remaining directions, is linear (factor ≈ 4): Gauss–Newton drops the tensor terms.
  ASSERT_GE(r.log.size(), 5u);
  for (int k = 1; k <= 4; ++k)
    EXPECT_LT(r.log[k].objective, r.log[k - 1].objective / 50) << "iteration " << k;
}

TEST(NewtonSolver, KeepsTheBestIterateWhenStoppedEarly) {
  const Problem p = pendulum_problem(15, Vec3(0.05, 0.0, 0.0), 1e-3);
  NewtonSolverOptions options;
  options.max_iterations = 1;
  const SolveResult r = solve_newton(p, hold_controls(p), options);
  EXPECT_EQ(r.status, SolveStatus::max_iterations);
  EXPECT_LT(r.objective, r.log.front().objective);
  Trajectory again = simulate(p, r.controls, false);
  EXPECT_NEAR(objective_value(p, trajectory_ref(p, again, r.controls)), r.objective, 1e-12 * r.objective);
}

TEST(NewtonSolver, StopsAtTheNextIterationWhenInterrupted) {
  const Problem p = pendulum_problem(15, Vec3(0.05, 0.0, 0.0), 1e-3);
  const SolveResult r = solve_newton(p, hold_controls(p), {}, [](const IterationLog& l) {
    if (l.iteration == 1) request_stop();  // as Ctrl-C in `fling solve` does
  });
  clear_stop_request();
  EXPECT_EQ(r.status, SolveStatus::interrupted);
  EXPECT_EQ(r.iterations(), 1);
  EXPECT_LT(r.objective, r.log.front().objective);
}

TEST(NewtonSolver, RaisesLambdaWhereTheLineSearchWouldOnlyShortenTheStep) {
  // With a single candidate per line search (α = 1 only) every rejected step must be cured by a larger λ
  // (Levenberg–Marquardt). On this pendulum the cable goes slack for part of the swing (its energy is only
  // C¹), the Gauss–Newton steps overshoot and neither variant converges — measured: the default line search
  // creeps to the 100-iteration cap at O = 2.0826e-4, λ alone gets to 2.0791e-4 in 60 and stops
  // at a kink (line_search_failed). What is asserted: λ alone makes the same progress with full steps.
  const Problem p = pendulum_problem(10, Vec3(0.02, -0.008, 0.006), 0.1);
  NewtonSolverOptions full_steps;
  full_steps.max_line_search = 1;
  const SolveResult a = solve_newton(p, hold_controls(p));
  const SolveResult b = solve_newton(p, hold_controls(p), full_steps);
  int damped = 0;
  for (const IterationLog& l : b.log) {
    if (l.iteration > 0) {
      EXPECT_EQ(l.alpha, 1.0);
    }
    damped += l.lambda > 0;
  }
  std::printf("[newton] alpha = 1 only: %d iterations (%d with lambda > 0), %s, O = %.10e; line search: %d iterations, %s, "
              "O = %.10e\n", b.iterations(), damped, std::string(to_string(b.status)).c_str(), b.objective,
              a.iterations(), std::string(to_string(a.status)).c_str(), a.objective);
  EXPECT_GT(damped, 0);
  EXPECT_LE(b.objective, a.objective * (1 + 1e-6));
}

// A half step means the quadratic model overshot: the next λ is larger (× √lambda_factor; from 0, the floor).
// Left unchanged, λ froze and Newton took α = 1/2 at every step (48 in a row on the two-arm toss at 80
// steps, a crawl). On the pendulum whose cable slacks (C¹), where the default line search halves often.
TEST(NewtonSolver, RaisesLambdaAfterEveryHalfStep) {
  const Problem p = pendulum_problem(10, Vec3(0.02, -0.008, 0.006), 0.1);
  const NewtonSolverOptions options;
  const SolveResult r = solve_newton(p, hold_controls(p), options);
  int half_steps = 0;
  for (size_t k = 1; k + 1 < r.log.size(); ++k) {
    if (r.log[k].alpha != 0.5) continue;
    ++half_steps;
    if (r.log[k].lambda > 0) {
      EXPECT_GE(r.log[k + 1].lambda, 0.999 * std::sqrt(options.lambda_factor) * r.log[k].lambda) << "iteration " << k;
    } else {
      EXPECT_GT(r.log[k + 1].lambda, 0.0) << "iteration " << k;
    }
  }
  std::printf("[newton] %d half steps in %d iterations, %s\n", half_steps, r.iterations(), std::string(to_string(r.status)).c_str());
  EXPECT_GT(half_steps, 0) << "the problem no longer exercises the rule";
}

TEST(NewtonSolver, ConvergesWhereTheCableSlacksWhenItsPenaltyIsSmooth) {
  // The problem above, with the cable's C³ penalty (δ = 1 mm, the scenes' default): O's Hessian no longer
  // jumps where the cable goes taut, and Newton reaches a converged status (C¹: the cap, or a kink).
  const Problem p = pendulum_problem(10, Vec3(0.02, -0.008, 0.006), 0.1, nullptr, 1e-3);
  NewtonSolverOptions options;
  options.hessian = NewtonHessian::adaptive;  // `fling solve`'s default
  const SolveResult r = solve_newton(p, hold_controls(p), options);
  std::printf("[newton] slacking cable, C3 penalty: %s after %d iterations, O = %.10e, |dO/dU| = %.1e\n",
              std::string(to_string(r.status)).c_str(), r.iterations(), r.objective, r.log.back().gradient_norm);
  EXPECT_TRUE(r.status == SolveStatus::converged_objective || r.status == SolveStatus::converged_gradient)
      << to_string(r.status);
  EXPECT_LT(r.objective, 0.5 * r.log.front().objective);
}

}  // namespace
}  // namespace fling::testing

namespace fling::testing {
namespace {

TEST(GaussNewton, FromTheRowsOfSEqualsTheFullProduct) {
  const CarriedSystem c = yumi_gripped_bar();
  const int steps = 4;
  for (const BdfScheme& scheme : {BdfScheme::bdf1(), BdfScheme::bdf2()}) {
    Problem p = carried_problem(c, scheme, 0.01, steps);
    const int last = c.system.num_nodes() - 1;
    p.terms.push_back(test_node_term(last, steps, c.x0.segment<3>(3 * last) + Vec3(0.02, 0, 0), 100, 20));
    p.terms.push_back(test_node_term(1, 2, c.x0.segment<3>(3) + Vec3(0, 0.01, 0), 10, 0));
    for (int k = 0; k < steps; ++k) p.terms.push_back(test_control_term(k, last, 1.0, 0.5));
    MatX U(steps, p.num_controls());
    for (int k = 0; k < steps; ++k) U.row(k) = (c.u0 + uniform_vector(p.num_controls(), -0.02, 0.02)).transpose();
    Trajectory traj = simulate(p, U, true);
    const ObjectiveDerivatives d = objective_derivatives(p, trajectory_ref(p, traj, U), true);
    const TrajectoryLinearization lin = linearize(p, traj, U);
    const MatX S = sensitivity_matrix(p, traj, lin);
    const std::vector<int> rows = hessian_state_rows(d);
    EXPECT_LT(rows.size(), 20u);  // the two nodes' coordinates (and the mixed term's node)
    const MatX S_rows = sensitivity_rows(p, traj, lin, rows);
    for (size_t i = 0; i < rows.size(); ++i)
      EXPECT_LT((S_rows.row(i) - S.row(rows[i])).norm(), 1e-10 * (1 + S.row(rows[i]).norm())) << scheme.name;
    const MatX full = gauss_newton_hessian(S, d), reduced = gauss_newton_hessian(S_rows, rows, d);
    EXPECT_LT((full - reduced).norm(), 1e-10 * full.norm()) << scheme.name;
  }
}

TEST(GaussNewton, FromTheCurvaturesRangeEqualsTheFullProduct) {
  // A node set's mean (target and velocity) has rank 3 per term on its 3·#nodes rows: Eq. 11 from the
  // sensitivities of the range's combinations Qᵀ X_rows (fewer adjoint right-hand sides) is the same matrix.
  const CarriedSystem c = yumi_gripped_bar();
  const int steps = 4;
  const int last = c.system.num_nodes() - 1;
  const std::vector<int> tip = {last - 3, last - 2, last - 1, last};
  for (const BdfScheme& scheme : {BdfScheme::bdf1(), BdfScheme::bdf2()}) {
    Problem p = carried_problem(c, scheme, 0.01, steps);
    Vec3 mean = Vec3::Zero();
    for (int node : tip) mean += c.x0.segment<3>(3 * node) / 4.0;
    p.terms.push_back(std::make_shared<NodeTargetTerm>(NodeTargetTerm::mean(tip, steps, mean + Vec3(0.02, 0, 0.01), 1e3)));
    p.terms.push_back(std::make_shared<NodeVelocityTerm>(NodeVelocityTerm::towards(tip, steps, Vec3(0.5, 0, 0), 1.0)));
    p.terms.push_back(test_node_term(1, 2, c.x0.segment<3>(3) + Vec3(0, 0.01, 0), 10, 0));  // per node: full rank
    for (int k = 0; k < steps; ++k) p.terms.push_back(test_control_term(k, last, 1.0, 0.5));  // ∂²O/∂X∂U ≠ 0
    const int nc = p.num_controls(), nx = p.num_dofs();
    MatX U(steps, nc);
    for (int k = 0; k < steps; ++k) U.row(k) = (c.u0 + uniform_vector(nc, -0.02, 0.02)).transpose();
    Trajectory traj = simulate(p, U, true);
    ASSERT_TRUE(traj.ok());
    const ObjectiveDerivatives d = objective_derivatives(p, trajectory_ref(p, traj, U), true);
    const TrajectoryLinearization lin = linearize(p, traj, U);
    const ObjectiveCurvature curvature = objective_curvature(d);
    const Eigen::Index m = static_cast<Eigen::Index>(curvature.rows.size()), r = curvature.basis.cols();
    // Rows: the tip's 12 coordinates at steps n and n − 1, node 1's 3 at step 2, the mixed terms' x of the
    // last node at steps 1 … n − 2 (those at n − 1, n are the tip's). Range: 6 (the two means) + 2 (the
    // mixed terms' columns at steps n − 1, n, coupled to the tip's block) + 3 + 2.
    EXPECT_EQ(m, 24 + 3 + 2) << scheme.name;
    EXPECT_EQ(r, 13) << scheme.name;
    EXPECT_LT((curvature.basis.transpose() * curvature.basis - MatX::Identity(r, r)).norm(), 1e-12) << scheme.name;

    const MatX P = sensitivity_combinations(p, traj, lin, curvature.rows, curvature.basis);
    const MatX S = sensitivity_matrix(p, traj, lin);
    const MatX full = gauss_newton_hessian(S, d), projected = gauss_newton_hessian(P, curvature, d);
    EXPECT_LT((full - projected).norm(), 1e-10 * full.norm()) << scheme.name;
    const MatX S_rows = sensitivity_rows(p, traj, lin, curvature.rows);
    EXPECT_LT((P - curvature.basis.transpose() * S_rows).norm(), 1e-10 * (1 + P.norm())) << scheme.name;

    // P is the Jacobian of U ↦ Qᵀ X_rows(U): central differences of rollouts.
    auto combinations = [&](const VecX& u) -> VecX {
      MatX Uu(steps, nc);
      for (int k = 0; k < steps; ++k) Uu.row(k) = u.segment(k * nc, nc).transpose();
      const Trajectory tr = simulate(p, Uu, false);
      EXPECT_TRUE(tr.ok());
      VecX x_rows(m);
      for (Eigen::Index i = 0; i < m; ++i) x_rows(i) = tr.states[curvature.rows[i] / nx + 1](curvature.rows[i] % nx);
      return curvature.basis.transpose() * x_rows;
    };
    VecX u(steps * nc);
    for (int k = 0; k < steps; ++k) u.segment(k * nc, nc) = U.row(k).transpose();
    const FdReport report = check_jacobian(combinations, u, P, {.step = 1e-6});
    EXPECT_TRUE(report.passes(1e-6)) << scheme.name << ": " << report.summary();
  }
}

}  // namespace
}  // namespace fling::testing

namespace fling::testing {
namespace {

TEST(NewtonSolver, AnAdaptiveSolveResumedAtEveryIterationRepeatsTheUninterruptedOne) {
  // The adaptive Hessian's state (exact terms on, the wait after a rejected exact Hessian) must survive a
  // checkpoint: resumed from any iteration's state, the solve takes the same steps to the last bit.
  const Problem p = pendulum_problem(10, Vec3(0.02, -0.008, 0.006), 0.1, nullptr, 1e-3);
  NewtonSolverOptions options;
  options.hessian = NewtonHessian::adaptive;
  std::vector<std::pair<MatX, SolverState>> iterates;
  SolveHooks record;
  record.on_iterate = [&](const SolveResult& best, const SolverState& s) { iterates.push_back({best.controls, s}); };
  const SolveResult whole = solve_newton(p, hold_controls(p), options, {}, record);
  ASSERT_GT(whole.iterations(), 4);
  bool waited = false;
  for (const auto& [U, s] : iterates) waited = waited || s.exact_wait > 0;
  std::printf("[newton] adaptive: %d iterations, %d exact, a wait after a rejected exact Hessian: %s\n",
              whole.iterations(),
              static_cast<int>(std::count_if(whole.log.begin(), whole.log.end(), [](const IterationLog& l) { return l.exact_hessian; })),
              waited ? "yes" : "no");
  for (size_t k = 1; k + 1 < iterates.size(); ++k) {
    SolveResume resume{iterates[k].second, std::vector<IterationLog>(whole.log.begin(), whole.log.begin() + k + 1)};
    SolveHooks hooks;
    hooks.resume = &resume;
    const SolveResult resumed = solve_newton(p, iterates[k].first, options, {}, hooks);
    EXPECT_EQ(resumed.iterations(), whole.iterations()) << "resumed at " << k;
    EXPECT_EQ(resumed.objective, whole.objective) << "resumed at " << k;
    EXPECT_EQ(resumed.status, whole.status) << "resumed at " << k;
  }
}

}  // namespace
}  // namespace fling::testing

namespace fling::testing {
namespace {

TEST(NewtonSolver, AdaptiveTakesTheExactHessianInGaussNewtonsLinearTail) {
  // The small whip's tip speed target leaves a residual: the tensor terms matter near the optimum and
  // Gauss–Newton converges linearly, with full or half steps (20 iterations at 30 steps; 152 at 40). Adaptive
  // must switch to the exact Hessian there — after a step that gained little, not only after a short one.
  const Problem p = whip_problem(BdfScheme::bdf2(), 30);
  NewtonSolverOptions options;
  options.max_iterations = 200;
  options.hessian = NewtonHessian::gauss_newton;
  const SolveResult gn = solve_newton(p, hold_controls(p), options);
  options.hessian = NewtonHessian::adaptive;
  const SolveResult adaptive = solve_newton(p, hold_controls(p), options);
  int exact = 0;
  double shortest = 1;  // the shortest step before the first exact Hessian
  for (const IterationLog& l : adaptive.log) {
    if (l.exact_hessian) ++exact;
    if (l.iteration > 0 && !exact) shortest = std::min(shortest, l.alpha);
  }
  std::printf("[newton] whip, 30 steps: Gauss–Newton %s after %d iterations, O = %.12e; adaptive %s after %d (%d exact, "
              "shortest step before them %g), O = %.12e\n",
              std::string(to_string(gn.status)).c_str(), gn.iterations(), gn.objective,
              std::string(to_string(adaptive.status)).c_str(), adaptive.iterations(), exact, shortest, adaptive.objective);
  ASSERT_EQ(gn.status, SolveStatus::converged_objective);
  EXPECT_EQ(adaptive.status, SolveStatus::converged_objective);
  EXPECT_GT(exact, 0);
  EXPECT_GT(shortest, 0.25);  // not the trigger after a short step
  EXPECT_LT(2 * adaptive.iterations(), gn.iterations());
  EXPECT_LE(adaptive.objective, gn.objective * (1 + 1e-10));
}

// The stall test reads the last kStallWindow decreases, each relative to the objective before it.
TEST(LineSearch, AnObjectiveStallsAfterThreeTinyDecreasesInARow) {
  const auto log_of = [](std::vector<double> objectives) {
    std::vector<IterationLog> log;
    for (size_t i = 0; i < objectives.size(); ++i) {
      IterationLog l;
      l.iteration = static_cast<int>(i);
      l.objective = objectives[i];
      log.push_back(l);
    }
    return log;
  };
  const double tol = 1e-9;
  EXPECT_TRUE(objective_stalled(log_of({1.0, 0.5, 0.5 - 1e-10, 0.5 - 2e-10}), 0.5 - 3e-10, tol));
  EXPECT_FALSE(objective_stalled(log_of({1.0, 0.5, 0.5 - 1e-10}), 0.5 - 2e-10, tol));    // only two tiny ones
  EXPECT_FALSE(objective_stalled(log_of({0.5, 0.5 - 1e-6, 0.5 - 2e-6}), 0.5 - 3e-6, tol));  // still moving
  EXPECT_FALSE(objective_stalled(log_of({0.5, 0.5 - 1e-10, 0.4}), 0.4 - 1e-11, tol));    // one real step inside
  EXPECT_TRUE(objective_stalled(log_of({0.5, 0.5, 0.5}), 0.5, tol));                      // no decrease at all
  EXPECT_FALSE(objective_stalled(log_of({}), 0.5, tol));
  // Relative to |O|: the same absolute decrease is tiny for a large objective, not for a small one.
  EXPECT_TRUE(objective_stalled(log_of({1e3, 1e3 - 1e-7, 1e3 - 2e-7}), 1e3 - 3e-7, tol));
  EXPECT_FALSE(objective_stalled(log_of({1e-3, 1e-3 - 1e-7, 1e-3 - 2e-7}), 1e-3 - 3e-7, tol));
}

}  // namespace
}  // namespace fling::testing
