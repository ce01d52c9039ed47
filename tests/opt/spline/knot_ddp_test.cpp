// SPDX-License-Identifier: MIT
// iLQR/DDP on spline knots (opt/spline/knot_sweep.hpp): the stages read exactly the spline's samples, the
// spline terms cut into stages add up to the whole, DDP's predicted change is exact to second order along its
// own forward pass (iLQR's only to first), and both reach Newton's optimum on coarse knots.
#include <gtest/gtest.h>

#include <memory>

#include "fling/core/error.hpp"
#include "fling/opt/ddp_solver.hpp"
#include "fling/opt/linearization.hpp"
#include "fling/opt/newton_solver.hpp"
#include "fling/opt/spline/knot_objective.hpp"
#include "fling/opt/spline/knot_sweep.hpp"
#include "fling/opt/spline/spline_joint_limit_term.hpp"
#include "fling/opt/spline/spline_regularizer_term.hpp"
#include "support/pendulum_problem.hpp"
#include "support/random.hpp"

namespace fling::testing {
namespace {

/// The pendulum (h = 20 ms) on knots every `spacing` s: the target term, the smoothing on the spline.
Problem spline_pendulum(int steps, double spacing, double cable_transition = 1e-3) {
  Problem p = pendulum_problem(steps, Vec3(0.03, 0.02, 0.02), 0.0, nullptr, cable_transition);
  p.terms.erase(p.terms.begin() + 1, p.terms.end());
  p.spline = std::make_shared<const ControlSpline>(spacing, steps * p.time_step(), p.initial_controls);
  p.spline_terms = {std::make_shared<SplineRegularizerTerm>(*p.spline, 2, 1e-4)};
  p.spline_term_names = {"joint_acceleration"};
  return p;
}

/// Knots near the held pose, moved enough that the pendulum swings.
MatX moved_knots(const Problem& p, double amplitude) {
  return p.spline->held_knots() + amplitude * MatX(uniform_vector(p.spline->num_variables(), -1, 1).reshaped<Eigen::RowMajor>(
                                                       p.spline->num_knots(), p.num_controls()));
}

TEST(KnotStages, ReadTheSplinesSamplesAndChooseEveryKnotOnce) {
  const double h = 0.02;
  for (const double spacing : {0.02, 0.028, 0.04, 0.05, 0.1}) {
    const int steps = 17;
    const Problem p = spline_pendulum(steps, spacing);
    const std::vector<KnotStage> stages = knot_stages(*p.spline, h, steps);
    const MatX K = moved_knots(p, 0.3);
    const MatX U = knot_controls(p, K);
    int chosen = 0;
    for (int i = 0; i < steps; ++i) {
      VecX u = VecX::Zero(p.num_controls());
      for (int r = 0; r < 4; ++r) u += stages[i].w[r] * p.spline->control_point(K, stages[i].first + r);
      EXPECT_LT((u - U.row(i).transpose()).cwiseAbs().maxCoeff(), 1e-14) << "Δ = " << spacing << ", step " << i;
      if (stages[i].new_knot) {
        EXPECT_EQ(stages[i].newest() - ControlSpline::kFixedPoints, chosen++) << "Δ = " << spacing;
      }
    }
    EXPECT_EQ(chosen, p.spline->num_knots()) << "Δ = " << spacing;
    if (spacing == h) {
      EXPECT_TRUE(std::all_of(stages.begin(), stages.end(), [](const KnotStage& s) { return s.new_knot; }));
    }
  }
  const Problem close = spline_pendulum(10, 0.015);
  EXPECT_THROW(knot_stages(*close.spline, 0.02, 10), InputError);  // a step would choose two knots
}

TEST(KnotStages, SplineTermsCutIntoStagesAddUpToTheWhole) {
  Problem p = spline_pendulum(23, 0.05);
  ControlLimits limits;
  const int nc = p.num_controls();
  limits.lower = p.initial_controls.array() - 0.05;
  limits.upper = p.initial_controls.array() + 0.04;
  limits.velocity = VecX::Constant(nc, 0.8);
  p.spline_terms.push_back(std::make_shared<SplineJointLimitTerm>(*p.spline, limits, 0.01, 10.0, true, 1e-3, 0.1));
  p.spline_terms.push_back(std::make_shared<SplineRegularizerTerm>(*p.spline, 1, 3e-3));
  const std::vector<KnotStage> stages = knot_stages(*p.spline, p.time_step(), p.num_steps);
  const MatX K = moved_knots(p, 0.3);
  const KnotStageCosts costs = knot_stage_costs(p, stages, K);
  const int m = p.spline->num_knots();
  VecX g = VecX::Zero(m * nc);
  MatX H = MatX::Zero(m * nc, m * nc);
  for (int i = 0; i < p.num_steps; ++i) {
    if (!stages[i].new_knot) continue;
    const int newest = stages[i].newest() - ControlSpline::kFixedPoints;
    for (int a = 0; a < 5; ++a) {  // ω's blocks: knots newest − 4 … newest
      const int ka = newest - 4 + a;
      if (ka < 0) {
        EXPECT_EQ(costs.hessian[i].middleRows(a * nc, nc).norm(), 0.0) << "a fixed point has no cost";
        continue;
      }
      g.segment(ka * nc, nc) += costs.gradient[i].segment(a * nc, nc);
      for (int b = 0; b < 5; ++b)
        if (newest - 4 + b >= 0)
          H.block(ka * nc, (newest - 4 + b) * nc, nc, nc) += costs.hessian[i].block(a * nc, b * nc, nc, nc);
    }
  }
  VecX g_ref = VecX::Zero(m * nc);
  add_spline_terms_gradient(p, K, g_ref);
  MatX H_ref = MatX::Zero(m * nc, m * nc);
  add_spline_terms_hessian(p, K, H_ref);
  ASSERT_GT(g_ref.norm(), 0.0);
  EXPECT_LT((g - g_ref).norm(), 1e-13 * g_ref.norm());
  EXPECT_LT((H - H_ref).norm(), 1e-13 * H_ref.norm());
}

/// O at the forward pass's α minus the sweep's prediction α dV1 + α² dV2, relative to α².
struct PredictionError {
  std::vector<double> alpha, error_over_alpha2;
};

/// With the smallest λ ≥ `lambda` (× 10 from 1e-9) that keeps every Q_vv + λI positive definite; `lambda`
/// returns it. (With λ > 0 the gains are not Q's minimizers, V_z carries k, and even the first-order term of
/// the prediction is not exact: the check needs λ = 0.)
PredictionError prediction_error(const Problem& p, const MatX& K, bool second_order, double& lambda) {
  const MatX U = knot_controls(p, K);
  Trajectory traj = simulate(p, U, true);
  EXPECT_TRUE(traj.ok());
  const TrajectoryLinearization lin = linearize(p, traj, U);
  const StageLayout layout = make_stage_layout(p);
  const std::vector<KnotStage> stages = knot_stages(*p.spline, p.time_step(), p.num_steps);
  const std::vector<StageTransition> transitions = all_stage_transitions(p, traj, lin);
  SweepWorkspace w;
  BackwardPass bp;
  while (!knot_backward_pass(p, layout, stages, traj, U, K, transitions, lambda, second_order, w, bp))
    lambda = std::max(10 * lambda, 1e-9);
  const auto O = [&](const Trajectory& t, const MatX& u, const MatX& k) {
    return objective_value(p, trajectory_ref(p, t, u)) + spline_terms_value(p, k);
  };
  const double O0 = O(traj, U, K);
  PredictionError e;
  for (double alpha = 0.2; alpha > 0.01; alpha /= 2) {
    Trajectory t;
    MatX new_U, new_K;
    EXPECT_TRUE(knot_forward_pass(p, layout, stages, traj, U, K, bp, alpha, t, new_U, new_K));
    EXPECT_LT((knot_controls(p, new_K) - new_U).cwiseAbs().maxCoeff(), 1e-13) << "the controls are the knots' samples";
    const double predicted = alpha * bp.dV1 + alpha * alpha * bp.dV2;
    e.alpha.push_back(alpha);
    e.error_over_alpha2.push_back(std::abs(O(t, new_U, new_K) - O0 - predicted) / (alpha * alpha));
  }
  return e;
}

TEST(KnotSweep, DdpsPredictionIsExactToSecondOrderAndIlqrsToFirst) {
  // Knots every 2.5 steps (stages with and without a choice), BDF2, a target missed by centimetres, 1 mrad
  // off Newton's optimum: near enough that DDP's Q_vv is positive definite at λ = 0 (the pendulum's exact
  // Hessian is indefinite a few mrad away), far enough that the error is above the step solves' tolerance.
  const Problem p = spline_pendulum(20, 0.05);
  NewtonSolverOptions newton;
  newton.hessian = NewtonHessian::hybrid;
  const MatX K = solve_newton(p, p.spline->held_knots(), newton).knots + moved_knots(p, 1e-3) - p.spline->held_knots();
  double lambda = 0;
  const PredictionError ddp = prediction_error(p, K, true, lambda);
  const PredictionError ilqr = prediction_error(p, K, false, lambda);
  std::printf("[knot sweep] λ = %g\n", lambda);
  ASSERT_EQ(lambda, 0.0);
  for (size_t j = 0; j < ddp.alpha.size(); ++j)
    std::printf("[knot sweep] α = %.4f: |O(α) − O − prediction| / α²: DDP %.3e, iLQR %.3e\n", ddp.alpha[j],
                ddp.error_over_alpha2[j], ilqr.error_over_alpha2[j]);
  // DDP's error is O(α³): its ratio to α² halves with α; iLQR's (Gauss–Newton's missing curvature) stays.
  const size_t last = ddp.alpha.size() - 1;
  EXPECT_LT(ddp.error_over_alpha2[last], 0.2 * ddp.error_over_alpha2[0]);
  EXPECT_GT(ilqr.error_over_alpha2[last], 0.5 * ilqr.error_over_alpha2[0]);
  EXPECT_LT(ddp.error_over_alpha2[last], 0.1 * ilqr.error_over_alpha2[last]);
}

TEST(KnotSweep, IlqrAndDdpReachNewtonsOptimumOnCoarseKnots) {
  const Problem p = spline_pendulum(20, 0.05);
  NewtonSolverOptions newton;
  newton.hessian = NewtonHessian::hybrid;
  newton.gradient_tolerance = 1e-10;
  newton.relative_decrease = 1e-15;
  newton.max_iterations = 80;
  const SolveResult a = solve_newton(p, p.spline->held_knots(), newton);
  ASSERT_TRUE(is_converged(a.status)) << to_string(a.status);
  for (const bool second_order : {false, true}) {
    IlqrOptions o;
    o.second_order = second_order;
    o.gradient_tolerance = 1e-10;
    o.relative_decrease = 1e-15;
    o.max_iterations = 100;
    const SolveResult b = solve_ilqr(p, p.spline->held_knots(), o);
    std::printf("[knot %s vs newton] O %.12e (%d its) vs %.12e (%d its, %s); max |dK| %.2e rad\n",
                second_order ? "ddp" : "ilqr", a.objective, a.iterations(), b.objective, b.iterations(),
                std::string(to_string(b.status)).c_str(), (a.knots - b.knots).cwiseAbs().maxCoeff());
    EXPECT_TRUE(is_converged(b.status)) << to_string(b.status);
    for (size_t k = 1; k < b.log.size(); ++k) EXPECT_LE(b.log[k].objective, b.log[k - 1].objective);
    EXPECT_NEAR(b.objective, a.objective, 1e-8 * a.objective);
    EXPECT_LT((a.knots - b.knots).cwiseAbs().maxCoeff(), 1e-5);
    EXPECT_LT((knot_controls(p, b.knots) - b.controls).cwiseAbs().maxCoeff(), 1e-13);
    EXPECT_TRUE(b.feedback_gains.empty()) << "a law on knots is not a per-step law";
  }
}

}  // namespace
}  // namespace fling::testing
