// SPDX-License-Identifier: MIT
// Direct collocation with Ipopt against the single-shooting solvers on the small whip: the same optimum,
// dynamics met at convergence, the rollout of Ipopt's controls on top of Ipopt's states; options checked.
#include "fling/opt/collocation/ipopt_solver.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>

#include "fling/core/error.hpp"
#include "fling/opt/ddp_solver.hpp"
#include "fling/opt/newton_solver.hpp"
#include "fling/core/interrupt.hpp"
#include "fling/opt/spline/spline_regularizer_term.hpp"
#include "support/pendulum_problem.hpp"
#include "support/whip_problem.hpp"

namespace fling::testing {
namespace {

void print(const char* name, const SolveResult& r) {
  const double per = r.iterations() > 0 ? r.log.back().seconds / r.iterations() : 0.0;
  std::printf("[ipopt vs newton vs ddp] %-22s objective %.12e  %3d its  %.4f s/it  max|g| %.2e N  %s\n", name,
              r.objective, r.iterations(), per, r.log.back().constraint_violation, std::string(to_string(r.status)).c_str());
}

// Objective tolerance: 1e-6 relative (the brief's target), measured agreement is better (see docs/collocation.md).
TEST(Ipopt, ReachesNewtonsAndDdpsOptimumOnASmallWhip) {
  const Problem p = whip_problem(BdfScheme::bdf2(), 8);
  const MatX U0 = hold_controls(p);
  NewtonSolverOptions newton;
  newton.hessian = NewtonHessian::hybrid;
  newton.relative_decrease = 1e-13;
  IlqrOptions ddp;
  ddp.second_order = true;
  ddp.relative_decrease = 1e-13;
  const SolveResult a = solve_newton(p, U0, newton);
  const SolveResult b = solve_ilqr(p, U0, ddp);
  const IpoptResult c = solve_ipopt(p, U0);
  print("newton (hybrid)", a);
  print("ddp", b);
  print("ipopt (gauss-newton)", c.solve);
  std::printf("[ipopt] status %s, collocation objective %.12e, rollout distance %.2e m, max|dU| vs Newton %.2e rad\n",
              c.ipopt_status.c_str(), c.collocation_objective, c.rollout_state_distance,
              (c.solve.controls - a.controls).cwiseAbs().maxCoeff());
  ASSERT_TRUE(is_converged(a.status)) << to_string(a.status);
  ASSERT_TRUE(is_converged(b.status)) << to_string(b.status);
  ASSERT_EQ(c.ipopt_status, "SUCCESS");
  EXPECT_EQ(c.solve.status, SolveStatus::converged_gradient);
  EXPECT_NEAR(c.solve.objective, a.objective, 1e-6 * a.objective);
  EXPECT_NEAR(c.solve.objective, b.objective, 1e-6 * b.objective);
  EXPECT_NEAR(c.collocation_objective, c.solve.objective, 1e-6 * c.solve.objective);
  EXPECT_LT(c.final_violation, 1e-8);
  EXPECT_LT(c.solve.log.back().constraint_violation, 1e-8);
  EXPECT_LT(c.rollout_state_distance, 1e-8);
  // The single-shooting iterates meet the dynamics throughout; Ipopt's start is the rollout too.
  for (const IterationLog& l : a.log) EXPECT_LT(l.constraint_violation, 1e-8);
  EXPECT_LT(c.solve.log.front().constraint_violation, 1e-8);
}

// Spline controls (U = B K + F substituted into the NLP): on coarse knots (every 2 steps) Ipopt reaches
// Newton's optimum in the knots, exact and Gauss–Newton Hessians of the Lagrangian alike.
TEST(Ipopt, ReachesNewtonsOptimumOnCoarseKnots) {
  Problem p = whip_problem(BdfScheme::bdf2(), 8);
  p.spline = std::make_shared<const ControlSpline>(0.05, p.num_steps * p.time_step(), p.initial_controls);
  p.spline_terms = {std::make_shared<SplineRegularizerTerm>(*p.spline, 2, 1e-4)};
  const MatX K0 = p.spline->held_knots();
  NewtonSolverOptions newton;
  newton.hessian = NewtonHessian::hybrid;
  newton.relative_decrease = 1e-13;
  const SolveResult a = solve_newton(p, K0, newton);
  ASSERT_TRUE(is_converged(a.status)) << to_string(a.status);
  print("newton (knots)", a);
  for (const CollocationHessian h : {CollocationHessian::gauss_newton, CollocationHessian::exact}) {
    IpoptSolverOptions o;
    o.hessian = h;
    const IpoptResult c = solve_ipopt(p, K0, o);
    print(h == CollocationHessian::exact ? "ipopt (knots, exact)" : "ipopt (knots, g-n)", c.solve);
    ASSERT_EQ(c.ipopt_status, "SUCCESS");
    ASSERT_EQ(c.solve.knots.rows(), K0.rows());
    EXPECT_NEAR(c.solve.objective, a.objective, 1e-6 * a.objective);
    EXPECT_NEAR(c.collocation_objective, c.solve.objective, 1e-6 * c.solve.objective);
    EXPECT_LT((c.solve.knots - a.knots).cwiseAbs().maxCoeff(), 1e-3);
    EXPECT_LT(c.rollout_state_distance, 1e-8);
  }
}

// The proximal term changes the steps, not the problem: the same optimum as without it.
TEST(Ipopt, TheProximalTermKeepsTheOptimum) {
  const Problem p = whip_problem(BdfScheme::bdf2(), 8);
  IpoptSolverOptions proximal;
  proximal.proximal.initial = 1.0;
  const IpoptResult plain = solve_ipopt(p, hold_controls(p));
  const IpoptResult damped = solve_ipopt(p, hold_controls(p), proximal);
  print("ipopt (gauss-newton)", plain.solve);
  print("ipopt proximal", damped.solve);
  ASSERT_EQ(plain.ipopt_status, "SUCCESS");
  ASSERT_TRUE(damped.ipopt_status == "SUCCESS" || damped.ipopt_status == "STOP_AT_ACCEPTABLE_POINT") << damped.ipopt_status;
  EXPECT_NEAR(damped.solve.objective, plain.solve.objective, 1e-6 * plain.solve.objective);
  EXPECT_LT(damped.final_violation, 1e-8);
  EXPECT_TRUE(std::isfinite(damped.solve.log.back().lambda));
}

TEST(Ipopt, ProximalWeightShrinksAfterGoodStepsAndGrowsOtherwise) {
  const IpoptProximal p;  // decrease 0.5, increase 3, minimum 1e-8, violation 1 (× f_ref)
  const double f = 0.02;
  EXPECT_DOUBLE_EQ(next_proximal_weight(p, 1.0, 1.0, 0.01, 0.0, f), 0.5);   // full step, max|g| below f_ref
  EXPECT_DOUBLE_EQ(next_proximal_weight(p, 1.0, 1.0, 0.5, 1.0, f), 0.5);    // full step, max|g| fell
  EXPECT_DOUBLE_EQ(next_proximal_weight(p, 1.0, 1.0, 0.05, 0.01, f), 3.0);  // full step, max|g| grew past f_ref
  EXPECT_DOUBLE_EQ(next_proximal_weight(p, 1.0, 0.5, 0.0, 0.0, f), 3.0);    // a shortened step
  EXPECT_DOUBLE_EQ(next_proximal_weight(p, 1.5e-8, 1.0, 0.0, 0.0, f), 0.0);  // below the minimum: off
  EXPECT_DOUBLE_EQ(next_proximal_weight(p, 0.0, 0.25, 0.0, 0.0, f), 1e-8);   // and back on at the minimum
}

// L-BFGS reaches Gauss–Newton's optimum, slowly: its tail is linear, so how far it is after a fixed number of
// iterations is round-off's business (after 150: 1.7e-4 relative with AVX2 + FMA here, 8e-3 on another
// AVX-512 machine). After 300 it is within 1e-7 (measured: docs/reliability.md, both CI builds), where the
// test allows 1e-4; near round-off its line search may end in Ipopt's restoration phase.
TEST(Ipopt, SolvesWithBdf1AndTheLimitedMemoryHessian) {
  const Problem p = whip_problem(BdfScheme::bdf1(), 6);
  IpoptSolverOptions lbfgs;
  lbfgs.max_iterations = 300;
  lbfgs.options.push_back({"hessian_approximation", "limited-memory", "", "test"});
  const IpoptResult gn = solve_ipopt(p, hold_controls(p));
  const IpoptResult qn = solve_ipopt(p, hold_controls(p), lbfgs);
  print("ipopt bdf1 gauss-newton", gn.solve);
  print("ipopt bdf1 l-bfgs", qn.solve);
  std::printf("[ipopt bdf1 l-bfgs] %s after %d iterations, %.3e relative to Gauss-Newton's optimum\n",
              qn.ipopt_status.c_str(), qn.solve.iterations(), qn.solve.objective / gn.solve.objective - 1);
  ASSERT_EQ(gn.ipopt_status, "SUCCESS");
  EXPECT_LT(gn.final_violation, 1e-8);
  EXPECT_NEAR(qn.solve.objective, gn.solve.objective, 1e-4 * gn.solve.objective);
  EXPECT_TRUE(qn.ipopt_status == "SUCCESS" || qn.ipopt_status == "MAXITER_EXCEEDED" ||
              qn.ipopt_status == "RESTORATION_FAILURE")
      << qn.ipopt_status;
  EXPECT_LT(qn.final_violation, 1e-6);
  // Started at that optimum, it stays there.
  const IpoptResult warm = solve_ipopt(p, gn.solve.controls, lbfgs);
  EXPECT_NEAR(warm.solve.objective, gn.solve.objective, 1e-9 * gn.solve.objective);
}

TEST(Ipopt, ReportsAnIterationCapHonestly) {
  const Problem p = whip_problem(BdfScheme::bdf2(), 6);
  IpoptSolverOptions capped;
  capped.max_iterations = 2;
  const IpoptResult r = solve_ipopt(p, hold_controls(p), capped);
  EXPECT_EQ(r.ipopt_status, "MAXITER_EXCEEDED");
  EXPECT_EQ(r.solve.status, SolveStatus::max_iterations);
  EXPECT_EQ(r.solve.iterations(), 2);
  EXPECT_TRUE(r.solve.trajectory.ok());  // the final controls are still re-simulated
}

TEST(Ipopt, StopsAtTheNextIterationWhenInterrupted) {
  const Problem p = whip_problem(BdfScheme::bdf2(), 6);
  const IpoptResult r = solve_ipopt(p, hold_controls(p), {}, [](const IterationLog& l) {
    if (l.iteration == 2) request_stop();  // as Ctrl-C in `fling solve` does
  });
  clear_stop_request();
  EXPECT_EQ(r.ipopt_status, "USER_REQUESTED_STOP");
  EXPECT_EQ(r.solve.status, SolveStatus::interrupted);
  EXPECT_EQ(r.solve.iterations(), 2);
  EXPECT_TRUE(r.solve.trajectory.ok());
}

TEST(Ipopt, OptionErrorsNameTheOptionAndItsSource) {
  auto message = [](const IpoptOption& o) {
    try {
      validate_ipopt_options({o});
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string unknown = message({"tolerance", "1e-8", "scene.json", "/solver/ipopt/tolerance"});
  EXPECT_NE(unknown.find("scene.json"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("/solver/ipopt/tolerance"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("unknown Ipopt option"), std::string::npos) << unknown;
  EXPECT_NE(message({"tol", "small", "", "--ipopt-option"}).find("takes a number"), std::string::npos);
  EXPECT_NE(message({"max_iter", "2.5", "", "--ipopt-option"}).find("takes an integer"), std::string::npos);
  EXPECT_NE(message({"hessian_approximation", "bfgs", "", "--ipopt-option"}).find("limited-memory"), std::string::npos);
  EXPECT_NE(message({"tol", "-1", "", "--ipopt-option"}).find("out of range"), std::string::npos);
  EXPECT_EQ(message({"tol", "1e-9", "", "--ipopt-option"}), "no error");
}

}  // namespace
}  // namespace fling::testing
