// SPDX-License-Identifier: MIT
// dO/d(knots) through whole rollouts: the adjoint dO/dU pulled back through the spline's map (Bᵀ dO/dU) plus the
// spline terms' gradient, against central differences of O(K) = O(rollout(B K + F)) + spline terms(K).
#include <gtest/gtest.h>

#include <memory>

#include "fling/core/finite_diff.hpp"
#include "fling/opt/linearization.hpp"
#include "fling/opt/spline/knot_objective.hpp"
#include "fling/opt/spline/spline_joint_limit_term.hpp"
#include "fling/opt/spline/spline_regularizer_term.hpp"
#include "fling/robot/robot_points.hpp"
#include "support/pendulum_problem.hpp"
#include "support/random.hpp"

namespace fling::testing {
namespace {

TEST(KnotGradient, AdjointThroughTheSplineMatchesCentralDifferencesOfTheRollout) {
  const int steps = 12;  // h = 0.02 s, T = 0.24 s
  Problem p = pendulum_problem(steps, Vec3(0.04, -0.02, 0.03), 0.1);
  for (const double spacing : {0.02, 0.05}) {  // knots at every step; every 2.5 steps with a partial last interval
    p.spline = std::make_shared<const ControlSpline>(spacing, steps * p.time_step(), p.initial_controls);
    p.spline_terms = {std::make_shared<SplineRegularizerTerm>(*p.spline, 2, 1e-4),
                      std::make_shared<SplineRegularizerTerm>(*p.spline, 1, 1e-3)};
    ControlLimits limits{(p.initial_controls.array() - 0.02).matrix(), (p.initial_controls.array() + 0.02).matrix(),
                         VecX::Constant(p.num_controls(), 0.3)};
    p.spline_terms.push_back(std::make_shared<SplineJointLimitTerm>(*p.spline, limits, 0.0, 50.0, true, 0.01));
    const int nc = p.num_controls();
    MatX K = p.spline->held_knots();
    for (int j = 0; j < K.rows(); ++j) K.row(j) += uniform_vector(nc, -0.05, 0.05).transpose() * (j + 1) / K.rows();
    const SplineSamples map = problem_step_samples(p);

    const MatX U = sample(map, *p.spline, K);
    Trajectory traj = simulate(p, U, true);
    ASSERT_TRUE(traj.ok());
    const VecX dO_dU = total_gradient(p, traj, U);
    const VecX analytic = knot_gradient(p, map, K, dO_dU);

    const auto objective = [&](const VecX& k) {
      const MatX Kk = unflatten_knots(k, nc);
      const MatX Uk = sample(map, *p.spline, Kk);
      const Trajectory t = simulate(p, Uk, false);
      EXPECT_TRUE(t.ok());
      return objective_value(p, trajectory_ref(p, t, Uk)) + spline_terms_value(p, Kk);
    };
    const FdReport r = check_gradient(objective, flatten_knots(K), analytic, {.step = 1e-6});
    std::printf("[dO/dK] knot spacing %.3f s: relative error vs central differences %.2e\n", spacing, r.relative_error);
    EXPECT_TRUE(r.passes(1e-5)) << "spacing " << spacing << ": " << r.summary();
  }
}

}  // namespace
}  // namespace fling::testing
