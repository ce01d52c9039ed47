// SPDX-License-Identifier: MIT
// Newton on spline knots: with knots at every step (K ↦ U a bijection, docs/derivatives.md) it reaches the same
// objective and the same per-step controls as Newton on U; with coarser knots it converges on its own.
#include <gtest/gtest.h>

#include <memory>

#include "fling/opt/newton_solver.hpp"
#include "fling/opt/spline/knot_objective.hpp"
#include "fling/opt/spline/spline_regularizer_term.hpp"
#include "support/pendulum_problem.hpp"

namespace fling::testing {
namespace {

NewtonSolverOptions tight() {
  NewtonSolverOptions o;
  o.max_iterations = 60;
  o.relative_decrease = 1e-12;
  o.hessian = NewtonHessian::hybrid;  // a quadratic tail: Gauss–Newton crawls where the smoothing leaves a residual
  return o;
}

TEST(SplineNewton, KnotsAtEveryStepGiveThePerStepSolution) {
  // Few steps: B's condition number grows like 3.73^n (docs/derivatives.md), and without a term on the spline
  // itself the knots' wiggle mode is seen only through B; at n = 6 it is 3e3, and both solves agree to round-off.
  const int steps = 6;
  const Problem per_step = pendulum_problem(steps, Vec3(0.02, -0.008, 0.006), 0.1, nullptr, 1e-3);
  Problem spline = per_step;  // the same per-step terms, on U = B K + F
  spline.spline = std::make_shared<const ControlSpline>(per_step.time_step(), steps * per_step.time_step(),
                                                        per_step.initial_controls);
  ASSERT_EQ(spline.spline->num_knots(), steps);

  const SolveResult a = solve_newton(per_step, hold_controls(per_step), tight());
  const SolveResult b = solve_newton(spline, spline.spline->held_knots(), tight());
  ASSERT_TRUE(is_converged(a.status)) << to_string(a.status) << " after " << a.iterations();
  ASSERT_TRUE(is_converged(b.status)) << to_string(b.status) << " after " << b.iterations();
  std::printf("[coincide] per-step: %d its, O = %.12e; spline: %d its, O = %.12e; |ΔU|max = %.2e\n", a.iterations(),
              a.objective, b.iterations(), b.objective, (a.controls - b.controls).cwiseAbs().maxCoeff());
  EXPECT_NEAR(b.objective, a.objective, 1e-9 * std::abs(a.objective));
  EXPECT_LT((a.controls - b.controls).cwiseAbs().maxCoeff(), 1e-6);
  // The objective of the same U is the same number both ways (no spline terms here).
  EXPECT_LT((knot_controls(spline, b.knots) - b.controls).norm(), 1e-14);
}

TEST(SplineNewton, ConvergesOnCoarseKnotsWithSplineRegularizers) {
  const int steps = 20;
  Problem p = pendulum_problem(steps, Vec3(0.03, 0.02, 0.02), 0.0);
  p.terms.erase(p.terms.begin() + 1, p.terms.end());  // keep the target; the smoothing goes onto the spline
  p.spline = std::make_shared<const ControlSpline>(0.05, steps * p.time_step(), p.initial_controls);
  p.spline_terms = {std::make_shared<SplineRegularizerTerm>(*p.spline, 2, 1e-4)};
  p.spline_term_names = {"joint_acceleration"};
  const SolveResult r = solve_newton(p, p.spline->held_knots(), tight());
  ASSERT_TRUE(is_converged(r.status)) << to_string(r.status);
  ASSERT_EQ(r.term_values.size(), 2u);  // the target, then the spline term
  EXPECT_NEAR(r.term_values[0] + r.term_values[1], r.objective, 1e-14 * r.objective);
  for (size_t k = 1; k < r.log.size(); ++k) EXPECT_LE(r.log[k].objective, r.log[k - 1].objective);
  EXPECT_LT(r.log.back().gradient_norm, 1e-5);
  std::printf("[spline newton] %d iterations, O = %.6e\n", r.iterations(), r.objective);
}

}  // namespace
}  // namespace fling::testing
